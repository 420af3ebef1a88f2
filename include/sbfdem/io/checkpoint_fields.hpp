#pragma once
// Field lists that both write and read a checkpoint section. A state struct's fields are listed
// once, in file order, by a function template over the codec and the struct's constness,
//
//   template <class Codec, class Wall>   // Wall: const dem::wall<S> to write, dem::wall<S> to read
//   void wall_fields(Codec& c, Wall& w) { c(w.id); c.choice(w.kind, 2, "a wall kind"); c(w.a); ... }
//
// and field_writer (to a byte_writer) or field_reader (from a byte_reader) walks it: the same list
// gives both directions, so they cannot drift apart. Each value is stored by its type
// (binary_codec.hpp): bool as a flag, floating point as its IEEE bits, 32-bit unsigned integers in
// 4 bytes, other unsigned integers in 8, signed ones as 64-bit, text and lists with their length,
// a point as its two coordinates, a std::array as its items. A parameter struct with a describe()
// (core/describe.hpp) is stored field by field through described(): described_writer /
// described_reader.
#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "sbfdem/core/describe.hpp"
#include "sbfdem/core/math.hpp"
#include "sbfdem/geometry/polygon.hpp"
#include "sbfdem/io/binary_codec.hpp"

namespace sbfdem::io {

namespace detail {
template <class T>
struct is_std_vector : std::false_type {};
template <class T, class A>
struct is_std_vector<std::vector<T, A>> : std::true_type {};
template <class T>
struct is_std_optional : std::false_type {};
template <class T>
struct is_std_optional<std::optional<T>> : std::true_type {};
template <class T>
struct is_std_array : std::false_type {};
template <class T, std::size_t N>
struct is_std_array<std::array<T, N>> : std::true_type {};
template <class T>
struct is_point : std::false_type {};
template <class S>
struct is_point<point2<S>> : std::true_type {};

// The fewest bytes one stored value of type T takes (a list's count check, byte_reader::count).
template <class T>
constexpr std::size_t stored_bytes() {
  if constexpr (std::is_same_v<T, bool>) {
    return 1;
  } else if constexpr (std::is_floating_point_v<T>) {
    return sizeof(T);
  } else if constexpr (std::is_integral_v<T>) {
    return std::is_unsigned_v<T> && sizeof(T) == 4 ? 4 : 8;
  } else if constexpr (is_point<T>::value) {
    return 2 * sizeof(typename T::Scalar);
  } else {
    return 8;  // a text's or a list's length
  }
}
}  // namespace detail

// Writes the fields a field list visits.
class field_writer {
 public:
  explicit field_writer(byte_writer& w) : w_(w) {}

  template <class T>
  void operator()(const T& v) {
    if constexpr (std::is_same_v<T, bool>) {
      w_.boolean(v);
    } else if constexpr (std::is_floating_point_v<T>) {
      w_.real(v);
    } else if constexpr (std::is_integral_v<T> && std::is_signed_v<T>) {
      w_.i64(static_cast<std::int64_t>(v));
    } else if constexpr (std::is_integral_v<T> && sizeof(T) == 4) {
      w_.u32(v);
    } else if constexpr (std::is_integral_v<T> && sizeof(T) == 8) {
      w_.u64(v);
    } else if constexpr (std::is_same_v<T, std::string>) {
      w_.text(v);
    } else if constexpr (detail::is_point<T>::value) {
      w_.real(v.x());
      w_.real(v.y());
    } else if constexpr (detail::is_std_array<T>::value) {
      for (const auto& x : v) (*this)(x);
    } else {
      static_assert(detail::is_std_vector<T>::value, "field_writer: no stored form for this type");
      w_.u64(v.size());
      for (const auto& x : v) (*this)(x);
    }
  }
  // A list of structs, each by `item(codec, x)` (its field list); `min_bytes` is the reader's.
  template <class T, class Item>
  void list(const std::vector<T>& v, std::size_t /*min_bytes*/, Item item) {
    w_.u64(v.size());
    for (const T& x : v) item(*this, x);
  }
  // An enumeration of `count` values (0 .. count - 1) in one byte; `what` is the reader's.
  template <class E>
  void choice(const E& e, std::uint8_t /*count*/, const char* /*what*/) {
    w_.u8(static_cast<std::uint8_t>(e));
  }
  // A convex polygon's vertices; `refusal(n)` is the reader's message for fewer than 3.
  template <class S, class Refusal>
  void polygon(const geometry::convex_polygon<S>& p, Refusal /*refusal*/) {
    (*this)(p.vertices());
  }
  // A parameter struct with a describe() (core/describe.hpp), field by field.
  template <class P>
  void described(const P& p);

 private:
  byte_writer& w_;
};

// Reads the fields a field list visits, refusing (checkpoint_error) what no writer wrote.
class field_reader {
 public:
  explicit field_reader(byte_reader& r) : r_(r) {}

  template <class T>
  void operator()(T& v) {
    if constexpr (std::is_same_v<T, bool>) {
      v = r_.boolean();
    } else if constexpr (std::is_floating_point_v<T>) {
      v = r_.real<T>();
    } else if constexpr (std::is_integral_v<T> && std::is_signed_v<T>) {
      v = static_cast<T>(r_.i64());
    } else if constexpr (std::is_integral_v<T> && sizeof(T) == 4) {
      v = r_.u32();
    } else if constexpr (std::is_integral_v<T> && sizeof(T) == 8) {
      v = static_cast<T>(r_.u64());
    } else if constexpr (std::is_same_v<T, std::string>) {
      v = r_.text();
    } else if constexpr (detail::is_point<T>::value) {
      using S = typename T::Scalar;
      const S x = r_.real<S>();
      v = T(x, r_.real<S>());
    } else if constexpr (detail::is_std_array<T>::value) {
      for (auto& x : v) (*this)(x);
    } else {
      static_assert(detail::is_std_vector<T>::value, "field_reader: no stored form for this type");
      v = r_.list<typename T::value_type>(detail::stored_bytes<typename T::value_type>(), [&] {
        typename T::value_type x{};
        (*this)(x);
        return x;
      });
    }
  }
  template <class T, class Item>
  void list(std::vector<T>& v, std::size_t min_bytes, Item item) {
    v = r_.list<T>(min_bytes, [&] {
      T x{};
      item(*this, x);
      return x;
    });
  }
  template <class E>
  void choice(E& e, std::uint8_t count, const char* what) {
    const std::uint8_t x = r_.u8();
    if (x >= count)
      r_.fail(std::string(what) + " is " + std::to_string(x) + " (of " + std::to_string(count) + " kinds)");
    e = static_cast<E>(x);
  }
  template <class S, class Refusal>
  void polygon(geometry::convex_polygon<S>& p, Refusal refusal) {
    std::vector<point2<S>> v;
    (*this)(v);
    if (v.size() < 3) r_.fail(refusal(v.size()));
    p = geometry::convex_polygon<S>::from_valid_ccw(std::move(v));
  }
  template <class P>
  void described(P& p);

  // Throws unless every byte was read (a section of another layout).
  void expect_end() const { r_.expect_end(); }
  [[noreturn]] void fail(const std::string& why) const { r_.fail(why); }

 private:
  byte_reader& r_;
};

// Writes every described field (core/describe.hpp) of a parameter struct exactly: numbers by
// type (floating point as IEEE bits, integers as 64 bits), flags, texts, points, lists with their
// length, choices as their value.
class described_writer {
 public:
  explicit described_writer(byte_writer& w) : w_(w) {}
  template <class T>
  void field(const char*, T& value, const field_info&) {
    put(value);
  }
  template <class E>
  void choice(const char*, E& value, const choice_list<E>&, const char*) {
    w_.u64(static_cast<std::uint64_t>(value));  // an enumeration's or an index's value
  }
  template <class Sub>
  void object(const char*, Sub& sub) {
    describe(*this, sub);
  }

 private:
  template <class T>
  void put(T& v) {
    if constexpr (std::is_same_v<T, bool>)
      w_.boolean(v);
    else if constexpr (std::is_floating_point_v<T>)
      w_.real(v);
    else if constexpr (std::is_integral_v<T>)
      w_.u64(static_cast<std::uint64_t>(v));
    else if constexpr (std::is_same_v<T, std::string>)
      w_.text(v);
    else if constexpr (std::is_same_v<T, point2<double>>)
      w_.real(v.x()), w_.real(v.y());
    else if constexpr (detail::is_std_vector<T>::value) {
      w_.u64(v.size());
      for (auto& x : v) put(x);
    } else if constexpr (detail::is_std_optional<T>::value) {
      w_.boolean(v.has_value());
      if (v) put(*v);
    } else {
      describe(*this, v);
    }
  }
  byte_writer& w_;
};

// Reads what described_writer wrote into a parameter struct; a choice must be one of its values.
class described_reader {
 public:
  explicit described_reader(byte_reader& r) : r_(r) {}
  template <class T>
  void field(const char*, T& value, const field_info&) {
    get(value);
  }
  template <class E>
  void choice(const char* name, E& value, const choice_list<E>& names, const char*) {
    const std::uint64_t x = r_.u64();
    for (const auto& item : names)
      if (static_cast<std::uint64_t>(item.second) == x) {
        value = item.second;
        return;
      }
    r_.fail(std::string("parameter choice '") + name + "' has no value " + std::to_string(x));
  }
  template <class Sub>
  void object(const char*, Sub& sub) {
    describe(*this, sub);
  }

 private:
  template <class T>
  void get(T& v) {
    if constexpr (std::is_same_v<T, bool>)
      v = r_.boolean();
    else if constexpr (std::is_floating_point_v<T>)
      v = r_.real<T>();
    else if constexpr (std::is_integral_v<T>)
      v = static_cast<T>(r_.u64());
    else if constexpr (std::is_same_v<T, std::string>)
      v = r_.text();
    else if constexpr (std::is_same_v<T, point2<double>>) {
      const double x = r_.real<double>();
      v = point2<double>(x, r_.real<double>());
    } else if constexpr (detail::is_std_vector<T>::value) {
      v.resize(r_.count(1));
      for (auto& x : v) get(x);
    } else if constexpr (detail::is_std_optional<T>::value) {
      if (r_.boolean()) {
        typename T::value_type x{};
        get(x);
        v = std::move(x);
      } else {
        v.reset();
      }
    } else {
      describe(*this, v);
    }
  }
  byte_reader& r_;
};

template <class P>
void field_writer::described(const P& p) {
  P copy = p;  // describe() takes a mutable reference
  described_writer dw(w_);
  describe(dw, copy);
}
template <class P>
void field_reader::described(P& p) {
  described_reader dr(r_);
  describe(dr, p);
}

// A section's bytes from the field list `fields(visitor, value)`, and back: the reader refuses bytes
// that are not such a section (checkpoint_error naming `where`).
template <class T, class Fields>
std::vector<unsigned char> encode_section(const T& value, Fields fields) {
  byte_writer w;
  field_writer c(w);
  fields(c, value);
  return w.take();
}
template <class T, class Fields>
T decode_section(const std::vector<unsigned char>& bytes, const std::string& where, Fields fields) {
  byte_reader r(bytes, where);
  field_reader c(r);
  T value;
  fields(c, value);
  c.expect_end();
  return value;
}

}  // namespace sbfdem::io
