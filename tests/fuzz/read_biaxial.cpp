// The reader of `sbfdem biaxial` under fuzzing (checks.hpp), in a translation unit of its own.
#include "checks.hpp"
#include "input_check.hpp"

void sbfdem_fuzz::read_biaxial(std::string_view text) { sbfdem_cli::check_biaxial_input(text); }
