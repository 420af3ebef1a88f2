// The `sbfdem crush` subcommand in a translation unit of its own.
#include "cmd_crush.hpp"
#include "commands.hpp"

int sbfdem_cli::crush_command(int argc, char** argv) { return sbfdem::cli::run_crush_command(argc, argv); }
