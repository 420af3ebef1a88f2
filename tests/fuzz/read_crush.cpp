// The reader of `sbfdem crush` under fuzzing (checks.hpp), in a translation unit of its own.
#include "checks.hpp"
#include "input_check.hpp"

void sbfdem_fuzz::read_crush(std::string_view text) { sbfdem_cli::check_crush_input(text); }
