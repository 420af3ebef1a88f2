// The `sbfdem run` subcommand in a translation unit of its own.
#include "cmd_run.hpp"
#include "commands.hpp"

int sbfdem_cli::run_command(int argc, char** argv) { return sbfdem_cli::run::command(argc, argv); }
