// SPDX-License-Identifier: Apache-2.0
#pragma once
// Minimal hand-written CDR (XCDR1, little endian, ROS 2 encapsulation 00 01 00 00) for tests and
// the interop tool; the runtime's DDS types will replace it.

#include <cstdint>
#include <string>
#include <vector>

namespace mpar::bag::testing {

class CdrWriter {
 public:
  CdrWriter();
  void u8(uint8_t v);
  void boolean(bool v) { u8(v ? 1 : 0); }
  void u32(uint32_t v);
  void i32(int32_t v);
  void f32(float v);
  void f64(double v);
  void string(const std::string& s);          ///< uint32 length incl. NUL, chars, NUL
  void bytes(const std::vector<uint8_t>& b);  ///< uint8[] sequence
  const std::vector<uint8_t>& data() const { return buf_; }

 private:
  void align(size_t n);
  void raw(const void* p, size_t n);
  std::vector<uint8_t> buf_;
};

/// Reads what CdrWriter writes; any overrun sets ok() false and returns zeros.
class CdrReader {
 public:
  CdrReader(const uint8_t* data, size_t size);
  uint8_t u8();
  bool boolean() { return u8() != 0; }
  uint32_t u32();
  int32_t i32();
  float f32();
  double f64();
  std::string string();
  std::vector<uint8_t> bytes();
  bool ok() const { return ok_; }
  bool at_end() const { return pos_ == size_; }

 private:
  bool take(size_t align, size_t n, void* out);
  const uint8_t* data_;
  size_t size_;
  size_t pos_ = 4;
  bool ok_ = true;
};

}  // namespace mpar::bag::testing
