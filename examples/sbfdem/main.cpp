// sbfdem: one command-line tool, a subcommand per capability. JSON in, files and JSON out.
// Each subcommand lives in cmd_<name>.hpp (compiled alone in cmd_<name>.cpp), is declared in
// commands.hpp and is listed once in `commands` below.
#include <exception>
#include <iostream>
#include <string>

#include "commands.hpp"
#include "sbfdem/core/error.hpp"
#include "sbfdem/core/reproducible.hpp"
#include "sbfdem/version.hpp"
#include "threads_option.hpp"

namespace {

using command_fn = int (*)(int argc, char** argv);  // argv[0] is the subcommand's name

struct command {
  const char* name;
  const char* usage;
  const char* summary;
  command_fn run;
};

// One row per subcommand (add yours here).
const command commands[] = {
    {"run",
     "run SCENE.json [--out DIR] [--check] [--print-default-config] [--print-fields] [--checkpoint-every N | "
     "--checkpoint-interval S] [--resume FILE]",
     "run a DEM scene; write per-grain states (CSV) and a summary (JSON)", sbfdem_cli::run_command},
    {"biaxial",
     "biaxial [CONFIG.json] [--out DIR] [--print-default-config] [--print-fields] [--check] [--quiet] "
     "[--checkpoint-every N | --checkpoint-interval S] [--resume DIR]",
     "biaxial test with grain breakage (default: ~500 grains, 10 % axial strain); CSV, VTK, PNG",
     sbfdem_cli::biaxial_command},
    {"element", "element [--check] [--print-default-config] [--print-fields] < INPUT.json",
     "one S-element: JSON in on stdin; boundary nodes, eigenvalues, K, M, time step, stresses out on stdout",
     sbfdem_cli::element_command},
    {"crush",
     "crush [CONFIG.json] [--out DIR] [--print-default-config] [--print-fields] [--check] [--quiet] "
     "[--checkpoint-every N | --checkpoint-interval S] [--resume DIR]",
     "single-grain crushing between platens: force-displacement, breakage load, fragments", sbfdem_cli::crush_command},
    {nullptr, nullptr, nullptr, nullptr},
};

void print_help(std::ostream& out) {
  out << "sbfdem " << sbfdem::version_string
      << " - combined scaled boundary finite-discrete element method\n\n"
         "usage: sbfdem <command> [arguments]\n\ncommands:\n";
  for (const command& c : commands) {
    if (c.name) out << "  " << c.usage << "\n      " << c.summary << "\n";
  }
  out << "  --help, -h\n      this text\n  --version\n      the library version\n\n"
         "options of every command:\n"
         "  --threads N\n      threads of the simulation (default: one per core, or OMP_NUM_THREADS); "
         "the results are the same for any N\n"
         "\nrun, biaxial and crush write DIR/checkpoint.sbfck with --checkpoint-every N or --checkpoint-interval S,\n"
         "and on SIGINT/SIGTERM, where they stop after the current step and print the command that resumes them\n"
         "(--resume; README: Checkpoints and resuming).\n";
}

}  // namespace

int main(int argc, char** argv) {
  sbfdem::pin_product_blocking();  // the same bits on every machine (core/reproducible.hpp)
  if (argc < 2) {
    print_help(std::cerr);
    return 2;
  }
  const std::string name = argv[1];
  if (name == "--help" || name == "-h" || name == "help") {
    print_help(std::cout);
    return 0;
  }
  if (name == "--version") {
    std::cout << sbfdem::version_string << "\n";
    return 0;
  }
  for (const command& c : commands) {
    if (!c.name || name != c.name) continue;
    try {
      int args = argc - 1;
      sbfdem::cli::take_threads_option(args, argv + 1);
      return c.run(args, argv + 1);
    } catch (const std::exception& e) {
      std::cerr << "sbfdem " << name << ": " << e.what() << "\n";
      return 1;
    }
  }
  std::cerr << "sbfdem: unknown command '" << name << "' (see sbfdem --help)\n";
  return 2;
}
