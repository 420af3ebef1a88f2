// The reader of `sbfdem run` under fuzzing (checks.hpp), in a translation unit of its own.
#include "checks.hpp"
#include "input_check.hpp"

void sbfdem_fuzz::read_run(std::string_view text) { sbfdem_cli::check_run_input(text); }
