// Checkpoints of the experiment subcommands (biaxial, crush): a test (experiments::biaxial_test or
// crush_test) runs with a step hook that writes DIR/checkpoint.sbfck (the simulation, and the
// test's progress as the section `name`) every N steps or S seconds, and on SIGINT/SIGTERM, where
// it stops the test; --resume DIR restores both before the test runs on.
#pragma once
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include "checkpoint_options.hpp"
#include "sbfdem/core/error.hpp"
#include "sbfdem/io/checkpoint.hpp"
#include "step_error.hpp"

namespace sbfdem::cli {

// The test's result, or nothing when a signal stopped it (a checkpoint written, the command that
// resumes it printed). `command` is the subcommand's name.
template <class Test, class Sim>
auto run_with_checkpoints(Test& test, Sim& sim, const checkpoint_options& o, const std::string& dir,
                          const std::string& name, const std::string& command) -> std::optional<decltype(test.run())> {
  const std::string path = dir + "/checkpoint.sbfck";
  if (!o.resume.empty()) {
    const io::checkpoint_sections extra = io::load_checkpoint(sim, path);
    const std::vector<unsigned char>* b = extra.find(name);
    if (!b)
      throw checkpoint_error("checkpoint '" + path + "': no section '" + name + "' (not written by sbfdem " + command +
                             ")");
    test.restore_progress(*b, path);
  }
  checkpoint_schedule schedule(o);
  test.set_step_hook([&] {
    const bool stop = stop_requested();
    if (stop || schedule.due(sim.stats().steps)) {
      io::save_checkpoint(sim, path, named_section(name, test.save_progress()));
      schedule.written();
    }
    return stop;
  });
  auto r = [&] {
    try {
      return test.run();
    } catch (const numerical_error& e) {
      throw at_step(sim, e);
    }
  }();
  if (!test.stopped()) return r;
  std::cout << "stopped by " << stop_signal_name() << " after step " << sim.stats().steps << "; checkpoint " << path
            << "\nresume with: sbfdem " << command << " --resume " << dir << "\n";
  return std::nullopt;
}

}  // namespace sbfdem::cli
