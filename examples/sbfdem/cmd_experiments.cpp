// The `sbfdem biaxial` and `sbfdem crush` subcommands in one translation unit: both run the
// experiments' two simulation types (rigid and breakable grains), which are compiled once here.
#include "cmd_biaxial.hpp"
#include "cmd_crush.hpp"
#include "commands.hpp"

int sbfdem_cli::biaxial_command(int argc, char** argv) { return sbfdem::cli::run_biaxial_command(argc, argv); }
int sbfdem_cli::crush_command(int argc, char** argv) { return sbfdem::cli::run_crush_command(argc, argv); }
