#pragma once
// The input checks of the sbfdem subcommands, in process: each reads JSON text exactly as its
// subcommand reads its input and checks everything the subcommand checks before its first step
// (`sbfdem <command> --check` calls the same function). Bad input throws a sbfdem::error naming
// the dotted field; good input returns. Used by the fuzz targets and the tests.
#include <string>
#include <string_view>

#include "cmd_biaxial.hpp"
#include "cmd_crush.hpp"
#include "cmd_element.hpp"
#include "cmd_run.hpp"

namespace sbfdem_cli {

// A scene of `sbfdem run`.
inline void check_run_input(std::string_view json) { run::check_scene(run::parse_scene_text(json, "scene")); }

// The input of `sbfdem element`.
inline void check_element_input(std::string_view json) { (void)element::run_text(json); }

// A configuration of `sbfdem biaxial`.
inline void check_biaxial_input(std::string_view json) {
  sbfdem::cli::check_config(sbfdem::cli::read_config_text<sbfdem::cli::biaxial_config>(json, "configuration"));
}

// A configuration of `sbfdem crush`.
inline void check_crush_input(std::string_view json) {
  sbfdem::cli::check_config(sbfdem::cli::read_config_text<sbfdem::cli::crush_config>(json, "configuration"));
}

}  // namespace sbfdem_cli
