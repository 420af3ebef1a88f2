// The `sbfdem run` subcommand and its input check (input_check.hpp) in a translation unit of its own.
#include "cmd_run.hpp"
#include "commands.hpp"
#include "input_check.hpp"

int sbfdem_cli::run_command(int argc, char** argv) { return sbfdem_cli::run::command(argc, argv); }
void sbfdem_cli::check_run_input(std::string_view json) { run::check_scene(run::parse_scene_text(json, "scene")); }
