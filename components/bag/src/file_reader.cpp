// SPDX-License-Identifier: Apache-2.0
#include "file_reader.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace mpar::bag::detail {

FileReader::~FileReader() { close(); }

Status FileReader::open(const std::string& path) {
  close();
  path_ = path;
  fd_ = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd_ < 0) return Status::error(ErrorCode::kIo, 0, "cannot open " + path + ": " + std::strerror(errno));
  struct stat st {};
  if (::fstat(fd_, &st) != 0 || !S_ISREG(st.st_mode)) {
    close();
    return Status::error(ErrorCode::kIo, 0, path + " is not a regular file");
  }
  size_ = static_cast<uint64_t>(st.st_size);
  return {};
}

void FileReader::close() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
  size_ = 0;
}

Status FileReader::read(uint64_t offset, uint64_t n, std::vector<uint8_t>& out, const char* what) const {
  if (offset > size_ || n > size_ - offset) {
    return Status::error(ErrorCode::kTruncated, offset,
                         std::string(what) + " needs " + std::to_string(n) + " bytes but the file (" +
                             std::to_string(size_) + " bytes) ends first");
  }
  out.resize(static_cast<size_t>(n));
  uint64_t done = 0;
  while (done < n) {
    const ssize_t r = ::pread(fd_, out.data() + done, static_cast<size_t>(n - done), static_cast<off_t>(offset + done));
    if (r < 0 && errno == EINTR) continue;
    if (r <= 0) {
      return Status::error(ErrorCode::kIo, offset + done,
                           "read of " + path_ + " failed: " + (r < 0 ? std::strerror(errno) : "unexpected end"));
    }
    done += static_cast<uint64_t>(r);
  }
  return {};
}

}  // namespace mpar::bag::detail
