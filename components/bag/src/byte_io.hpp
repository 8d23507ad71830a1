// SPDX-License-Identifier: Apache-2.0
#pragma once
// Little-endian encoding into a byte vector and bounds-checked decoding from a byte range.
// Internal to mpar_bag.

#include <cstdint>
#include <cstring>
#include <map>
#include <string>
#include <vector>

#include "mpar/bag/status.hpp"

namespace mpar::bag::detail {

using Bytes = std::vector<uint8_t>;

inline void put_u8(Bytes& out, uint8_t v) { out.push_back(v); }
inline void put_u16(Bytes& out, uint16_t v) {
  out.push_back(static_cast<uint8_t>(v));
  out.push_back(static_cast<uint8_t>(v >> 8));
}
inline void put_u32(Bytes& out, uint32_t v) {
  for (int i = 0; i < 4; ++i) out.push_back(static_cast<uint8_t>(v >> (8 * i)));
}
inline void put_u64(Bytes& out, uint64_t v) {
  for (int i = 0; i < 8; ++i) out.push_back(static_cast<uint8_t>(v >> (8 * i)));
}
inline void put_raw(Bytes& out, const void* data, size_t size) {
  const auto* p = static_cast<const uint8_t*>(data);
  out.insert(out.end(), p, p + size);
}
inline void put_string(Bytes& out, const std::string& s) {
  put_u32(out, static_cast<uint32_t>(s.size()));
  put_raw(out, s.data(), s.size());
}
inline void put_string_map(Bytes& out, const std::map<std::string, std::string>& m) {
  uint64_t bytes = 0;
  for (const auto& [k, v] : m) bytes += 8 + k.size() + v.size();
  put_u32(out, static_cast<uint32_t>(bytes));
  for (const auto& [k, v] : m) {
    put_string(out, k);
    put_string(out, v);
  }
}
inline void store_u64(uint8_t* at, uint64_t v) {
  for (int i = 0; i < 8; ++i) at[i] = static_cast<uint8_t>(v >> (8 * i));
}
inline uint64_t load_u64(const uint8_t* p) {
  uint64_t v = 0;
  for (int i = 7; i >= 0; --i) v = (v << 8) | p[i];
  return v;
}

/// Reads fields of one record; the first failure is kept and later reads return zeros.
class Cursor {
 public:
  /// `base_offset`: file offset of data[0], for error messages.
  Cursor(const uint8_t* data, size_t size, uint64_t base_offset, const char* what)
      : data_(data), size_(size), base_(base_offset), what_(what) {}

  uint8_t u8() { return static_cast<uint8_t>(take_le(1)); }
  uint16_t u16() { return static_cast<uint16_t>(take_le(2)); }
  uint32_t u32() { return static_cast<uint32_t>(take_le(4)); }
  uint64_t u64() { return take_le(8); }

  /// uint32 length-prefixed string.
  std::string string(const char* field) {
    const uint32_t n = u32();
    if (!need(n, field)) return {};
    std::string s(reinterpret_cast<const char*>(data_ + pos_), n);
    pos_ += n;
    return s;
  }
  /// A sub-range of `n` bytes (no copy).
  const uint8_t* bytes(uint64_t n, const char* field) {
    if (!need(n, field)) return nullptr;
    const uint8_t* p = data_ + pos_;
    pos_ += static_cast<size_t>(n);
    return p;
  }
  std::map<std::string, std::string> string_map(const char* field) {
    std::map<std::string, std::string> m;
    const uint32_t n = u32();
    if (!need(n, field)) return m;
    Cursor sub(data_ + pos_, n, offset(), what_);
    while (sub.ok() && sub.remaining() > 0) {
      std::string k = sub.string("map key");
      std::string v = sub.string("map value");
      if (sub.ok()) m.emplace(std::move(k), std::move(v));
    }
    if (!sub.ok()) status_ = sub.status();
    pos_ += n;
    return m;
  }
  std::map<uint16_t, uint64_t> u16_u64_map(const char* field) {
    std::map<uint16_t, uint64_t> m;
    const uint32_t n = u32();
    if (!need(n, field)) return m;
    if (n % 10 != 0) {
      fail(ErrorCode::kMalformed, std::string(field) + ": byte length " + std::to_string(n) +
                                      " is not a multiple of 10 (uint16 key + uint64 value)");
      return m;
    }
    Cursor sub(data_ + pos_, n, offset(), what_);
    while (sub.remaining() > 0) {
      const uint16_t k = sub.u16();
      m[k] = sub.u64();
    }
    pos_ += n;
    return m;
  }

  size_t remaining() const { return size_ - pos_; }
  size_t position() const { return pos_; }
  uint64_t offset() const { return base_ + pos_; }
  bool ok() const { return status_.ok(); }
  const Status& status() const { return status_; }
  void fail(ErrorCode code, const std::string& msg) {
    if (status_.ok()) status_ = Status::error(code, offset(), std::string(what_) + ": " + msg);
  }

 private:
  bool need(uint64_t n, const char* field) {
    if (!status_.ok()) return false;
    if (n > remaining()) {
      fail(ErrorCode::kTruncated, std::string(field) + " needs " + std::to_string(n) + " bytes but only " +
                                      std::to_string(remaining()) + " remain in the record");
      return false;
    }
    return true;
  }
  uint64_t take_le(int n) {
    if (!need(static_cast<uint64_t>(n), "integer field")) return 0;
    uint64_t v = 0;
    for (int i = n - 1; i >= 0; --i) v = (v << 8) | data_[pos_ + static_cast<size_t>(i)];
    pos_ += static_cast<size_t>(n);
    return v;
  }

  const uint8_t* data_;
  size_t size_;
  size_t pos_ = 0;
  uint64_t base_;
  const char* what_;
  Status status_;
};

}  // namespace mpar::bag::detail
