// The last guard before a summary is written: every number in it is finite. nlohmann::json writes
// NaN and infinity as null, so a non-finite result would otherwise pass silently into the file.
#pragma once
#include <cmath>
#include <string>

#include "sbfdem/core/error.hpp"

namespace sbfdem::cli {

// Throws numerical_error naming the JSON path of the first non-finite number of `j`
// ("summary.energy.total: not finite (nan)"). Recurses over our own output, never over input.
template <class Json>
void require_finite_numbers(const Json& j, const std::string& path) {
  if (j.is_number_float()) {
    const double x = j.template get<double>();
    if (!std::isfinite(x))
      throw numerical_error(path + ": not finite (" + std::to_string(x) + "); the result is not written");
  } else if (j.is_object()) {
    for (auto it = j.begin(); it != j.end(); ++it) require_finite_numbers(it.value(), path + "." + it.key());
  } else if (j.is_array()) {
    for (std::size_t i = 0; i < j.size(); ++i) require_finite_numbers(j[i], path + "[" + std::to_string(i) + "]");
  }
}

}  // namespace sbfdem::cli
