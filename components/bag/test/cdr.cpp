// SPDX-License-Identifier: Apache-2.0
#include "cdr.hpp"

#include <cstring>

namespace mpar::bag::testing {

CdrWriter::CdrWriter() : buf_{0x00, 0x01, 0x00, 0x00} {}

// Alignment is relative to the byte after the 4-byte encapsulation header.
void CdrWriter::align(size_t n) {
  while ((buf_.size() - 4) % n != 0) buf_.push_back(0);
}
void CdrWriter::raw(const void* p, size_t n) {
  const auto* b = static_cast<const uint8_t*>(p);
  buf_.insert(buf_.end(), b, b + n);
}
void CdrWriter::u8(uint8_t v) { buf_.push_back(v); }
void CdrWriter::u32(uint32_t v) {
  align(4);
  raw(&v, 4);
}
void CdrWriter::i32(int32_t v) {
  align(4);
  raw(&v, 4);
}
void CdrWriter::f32(float v) {
  align(4);
  raw(&v, 4);
}
void CdrWriter::f64(double v) {
  align(8);
  raw(&v, 8);
}
void CdrWriter::string(const std::string& s) {
  u32(static_cast<uint32_t>(s.size() + 1));
  raw(s.data(), s.size());
  buf_.push_back(0);
}
void CdrWriter::bytes(const std::vector<uint8_t>& b) {
  u32(static_cast<uint32_t>(b.size()));
  raw(b.data(), b.size());
}

CdrReader::CdrReader(const uint8_t* data, size_t size) : data_(data), size_(size) {
  ok_ = size >= 4 && data[0] == 0x00 && data[1] == 0x01;
  if (!ok_) pos_ = size;
}

bool CdrReader::take(size_t align, size_t n, void* out) {
  if (!ok_) return false;
  size_t p = pos_;
  while ((p - 4) % align != 0) ++p;
  if (p > size_ || n > size_ - p) {
    ok_ = false;
    return false;
  }
  std::memcpy(out, data_ + p, n);
  pos_ = p + n;
  return true;
}

uint8_t CdrReader::u8() {
  uint8_t v = 0;
  take(1, 1, &v);
  return v;
}
uint32_t CdrReader::u32() {
  uint32_t v = 0;
  take(4, 4, &v);
  return v;
}
int32_t CdrReader::i32() {
  int32_t v = 0;
  take(4, 4, &v);
  return v;
}
float CdrReader::f32() {
  float v = 0;
  take(4, 4, &v);
  return v;
}
double CdrReader::f64() {
  double v = 0;
  take(8, 8, &v);
  return v;
}
std::string CdrReader::string() {
  const uint32_t n = u32();
  if (!ok_ || n == 0 || n > size_ - pos_) {
    ok_ = false;
    return {};
  }
  std::string s(reinterpret_cast<const char*>(data_ + pos_), n - 1);
  pos_ += n;
  return s;
}
std::vector<uint8_t> CdrReader::bytes() {
  const uint32_t n = u32();
  if (!ok_ || n > size_ - pos_) {
    ok_ = false;
    return {};
  }
  std::vector<uint8_t> b(data_ + pos_, data_ + pos_ + n);
  pos_ += n;
  return b;
}

}  // namespace mpar::bag::testing
