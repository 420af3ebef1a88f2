#pragma once
// Entry points of the sbfdem subcommands. Each is defined in its own translation unit
// (cmd_<name>.cpp, wrapping cmd_<name>.hpp), so the program's heavy parts compile in parallel.
// argv[0] is the subcommand's name.

namespace sbfdem_cli {
int run_command(int argc, char** argv);
int element_command(int argc, char** argv);
int biaxial_command(int argc, char** argv);
int crush_command(int argc, char** argv);
}  // namespace sbfdem_cli
