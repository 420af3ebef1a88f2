#pragma once
// Bytes of a binary file, independent of the machine: integers little-endian, floating-point
// numbers as the little-endian bytes of their IEEE-754 bits (so a double comes back bit for bit),
// length-prefixed strings. byte_writer appends to a buffer; byte_reader reads one back and refuses
// to read past its end (checkpoint_error "truncated ... section"), so a short or damaged buffer
// never turns into garbage. fnv1a_64 is the checksum (FNV-1a, 64 bits: Fowler, Noll, Vo).
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <limits>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "sbfdem/core/error.hpp"

namespace sbfdem::io {

// FNV-1a over `n` bytes, continuing from `h` (the offset basis by default).
inline std::uint64_t fnv1a_64(const unsigned char* bytes, std::size_t n, std::uint64_t h = 1469598103934665603ull) {
  for (std::size_t i = 0; i < n; ++i) h = (h ^ bytes[i]) * 1099511628211ull;
  return h;
}
inline std::uint64_t fnv1a_64(const std::string& s) {
  return fnv1a_64(reinterpret_cast<const unsigned char*>(s.data()), s.size());
}

class byte_writer {
 public:
  void u8(std::uint8_t x) { bytes_.push_back(x); }
  void u32(std::uint32_t x) { unsigned_le(x, 4); }
  void u64(std::uint64_t x) { unsigned_le(x, 8); }
  void i64(std::int64_t x) { u64(static_cast<std::uint64_t>(x)); }
  void boolean(bool x) { u8(x ? 1 : 0); }
  // Any floating-point number: its IEEE bits, so NaN payloads and signed zeros are kept too.
  template <class F>
  void real(F x) {
    static_assert(
        std::is_floating_point_v<F> && (sizeof(F) == 4 || sizeof(F) == 8) && std::numeric_limits<F>::is_iec559,
        "byte_writer::real: IEEE-754 float or double only");
    if constexpr (sizeof(F) == 8) {
      std::uint64_t b;
      std::memcpy(&b, &x, 8);
      u64(b);
    } else {
      std::uint32_t b;
      std::memcpy(&b, &x, 4);
      u32(b);
    }
  }
  void text(const std::string& s) {
    u64(s.size());
    bytes_.insert(bytes_.end(), s.begin(), s.end());
  }
  void raw(const std::vector<unsigned char>& b) { bytes_.insert(bytes_.end(), b.begin(), b.end()); }
  // The count of a list, then each item by `put(item)`.
  template <class Container, class Put>
  void list(const Container& items, Put put) {
    u64(items.size());
    for (const auto& x : items) put(x);
  }

  const std::vector<unsigned char>& bytes() const noexcept { return bytes_; }
  std::vector<unsigned char> take() { return std::move(bytes_); }

 private:
  void unsigned_le(std::uint64_t x, int n) {
    for (int i = 0; i < n; ++i) bytes_.push_back(static_cast<unsigned char>(x >> (8 * i)));
  }
  std::vector<unsigned char> bytes_;
};

class byte_reader {
 public:
  // Reads `n` bytes at `data` (which must outlive the reader); `what` names the buffer in messages.
  byte_reader(const unsigned char* data, std::size_t n, std::string what)
      : data_(data), size_(n), what_(std::move(what)) {}
  explicit byte_reader(const std::vector<unsigned char>& b, std::string what)
      : byte_reader(b.data(), b.size(), std::move(what)) {}

  std::uint8_t u8() { return static_cast<std::uint8_t>(unsigned_le(1)); }
  std::uint32_t u32() { return static_cast<std::uint32_t>(unsigned_le(4)); }
  std::uint64_t u64() { return unsigned_le(8); }
  std::int64_t i64() { return static_cast<std::int64_t>(u64()); }
  bool boolean() {
    const std::uint8_t b = u8();
    if (b > 1) fail("a flag is " + std::to_string(b) + " (neither 0 nor 1)");
    return b == 1;
  }
  template <class F>
  F real() {
    static_assert(std::is_floating_point_v<F> && (sizeof(F) == 4 || sizeof(F) == 8),
                  "byte_reader::real: float or double only");
    F x;
    if constexpr (sizeof(F) == 8) {
      const std::uint64_t b = u64();
      std::memcpy(&x, &b, 8);
    } else {
      const std::uint32_t b = u32();
      std::memcpy(&x, &b, 4);
    }
    return x;
  }
  std::string text() {
    const std::size_t n = count(1);
    std::string s(reinterpret_cast<const char*>(data_ + pos_), n);
    pos_ += n;
    return s;
  }
  std::vector<unsigned char> raw(std::size_t n) {
    need(n);
    std::vector<unsigned char> b(data_ + pos_, data_ + pos_ + n);
    pos_ += n;
    return b;
  }
  // A list count, refused when its items (of at least `min_item_bytes` each) cannot fit in what
  // is left: a damaged count never allocates gigabytes.
  std::size_t count(std::size_t min_item_bytes) {
    const std::uint64_t n = u64();
    if (min_item_bytes > 0 && n > remaining() / min_item_bytes)
      fail("a list of " + std::to_string(n) + " items does not fit in the " + std::to_string(remaining()) +
           " bytes left");
    return static_cast<std::size_t>(n);
  }
  template <class T, class Get>
  std::vector<T> list(std::size_t min_item_bytes, Get get) {
    const std::size_t n = count(min_item_bytes);
    std::vector<T> v;
    v.reserve(n);
    for (std::size_t i = 0; i < n; ++i) v.push_back(get());
    return v;
  }

  std::size_t remaining() const noexcept { return size_ - pos_; }
  std::size_t position() const noexcept { return pos_; }
  // Throws unless every byte was read (a section of another layout).
  void expect_end() const {
    if (remaining() != 0) fail(std::to_string(remaining()) + " bytes left over after the last field");
  }
  [[noreturn]] void fail(const std::string& why) const {
    throw checkpoint_error(what_ + ": " + why + " (at byte " + std::to_string(pos_) + ")");
  }

 private:
  void need(std::size_t n) const {
    if (n > remaining())
      fail("truncated: " + std::to_string(n) + " bytes needed, " + std::to_string(remaining()) + " left");
  }
  std::uint64_t unsigned_le(int n) {
    need(std::size_t(n));
    std::uint64_t x = 0;
    for (int i = 0; i < n; ++i) x |= std::uint64_t(data_[pos_ + std::size_t(i)]) << (8 * i);
    pos_ += std::size_t(n);
    return x;
  }

  const unsigned char* data_;
  std::size_t size_, pos_ = 0;
  std::string what_;
};

}  // namespace sbfdem::io
