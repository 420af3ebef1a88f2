#pragma once
// Two kinds of described field the program's inputs need beyond those of sbfdem/core/describe.hpp,
// understood by the reader, the writer and the field table of json_reader.hpp:
//   required<T>      a field without a default: absent from the input, it is refused as missing;
//                    its value is an example (what --print-default-config prints).
//   number_or_auto   a number, or the word "auto" (the program chooses: `sbfdem run`'s time step).
// A required choice is v.choice(name, required<E>&, names, help).
#include <type_traits>

namespace sbfdem::cli {

template <class T>
struct required {
  T value{};
};

template <class T>
struct is_required : std::false_type {};
template <class T>
struct is_required<required<T>> : std::true_type {};

struct number_or_auto {
  bool automatic = true;
  double value = 0;  // when not automatic

  static number_or_auto number(double x) { return {false, x}; }
};

}  // namespace sbfdem::cli
