// The reader of `sbfdem element` under fuzzing (checks.hpp), in a translation unit of its own.
#include "checks.hpp"
#include "input_check.hpp"

void sbfdem_fuzz::read_element(std::string_view text) { sbfdem_cli::check_element_input(text); }
