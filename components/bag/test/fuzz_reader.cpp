// SPDX-License-Identifier: Apache-2.0
// libFuzzer target (clang only): mpar_bag_fuzz_reader [corpus_dir] -max_total_time=60
// Writes each input to a file, opens it with and without the summary and reads every message.
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

#include "mpar/bag/reader.hpp"
#include "mpar/bag/recover.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const std::string path = "/tmp/mpar_bag_fuzz_" + std::to_string(getpid()) + ".mcap";
  static const std::string out = path + ".recovered";
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (f == nullptr) return 0;
  std::fwrite(data, 1, size, f);
  std::fclose(f);
  for (bool use_summary : {true, false}) {
    mpar::bag::McapReader r;
    mpar::bag::ReaderOptions o;
    o.use_summary = use_summary;
    o.max_chunk_uncompressed_bytes = 1u << 24;
    if (r.open(path, o).ok()) {
      (void)r.read_messages({}, [](const mpar::bag::MessageView& v) { return v.size < (1u << 30); });
      (void)r.info();
      std::vector<uint8_t> bytes;
      for (const auto& a : r.attachments()) (void)r.read_attachment(a, bytes);
    }
  }
  (void)mpar::bag::recover(path, out);
  return 0;
}
