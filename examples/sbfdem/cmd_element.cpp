// The `sbfdem element` subcommand and its input check (input_check.hpp) in a translation unit of its
// own.
#include "cmd_element.hpp"
#include "commands.hpp"
#include "input_check.hpp"

int sbfdem_cli::element_command(int argc, char** argv) { return sbfdem_cli::element::command(argc, argv); }
void sbfdem_cli::check_element_input(std::string_view json) { (void)element::run_text(json); }
