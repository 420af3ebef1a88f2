#pragma once
// Entry points of the sbfdem subcommands, defined in translation units of their own (cmd_run.cpp,
// cmd_element.cpp; cmd_experiments.cpp for biaxial and crush, which share their simulation types),
// so the program's heavy parts compile in parallel without compiling anything twice.
// argv[0] is the subcommand's name.

namespace sbfdem_cli {
int run_command(int argc, char** argv);
int element_command(int argc, char** argv);
int biaxial_command(int argc, char** argv);
int crush_command(int argc, char** argv);
}  // namespace sbfdem_cli
