// The `sbfdem biaxial` and `sbfdem crush` subcommands and their input checks (input_check.hpp) in one
// translation unit: both run the experiments' two simulation types (rigid and breakable grains),
// which are compiled once here.
#include "cmd_biaxial.hpp"
#include "cmd_crush.hpp"
#include "commands.hpp"
#include "input_check.hpp"

int sbfdem_cli::biaxial_command(int argc, char** argv) { return sbfdem::cli::run_biaxial_command(argc, argv); }
int sbfdem_cli::crush_command(int argc, char** argv) { return sbfdem::cli::run_crush_command(argc, argv); }
void sbfdem_cli::check_biaxial_input(std::string_view json) {
  sbfdem::cli::check_config(sbfdem::cli::read_config_text<sbfdem::cli::biaxial_config>(json, "configuration"));
}
void sbfdem_cli::check_crush_input(std::string_view json) {
  sbfdem::cli::check_config(sbfdem::cli::read_config_text<sbfdem::cli::crush_config>(json, "configuration"));
}
