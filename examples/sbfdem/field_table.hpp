#pragma once
// The reference of a described struct's fields: field_table<Params>() is one Markdown row per
// field (dotted name, unit, default, range, help), what --print-fields prints and the README's
// tables hold (a test keeps them equal).
#include <cstddef>
#include <limits>
#include <string>
#include <type_traits>
#include <utility>

#include "field_kinds.hpp"
#include "json_reader.hpp"
#include "sbfdem/core/describe.hpp"
#include "sbfdem/core/math.hpp"

namespace sbfdem::cli {

namespace reading {

// One Markdown row per described field: dotted name, unit, default, range, help. A required
// field shows "(required)" as its default; note() prefixes the help of the rows that follow (the
// alternatives of a choice: "type \"mohr_coulomb\": ...").
class field_lister {
 public:
  field_lister(std::string& rows, std::string path, std::string note = {})
      : rows_(rows), path_(std::move(path)), note_(std::move(note)) {}

  void note(std::string text) { note_ = std::move(text); }
  const std::string& current_note() const { return note_; }

  template <class T>
  void field(const char* name, T& value, const field_info& info) {
    if constexpr (is_required<T>::value) {
      list(name, value.value, info, "(required)");
    } else {
      list(name, value, info, "`" + field_writer::write_value(value).dump() + "`");
    }
  }
  template <class E>
  void choice(const char* name, required<E>& value, const choice_list<E>& names, const char* help) {
    row(dotted(path_, name), "", "(required)", "one of " + choice_names(names), help);
    (void)value;
  }
  template <class E>
  void choice(const char* name, E& value, const choice_list<E>& names, const char* help) {
    std::string current;
    for (const auto& [n, e] : names) {
      if (e == value) current = std::string("`\"") + n + "\"`";
    }
    row(dotted(path_, name), "", current, "one of " + choice_names(names), help);
  }
  template <class Sub>
  void object(const char* name, Sub& sub) {
    field_lister inner(rows_, dotted(path_, name), note_);
    describe(inner, sub);
  }

 private:
  template <class T>
  static std::string range_of(const field_info& info) {
    if constexpr (is_optional<T>::value) {
      return "null or " + range_of<typename T::value_type>(info);
    } else if constexpr (std::is_same_v<T, number_or_auto>) {
      return "\"auto\" or a number " + info.range.text();
    } else if constexpr (std::is_same_v<T, bool> || std::is_same_v<T, std::string>) {
      return "";
    } else if constexpr (std::is_same_v<T, point2<double>>) {
      return "[x, y], each " + info.range.text();
    } else if constexpr (is_vector<T>::value) {
      if constexpr (std::is_arithmetic_v<typename T::value_type>) return items(info) + ", each " + info.range.text();
      return items(info);
    } else if constexpr (std::is_integral_v<T>) {
      const bool bounded = info.range.lo > -interval::inf || info.range.hi < interval::inf;
      return "integer " + (bounded ? info.range.text() : integer_limits<T>());
    } else if constexpr (std::is_arithmetic_v<T>) {
      return info.range.text();
    } else {
      return "an object";
    }
  }

  // A described struct (a block of fields), as opposed to a value.
  template <class T>
  static constexpr bool is_block =
      !std::is_arithmetic_v<T> && !std::is_same_v<T, std::string> && !std::is_same_v<T, point2<double>> &&
      !std::is_same_v<T, number_or_auto> && !is_vector<T>::value && !is_optional<T>::value;

  template <class T>
  void list(const char* name, T& value, const field_info& info, const std::string& def) {
    if constexpr (is_struct_vector<T>::value) {
      row(dotted(path_, name), "", def, items(info), info.help);
      typename T::value_type item{};
      field_lister inner(rows_, dotted(path_, name) + "[i]", note_);
      describe(inner, item);
    } else if constexpr (is_optional<T>::value) {
      if constexpr (is_block<typename T::value_type>) {  // an optional block: null, or its fields
        row(dotted(path_, name), "", def, "null or an object", info.help);
        typename T::value_type block{};
        field_lister inner(rows_, dotted(path_, name), note_);
        describe(inner, block);
      } else {
        row(dotted(path_, name), info.unit, def, range_of<T>(info), info.help);
      }
    } else if constexpr (is_block<T>) {
      row(dotted(path_, name), "", def, "an object", info.help);
      field_lister inner(rows_, dotted(path_, name), note_);
      describe(inner, value);
    } else {
      row(dotted(path_, name), info.unit, def, range_of<T>(info), info.help);
    }
  }

  static std::string items(const field_info& info) {
    const bool bounded = info.max_items != std::numeric_limits<std::size_t>::max();
    return bounded ? std::to_string(info.min_items) + " to " + std::to_string(info.max_items) + " items"
                   : "at least " + std::to_string(info.min_items) + " items";
  }
  void row(const std::string& name, const char* unit, const std::string& def, const std::string& range,
           const char* help) {
    rows_ += "| `" + name + "` | " + (unit && *unit ? unit : "") + " | " + def + " | " + range + " | " + escape(note_) +
             escape(help) + " |\n";
  }
  static std::string escape(const std::string& text) {
    std::string s;
    for (const char c : text) s += c == '|' ? std::string("\\|") : std::string(1, c);
    return s;
  }

  std::string& rows_;
  std::string path_;
  std::string note_;
};

}  // namespace reading

// The Markdown table of every field of Params (its defaults are those of Params{}).
template <class Params>
std::string field_table(Params params = Params{}) {
  std::string rows = "| field | unit | default | range | description |\n|---|---|---|---|---|\n";
  reading::field_lister lister(rows, "");
  describe(lister, params);
  return rows;
}

}  // namespace sbfdem::cli
