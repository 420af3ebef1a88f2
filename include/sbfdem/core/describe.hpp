#pragma once
// One description per parameter struct: `describe(visitor, params)` names every field with its
// unit, range, default (the struct's own initialiser) and help text. The same description drives
// range checks (check_fields below), the JSON readers and writers of the `sbfdem` program,
// `--print-default-config` and the generated reference of fields in the README. The library never
// depends on a JSON library: readers and writers are visitors that live with the program.
//
//   struct area_penalty_params { double area_stiffness = 1e12; };
//   template <class V>
//   void describe(V& v, area_penalty_params& p) {
//     v.field("area_stiffness", p.area_stiffness, {"N/m^4", interval::positive(), "k of F_n = k A |l_c|"});
//   }
//   check_fields(p, "contact");  // throws invalid_parameter("contact.area_stiffness: must be > 0 [N/m^4], got -1")
//
// The visitor protocol (every visitor provides these three members):
//   v.field(name, T& value, const field_info& info)
//       T: a floating-point or integral number, bool, std::string, point2<double>, or a
//       std::vector of numbers, of point2<double> or of described structs (each item is
//       described with the path name[i]), or a std::optional of one of these (absent: none).
//       `info.range` applies to each number (of a point: to each coordinate).
//   v.choice(name, E& value, const choice_list<E>& names, const char* help)
//       an enumeration written as one of the strings of `names`.
//   v.object(name, Sub& sub)
//       a nested struct: the visitor calls describe(v', sub) with the dotted path extended.
// Cross-field rules (a size smaller than another, ...) are not ranges: each struct states them in
// its own validate() function, which names the dotted fields it compares.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <optional>
#include <sstream>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "sbfdem/core/error.hpp"
#include "sbfdem/core/math.hpp"

namespace sbfdem {

// The allowed values of a number: an interval with open or closed ends. Comparisons are written
// so that NaN is outside every interval (a NaN or an overflowed value refuses, it never passes),
// and an infinite value is outside unless the interval is unbounded on that side and allow_infinite.
struct interval {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool lo_open = false, hi_open = false;
  bool allow_infinite = false;

  static constexpr double inf = std::numeric_limits<double>::infinity();
  static interval any() { return {}; }                                             // any finite number
  static interval positive() { return {0, inf, true, false}; }                     // > 0
  static interval non_negative() { return {0, inf, false, false}; }                // >= 0
  static interval at_least(double a) { return {a, inf, false, false}; }            // >= a
  static interval above(double a) { return {a, inf, true, false}; }                // > a
  static interval closed(double a, double b) { return {a, b, false, false}; }      // [a, b]
  static interval open(double a, double b) { return {a, b, true, true}; }          // (a, b)
  static interval closed_open(double a, double b) { return {a, b, false, true}; }  // [a, b)
  static interval open_closed(double a, double b) { return {a, b, true, false}; }  // (a, b]
  static interval magnitude(double m) { return {-m, m, false, false}; }            // |x| <= m

  bool contains(double x) const {
    if (!(x == x)) return false;  // NaN
    if (std::isinf(x) && !allow_infinite) return false;
    const bool above_lo = lo_open ? x > lo : x >= lo;
    const bool below_hi = hi_open ? x < hi : x <= hi;
    return above_lo && below_hi;
  }

  // "> 0", "in [0, 0.5)", ">= 1", "finite".
  std::string text() const {
    const bool has_lo = lo > -inf, has_hi = hi < inf;
    if (has_lo && has_hi)
      return std::string("in ") + (lo_open ? "(" : "[") + number(lo) + ", " + number(hi) + (hi_open ? ")" : "]");
    if (has_lo) return std::string(lo_open ? "> " : ">= ") + number(lo);
    if (has_hi) return std::string(hi_open ? "< " : "<= ") + number(hi);
    return "finite";
  }

  static std::string number(double x) {
    std::ostringstream s;
    s.precision(6);
    s << x;
    return s.str();
  }
};

// What a field is: its SI unit ("-" when dimensionless, "" for flags, names and choices), the
// allowed range of each number it holds, a one-line help text, and for lists the allowed length.
struct field_info {
  const char* unit = "";
  interval range = interval::any();
  const char* help = "";
  std::size_t min_items = 0;
  std::size_t max_items = std::numeric_limits<std::size_t>::max();
};

// The names of an enumeration's values, in the order they are documented.
template <class E>
using choice_list = std::vector<std::pair<const char*, E>>;

namespace detail {

template <class T>
inline constexpr bool is_number_v = std::is_arithmetic_v<T> && !std::is_same_v<T, bool>;

inline std::string dotted(const std::string& path, const char* name) {
  return path.empty() ? std::string(name) : path + "." + name;
}

}  // namespace detail

// Refuses `x` outside `info.range`, naming the dotted field `where`:
// "breakage.tensile_strength: must be > 0 [Pa], got -1".
inline void check_field_value(const std::string& where, double x, const field_info& info) {
  if (info.range.contains(x)) return;
  const std::string unit =
      info.unit && *info.unit && std::string(info.unit) != "-" ? std::string(" [") + info.unit + "]" : "";
  throw invalid_parameter(where + ": must be " + info.range.text() + unit + ", got " + interval::number(x));
}

// Refuses a list of `n` items outside [info.min_items, info.max_items], naming the field.
inline void check_field_length(const std::string& where, std::size_t n, const field_info& info) {
  if (n >= info.min_items && n <= info.max_items) return;
  throw invalid_parameter(where + ": must hold " +
                          (info.max_items == std::numeric_limits<std::size_t>::max()
                               ? "at least " + std::to_string(info.min_items)
                               : std::to_string(info.min_items) + " to " + std::to_string(info.max_items)) +
                          " values, got " + std::to_string(n));
}

// A visitor that refuses the first number outside its range, naming the dotted field:
// "biaxial.contact.area_stiffness: must be > 0 [N/m^4], got -1".
class field_checker {
 public:
  explicit field_checker(std::string path = {}) : path_(std::move(path)) {}

  template <class T>
  void field(const char* name, T& value, const field_info& info) {
    const std::string where = detail::dotted(path_, name);
    if constexpr (is_optional<T>::value) {
      if (value) field(name, *value, info);
    } else if constexpr (detail::is_number_v<T>) {
      check_number(where, static_cast<double>(value), info);
    } else if constexpr (std::is_same_v<T, point2<double>>) {
      check_point(where, value, info);
    } else if constexpr (is_vector<T>::value) {
      check_length(where, value.size(), info);
      for (std::size_t i = 0; i < value.size(); ++i) {
        const std::string item = where + "[" + std::to_string(i) + "]";
        if constexpr (detail::is_number_v<typename T::value_type>) {
          check_number(item, static_cast<double>(value[i]), info);
        } else if constexpr (std::is_same_v<typename T::value_type, point2<double>>) {
          check_point(item, value[i], info);
        } else {
          field_checker inner(item);
          describe(inner, value[i]);
        }
      }
    }
  }

  template <class E>
  void choice(const char*, E&, const choice_list<E>&, const char*) {}

  template <class Sub>
  void object(const char* name, Sub& sub) {
    field_checker inner(detail::dotted(path_, name));
    describe(inner, sub);
  }

 private:
  template <class T>
  struct is_optional : std::false_type {};
  template <class T>
  struct is_optional<std::optional<T>> : std::true_type {};
  template <class T>
  struct is_vector : std::false_type {};
  template <class T, class A>
  struct is_vector<std::vector<T, A>> : std::true_type {};

  static void check_number(const std::string& where, double x, const field_info& info) {
    check_field_value(where, x, info);
  }
  static void check_point(const std::string& where, const point2<double>& p, const field_info& info) {
    check_number(where + "[0]", p.x(), info);
    check_number(where + "[1]", p.y(), info);
  }
  static void check_length(const std::string& where, std::size_t n, const field_info& info) {
    check_field_length(where, n, info);
  }

  std::string path_;
};

// Checks every described field of `params` against its range; `path` prefixes the field names.
template <class Params>
void check_fields(const Params& params, const std::string& path = {}) {
  Params copy = params;  // describe() takes a mutable reference (readers write through it)
  field_checker checker(path);
  describe(checker, copy);
}

}  // namespace sbfdem
