#pragma once
// The one JSON reader of the sbfdem program, driven by the parameter descriptions
// (sbfdem/core/describe.hpp): read_described() reads any described struct from bounded, strict
// JSON (json_parse.hpp); an absent field keeps its default, an unknown field is refused with the
// nearest known name, a value of the wrong type or outside its range is refused with its dotted
// name. to_json_described() writes a struct through the same description (--print-default-config);
// field_table.hpp lists its fields (--print-fields). Beyond the kinds of core/describe.hpp they
// understand required<T> and number_or_auto (field_kinds.hpp).
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

#include "field_kinds.hpp"
#include "json_parse.hpp"
#include "sbfdem/core/describe.hpp"
#include "sbfdem/core/error.hpp"
#include "sbfdem/core/math.hpp"

namespace sbfdem::cli {

using output_json = nlohmann::ordered_json;  // written in the order of the description

namespace reading {

template <class T>
struct is_vector : std::false_type {};
template <class T, class A>
struct is_vector<std::vector<T, A>> : std::true_type {};

template <class T>
struct is_optional : std::false_type {};
template <class T>
struct is_optional<std::optional<T>> : std::true_type {};

// A std::vector of described structs (not of numbers or points).
template <class T>
struct is_struct_vector : std::false_type {};
template <class T, class A>
struct is_struct_vector<std::vector<T, A>>
    : std::bool_constant<!std::is_arithmetic_v<T> && !std::is_same_v<T, point2<double>>> {};

inline std::string dotted(const std::string& path, std::string_view name) {
  return path.empty() ? std::string(name) : path + "." + std::string(name);
}

// What a JSON value is, for a message (never the value itself: it may be large or deep).
inline std::string kind(const input_json& j) {
  if (j.is_number_float()) return interval::number(j.get<double>());
  if (j.is_number_unsigned()) return std::to_string(j.get<std::uint64_t>());
  if (j.is_number_integer()) return std::to_string(j.get<std::int64_t>());
  if (j.is_boolean()) return j.get<bool>() ? "true" : "false";
  if (j.is_string()) return "a string";
  if (j.is_array()) return "an array";
  if (j.is_object()) return "an object";
  return "null";
}

[[noreturn]] inline void refuse(const std::string& where, const std::string& what) {
  throw config_error(where + ": " + what);
}

// " [unit]" of a field, empty when dimensionless or unitless.
inline std::string unit_suffix(const field_info& info) {
  return info.unit && *info.unit && std::string(info.unit) != "-" ? std::string(" [") + info.unit + "]" : "";
}

[[noreturn]] inline void refuse_missing(const std::string& where, const field_info& info) {
  refuse(where, "missing (a required field" +
                    (info.unit && *info.unit && std::string(info.unit) != "-" ? std::string(", in ") + info.unit
                                                                              : std::string()) +
                    ")");
}

// Edit distance of two short names (for "did you mean").
inline std::size_t distance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] != b[j - 1])});
      diagonal = up;
    }
  }
  return row[b.size()];
}

inline std::string unknown_field_message(const std::string& key, const std::vector<std::string>& known) {
  std::string best;
  std::size_t best_distance = std::max<std::size_t>(2, key.size() / 3) + 1;
  std::string all;
  for (const std::string& k : known) {
    const std::size_t d = distance(key, k);
    if (d < best_distance) best_distance = d, best = k;
    all += (all.empty() ? "" : ", ") + k;
  }
  if (!best.empty()) return "unknown field (did you mean '" + best + "'?)";
  return "unknown field (known: " + all + ")";
}

template <class E>
std::string choice_names(const choice_list<E>& names) {
  std::string all;
  for (const auto& n : names) all += std::string(all.empty() ? "\"" : ", \"") + n.first + "\"";
  return all;
}

// "[lo, hi]" of an integer type, for a message.
template <class T>
std::string integer_limits() {
  return "in [" + std::to_string(std::numeric_limits<T>::min()) + ", " + std::to_string(std::numeric_limits<T>::max()) +
         "]";
}

template <class T>
void read_value(const input_json& j, const std::string& where, T& value, const field_info& info);

// Reads an integer of type T without wrap-around: the JSON value must be an integer within both
// T's limits and the described range.
template <class T>
T read_integer(const input_json& j, const std::string& where, const field_info& info) {
  const std::string range =
      info.range.lo > -interval::inf || info.range.hi < interval::inf ? info.range.text() : integer_limits<T>();
  if (j.is_number_float()) {
    const double x = j.get<double>();
    if (x == std::floor(x)) refuse(where, "must be an integer " + range + ", got " + kind(j));
    refuse(where, "must be an integer, got " + kind(j));
  }
  if (!j.is_number()) refuse(where, "must be an integer, got " + kind(j));
  bool fits = false;
  T v{};
  if (j.is_number_unsigned()) {
    const std::uint64_t u = j.get<std::uint64_t>();
    fits = u <= static_cast<std::uint64_t>(std::numeric_limits<T>::max());
    if (fits) v = static_cast<T>(u);
  } else {
    const std::int64_t i = j.get<std::int64_t>();
    if constexpr (std::is_signed_v<T>) {
      fits = i >= static_cast<std::int64_t>(std::numeric_limits<T>::min()) &&
             i <= static_cast<std::int64_t>(std::numeric_limits<T>::max());
    } else {
      fits = i >= 0 && static_cast<std::uint64_t>(i) <= static_cast<std::uint64_t>(std::numeric_limits<T>::max());
    }
    if (fits) v = static_cast<T>(i);
  }
  if (!fits || !info.range.contains(static_cast<double>(v)))
    refuse(where, "must be an integer " + range + ", got " + kind(j));
  return v;
}

inline double read_number(const input_json& j, const std::string& where, const field_info& info) {
  if (!j.is_number()) refuse(where, "must be a number, got " + kind(j));
  const double x = j.get<double>();
  check_field_value(where, x, info);
  return x;
}

// A point [x, y]; `info.range` applies to each coordinate.
inline point2<double> read_point(const input_json& j, const std::string& where, const field_info& info) {
  if (!j.is_array() || j.size() != 2) refuse(where, "must be a point [x, y], got " + kind(j));
  return {read_number(j[0], where + "[0]", info), read_number(j[1], where + "[1]", info)};
}

// Reads the fields of one JSON object into a described struct; finish() refuses unknown keys.
class field_reader {
 public:
  field_reader(const input_json& object, std::string path) : object_(object), path_(std::move(path)) {
    if (!object_.is_object()) refuse(path_.empty() ? "input" : path_, "must be an object {...}, got " + kind(object_));
  }

  template <class T>
  void field(const char* name, T& value, const field_info& info) {
    const input_json* j = find(name);
    if constexpr (is_required<T>::value) {
      if (!j) refuse_missing(dotted(path_, name), info);
    }
    if (j) read_value(*j, dotted(path_, name), value, info);
  }

  template <class E>
  void choice(const char* name, required<E>& value, const choice_list<E>& names, const char* help) {
    if (object_.find(name) == object_.end()) {
      known_.emplace_back(name);
      refuse(dotted(path_, name), "missing (a required field: one of " + choice_names(names) + ")");
    }
    choice(name, value.value, names, help);
  }

  template <class E>
  void choice(const char* name, E& value, const choice_list<E>& names, const char*) {
    const input_json* j = find(name);
    if (!j) return;
    if (j->is_string()) {
      for (const auto& [n, e] : names) {
        if (j->get_ref<const std::string&>() == n) {
          value = e;
          return;
        }
      }
    }
    refuse(dotted(path_, name),
           "must be one of " + choice_names(names) +
               (j->is_string() ? ", got \"" + j->get<std::string>().substr(0, 40) + "\"" : ", got " + kind(*j)));
  }

  template <class Sub>
  void object(const char* name, Sub& sub) {
    if (const input_json* j = find(name)) read_value(*j, dotted(path_, name), sub, field_info{});
  }

  void finish() const {
    for (auto it = object_.begin(); it != object_.end(); ++it) {
      if (std::find(known_.begin(), known_.end(), it.key()) == known_.end())
        refuse(dotted(path_, it.key()), unknown_field_message(it.key(), known_));
    }
  }

 private:
  const input_json* find(const char* name) {
    known_.emplace_back(name);
    const auto it = object_.find(name);
    return it == object_.end() ? nullptr : &*it;
  }

  const input_json& object_;
  std::string path_;
  std::vector<std::string> known_;
};

template <class T>
void read_value(const input_json& j, const std::string& where, T& value, const field_info& info) {
  if constexpr (is_required<T>::value) {
    read_value(j, where, value.value, info);
  } else if constexpr (std::is_same_v<T, number_or_auto>) {
    if (j.is_string() && j.get_ref<const std::string&>() == "auto") {
      value = number_or_auto{};
    } else {
      if (!j.is_number())
        refuse(where, "must be a number" + unit_suffix(info) + " or \"auto\", got " +
                          (j.is_string() ? "\"" + j.get<std::string>().substr(0, 40) + "\"" : kind(j)));
      value = number_or_auto::number(read_number(j, where, info));
    }
  } else if constexpr (is_optional<T>::value) {  // null: none
    if (j.is_null()) {
      value.reset();
    } else {
      typename T::value_type item{};
      read_value(j, where, item, info);
      value = std::move(item);
    }
  } else if constexpr (std::is_same_v<T, bool>) {
    if (!j.is_boolean()) refuse(where, "must be true or false, got " + kind(j));
    value = j.get<bool>();
  } else if constexpr (std::is_integral_v<T>) {
    value = read_integer<T>(j, where, info);
  } else if constexpr (std::is_floating_point_v<T>) {
    value = static_cast<T>(read_number(j, where, info));
  } else if constexpr (std::is_same_v<T, std::string>) {
    if (!j.is_string()) refuse(where, "must be a string, got " + kind(j));
    value = j.get<std::string>();
  } else if constexpr (std::is_same_v<T, point2<double>>) {
    value = read_point(j, where, info);
  } else if constexpr (is_vector<T>::value) {
    if (!j.is_array()) refuse(where, "must be an array [...], got " + kind(j));
    check_field_length(where, j.size(), info);
    T items(j.size());
    for (std::size_t i = 0; i < j.size(); ++i) read_value(j[i], where + "[" + std::to_string(i) + "]", items[i], info);
    value = std::move(items);
  } else {  // a described struct
    field_reader r(j, where);
    describe(r, value);
    r.finish();
  }
}

// Writes every described field into a JSON object, in the order of the description.
class field_writer {
 public:
  explicit field_writer(output_json& out) : out_(out) { out_ = output_json::object(); }

  template <class T>
  void field(const char* name, T& value, const field_info&) {
    out_[name] = write_value(value);
  }
  template <class E>
  void choice(const char* name, required<E>& value, const choice_list<E>& names, const char* help) {
    choice(name, value.value, names, help);
  }
  template <class E>
  void choice(const char* name, E& value, const choice_list<E>& names, const char*) {
    for (const auto& [n, e] : names) {
      if (e == value) out_[name] = n;
    }
  }
  template <class Sub>
  void object(const char* name, Sub& sub) {
    out_[name] = write_value(sub);
  }

  template <class T>
  static output_json write_value(T& value) {
    if constexpr (is_required<T>::value) {
      return write_value(value.value);
    } else if constexpr (std::is_same_v<T, number_or_auto>) {
      return value.automatic ? output_json("auto") : output_json(value.value);
    } else if constexpr (is_optional<T>::value) {
      return value ? write_value(*value) : output_json(nullptr);
    } else if constexpr (std::is_arithmetic_v<T> || std::is_same_v<T, std::string>) {
      return value;
    } else if constexpr (std::is_same_v<T, point2<double>>) {
      return output_json::array({value.x(), value.y()});
    } else if constexpr (is_vector<T>::value) {
      output_json a = output_json::array();
      for (auto& item : value) a.push_back(write_value(item));
      return a;
    } else {
      output_json o;
      field_writer w(o);
      describe(w, value);
      return o;
    }
  }

 private:
  output_json& out_;
};

}  // namespace reading

// Reads a described struct from JSON text named `source`: every field absent from the text keeps
// the value `params` has.
template <class Params>
void read_described(std::string_view text, const std::string& source, Params& params, const input_limits& limits = {}) {
  const input_json j = parse_input(text, source, limits);
  reading::read_value(j, std::string(), params, field_info{});
}

template <class Params>
output_json to_json_described(Params params) {
  return reading::field_writer::write_value(params);
}

}  // namespace sbfdem::cli
