// The `sbfdem element` subcommand in a translation unit of its own.
#include "cmd_element.hpp"
#include "commands.hpp"

int sbfdem_cli::element_command(int argc, char** argv) { return sbfdem_cli::element::command(argc, argv); }
