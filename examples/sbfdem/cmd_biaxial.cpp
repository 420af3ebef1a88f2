// The `sbfdem biaxial` subcommand in a translation unit of its own.
#include "cmd_biaxial.hpp"
#include "commands.hpp"

int sbfdem_cli::biaxial_command(int argc, char** argv) { return sbfdem::cli::run_biaxial_command(argc, argv); }
