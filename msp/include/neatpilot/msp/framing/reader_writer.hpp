// Bounded little-endian payload reader and writer over caller-owned spans.
#pragma once

#include <bit>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <span>
#include <string>
#include <string_view>

#include "neatpilot/msp/printable.hpp"

namespace msp {

/// Reads past the end yield zeros and latch ok() to false, so a decoder can read every field and
/// check once at the end.
class Reader {
 public:
  explicit Reader(std::span<const std::uint8_t> data) : data_(data) {}

  std::uint8_t u8() { return take<std::uint8_t>(); }
  std::uint16_t u16() { return take<std::uint16_t>(); }
  std::uint32_t u32() { return take<std::uint32_t>(); }
  std::int8_t i8() { return static_cast<std::int8_t>(u8()); }
  std::int16_t i16() { return static_cast<std::int16_t>(u16()); }
  std::int32_t i32() { return static_cast<std::int32_t>(u32()); }
  float f32() {
    const std::uint32_t bits = u32();
    float f;
    std::memcpy(&f, &bits, sizeof f);
    return f;
  }
  /// Copies n bytes into `out` (zeros past the end).
  void bytes(std::span<std::uint8_t> out) {
    for (auto& b : out) b = u8();
  }
  /// Fixed-width text field; trailing NULs are dropped, and what a terminal would act on is
  /// escaped (an FC's names are printed).
  std::string text(std::size_t n) {
    std::string s;
    for (std::size_t i = 0; i < n; ++i) s.push_back(static_cast<char>(u8()));
    while (!s.empty() && s.back() == '\0') s.pop_back();
    return printable(s, false);
  }
  /// u8 length, then that many characters.
  std::string pstring() { return text(u8()); }
  void skip(std::size_t n) {
    if (n > remaining()) {
      ok_ = false;
      pos_ = data_.size();
    } else {
      pos_ += n;
    }
  }

  std::size_t remaining() const { return data_.size() - pos_; }
  std::size_t position() const { return pos_; }
  bool ok() const { return ok_; }

 private:
  // one load of the field on a little-endian host, byte by byte on any other
  template <class T>
  T take() {
    if (sizeof(T) > remaining()) {
      ok_ = false;
      pos_ = data_.size();
      return 0;
    }
    T v = 0;
    if constexpr (std::endian::native == std::endian::little) {
      std::memcpy(&v, data_.data() + pos_, sizeof(T));
    } else {
      for (std::size_t i = 0; i < sizeof(T); ++i)
        v = static_cast<T>(v | static_cast<T>(data_[pos_ + i]) << (8 * i));
    }
    pos_ += sizeof(T);
    return v;
  }

  std::span<const std::uint8_t> data_;
  std::size_t pos_ = 0;
  bool ok_ = true;
};

/// Writes past the end are dropped and latch ok() to false.
class Writer {
 public:
  explicit Writer(std::span<std::uint8_t> out) : out_(out) {}

  void u8(std::uint8_t v) { put(v); }
  void u16(std::uint16_t v) { put(v); }
  void u32(std::uint32_t v) { put(v); }
  void i8(std::int8_t v) { u8(static_cast<std::uint8_t>(v)); }
  void i16(std::int16_t v) { u16(static_cast<std::uint16_t>(v)); }
  void i32(std::int32_t v) { u32(static_cast<std::uint32_t>(v)); }
  void f32(float f) {
    std::uint32_t bits;
    std::memcpy(&bits, &f, sizeof bits);
    u32(bits);
  }
  void bytes(std::span<const std::uint8_t> data) {
    for (auto b : data) u8(b);
  }
  /// Fixed-width text field, padded with NULs or cut to n.
  void text(std::string_view s, std::size_t n) {
    for (std::size_t i = 0; i < n; ++i) u8(i < s.size() ? static_cast<std::uint8_t>(s[i]) : 0);
  }
  /// u8 length, then the characters (cut to 255).
  void pstring(std::string_view s) {
    const std::size_t n = s.size() > 255 ? 255 : s.size();
    u8(static_cast<std::uint8_t>(n));
    text(s, n);
  }

  std::size_t size() const { return pos_; }
  bool ok() const { return ok_; }
  std::span<const std::uint8_t> written() const { return {out_.data(), pos_}; }

 private:
  // one store of the field on a little-endian host, byte by byte on any other
  template <class T>
  void put(T v) {
    if (sizeof(T) > out_.size() - pos_) {
      ok_ = false;
      return;
    }
    if constexpr (std::endian::native == std::endian::little) {
      std::memcpy(out_.data() + pos_, &v, sizeof(T));
    } else {
      for (std::size_t i = 0; i < sizeof(T); ++i)
        out_[pos_ + i] = static_cast<std::uint8_t>(v >> (8 * i));
    }
    pos_ += sizeof(T);
  }

  std::span<std::uint8_t> out_;
  std::size_t pos_ = 0;
  bool ok_ = true;
};

}  // namespace msp
