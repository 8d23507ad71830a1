// SPDX-License-Identifier: Apache-2.0
#pragma once
// Bounds-checked positional reads of a file. Internal to mpar_bag.

#include <cstdint>
#include <string>
#include <vector>

#include "mpar/bag/status.hpp"

namespace mpar::bag::detail {

class FileReader {
 public:
  FileReader() = default;
  ~FileReader();
  FileReader(const FileReader&) = delete;
  FileReader& operator=(const FileReader&) = delete;

  Status open(const std::string& path);
  void close();
  uint64_t size() const { return size_; }
  /// Reads exactly n bytes at offset; fails (never allocates) when the range leaves the file.
  Status read(uint64_t offset, uint64_t n, std::vector<uint8_t>& out, const char* what) const;

 private:
  int fd_ = -1;
  uint64_t size_ = 0;
  std::string path_;
};

}  // namespace mpar::bag::detail
