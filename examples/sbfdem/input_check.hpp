#pragma once
// The input checks of the sbfdem subcommands, in process: each reads JSON text exactly as its
// subcommand reads its input and checks everything the subcommand checks before its first step
// (`sbfdem <command> --check` calls the same code). Bad input throws a sbfdem::error naming the
// dotted field; good input returns. Used by the fuzz targets and the corpus replay (tests/fuzz/).
// Defined with their subcommands (cmd_run.cpp, cmd_element.cpp, cmd_experiments.cpp), so a build
// compiles each reader once, for the program and the fuzzing alike.
#include <string_view>

namespace sbfdem_cli {

// A scene of `sbfdem run`.
void check_run_input(std::string_view json);
// The input of `sbfdem element`.
void check_element_input(std::string_view json);
// A configuration of `sbfdem biaxial`.
void check_biaxial_input(std::string_view json);
// A configuration of `sbfdem crush`.
void check_crush_input(std::string_view json);

}  // namespace sbfdem_cli
