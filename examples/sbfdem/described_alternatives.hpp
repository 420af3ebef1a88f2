#pragma once
// A field that chooses among alternatives, each with fields of its own (the contact law of a
// scene, its breakage criterion): describe_alternatives() describes it for every visitor of
// json_reader.hpp and field_table.hpp.
#include <cstddef>
#include <string>
#include <type_traits>
#include <utility>
#include <variant>

#include "field_kinds.hpp"
#include "field_table.hpp"
#include "sbfdem/core/describe.hpp"

namespace sbfdem::cli {

// Alternative `index` of a std::variant with its default value.
template <class Variant, std::size_t... I>
Variant default_alternative(std::size_t index, std::index_sequence<I...>) {
  Variant out;
  ((index == I ? (void)(out = std::variant_alternative_t<I, Variant>{}) : void()), ...);
  return out;
}
template <class Variant>
Variant default_alternative(std::size_t index) {
  return default_alternative<Variant>(index, std::make_index_sequence<std::variant_size_v<Variant>>{});
}

// A choice among the alternatives of a std::variant by name (the field `key`), then the chosen
// alternative's own fields beside it in the same object, as dem::contact_law_variant's describe()
// does for "law"; `make(i)` is alternative i with its defaults. A reader that reads another name
// switches to that alternative before reading its fields. The field table lists every
// alternative's fields, each row marked with its alternative ("type \"tensile\": ...").
template <class V, class Variant, class Make>
void describe_alternatives(V& v, const char* key, Variant& held, const choice_list<std::size_t>& names, Make make,
                           const char* help, bool is_required = false) {
  std::size_t which = held.index();
  if (is_required) {
    required<std::size_t> r{which};
    v.choice(key, r, names, help);
    which = r.value;
  } else {
    v.choice(key, which, names, help);
  }
  if constexpr (std::is_same_v<V, reading::field_lister>) {
    const std::string outer = v.current_note();
    for (const auto& [name, i] : names) {
      Variant alternative = make(i);
      v.note(outer + key + " \"" + name + "\": ");
      std::visit([&](auto& a) { describe(v, a); }, alternative);
    }
    v.note(outer);
  } else {
    if (which != held.index()) held = make(which);
    std::visit([&](auto& a) { describe(v, a); }, held);
  }
}

}  // namespace sbfdem::cli
