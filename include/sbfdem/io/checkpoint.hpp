#pragma once
// Checkpoints of a simulation: save_checkpoint(sim, path) writes the host's whole state
// (basic_simulation::save_state, simulation/state.hpp) to one file; load_checkpoint(sim, path)
// reads it back into a simulation of the same traits, and the run continues bit for bit as if it
// had never stopped (the same state_hash() at its end). The file is checkpoint_file.hpp's container
// (magic, format version, build, checksum; written to PATH.tmp and renamed) holding the section
// "simulation", "breakage" when the breakage model has state, "body" for deformable grains
// (their deformations), and any sections of the program's own
// (a driver's loop counters, its output offsets), returned by load_checkpoint.
//
//   sbfdem::io::save_checkpoint(sim, "run.sbfck");
//   sbfdem::simulation resumed(sbfdem::default_simulation_params());  // breakage model as before
//   sbfdem::io::load_checkpoint(resumed, "run.sbfck");                // throws checkpoint_error
//
// The sections' bytes are checkpoint_codec.hpp's: numbers stored exactly (IEEE bits,
// little-endian); S-elements are not stored (rebuilt on use, benchmarks/RESULTS.md "Checkpoint").
// The breakage model's configuration (criterion, split rule, parameters) is the loading
// simulation's own; the file holds its state. A load reads and checks the whole file into a
// temporary state before anything of `sim` changes.
#include <string>
#include <typeinfo>
#include <utility>
#include <vector>

#if __has_include(<cxxabi.h>)
#include <cxxabi.h>

#include <cstdlib>
#endif

#include "sbfdem/core/error.hpp"
#include "sbfdem/io/checkpoint_codec.hpp"
#include "sbfdem/io/checkpoint_file.hpp"
#include "sbfdem/simulation/simulation.hpp"
#include "sbfdem/simulation/state.hpp"

namespace sbfdem::io {

namespace detail {

// A readable type name (demangled where the compiler offers it).
inline std::string type_name(const std::type_info& t) {
#if __has_include(<cxxabi.h>)
  int status = 0;
  char* d = abi::__cxa_demangle(t.name(), nullptr, nullptr, &status);
  if (status == 0 && d) {
    std::string s(d);
    std::free(d);
    return s;
  }
#endif
  return t.name();
}

inline bool reserved_section(const std::string& name) {
  return name == "simulation" || name == "breakage" || name == "body";
}

}  // namespace detail

// The build a checkpoint of basic_simulation<Traits> belongs to: the scalar size and the traits
// type. A file of another build is refused by name.
template <class Traits>
std::string checkpoint_build() {
  using S = typename Traits::scalar_type;
  return "scalar " + std::to_string(8 * sizeof(S)) + "-bit, traits " + detail::type_name(typeid(Traits));
}

// The whole file of `sim`'s state with the program's `extra` sections (names other than
// "simulation", "breakage" and "body").
template <class Traits>
std::vector<unsigned char> checkpoint_bytes(const basic_simulation<Traits>& sim,
                                            const checkpoint_sections& extra = {}) {
  const auto state = sim.save_state();
  checkpoint_sections all;
  all.add("simulation", encode_state(state));
  if constexpr (has_model_state_v<typename Traits::breakage_model>)
    all.add("breakage", encode_model_state(state.breakage));
  if constexpr (basic_simulation<Traits>::deformable) all.add("body", encode_body_state(state.body));
  for (const auto& [name, b] : extra.items()) {
    if (detail::reserved_section(name) || all.find(name))
      throw invalid_parameter("checkpoint section '" + name + "': reserved or given twice");
    all.add(name, b);
  }
  return encode_checkpoint(checkpoint_build<Traits>(), all);
}

// Writes `sim`'s state (and `extra`) to `path` through path.tmp and a rename: a crash while
// writing leaves a previous file at `path` as it was. Throws io_error naming the file.
template <class Traits>
void save_checkpoint(const basic_simulation<Traits>& sim, const std::string& path,
                     const checkpoint_sections& extra = {}) {
  write_file_atomically(path, checkpoint_bytes(sim, extra));
}

// Restores `sim` from a whole file's bytes (`source` names it); returns the program's sections.
// Throws checkpoint_error (sim unchanged) for a truncated, corrupted, other-version or other-build
// file, or an inconsistent state.
template <class Traits>
checkpoint_sections restore_checkpoint(basic_simulation<Traits>& sim, const std::vector<unsigned char>& file,
                                       const std::string& source) {
  using state_type = typename basic_simulation<Traits>::state_type;
  const checkpoint_sections all = decode_checkpoint(file, checkpoint_build<Traits>(), source);
  const auto section = [&](const char* name) -> const std::vector<unsigned char>& {
    const std::vector<unsigned char>* b = all.find(name);
    if (!b) throw checkpoint_error("checkpoint '" + source + "': no section '" + name + "'");
    return *b;
  };
  state_type s = decode_state<state_type>(section("simulation"), source);
  if constexpr (has_model_state_v<typename Traits::breakage_model>)
    s.breakage = decode_model_state<model_state_t<typename Traits::breakage_model>>(section("breakage"), source);
  if constexpr (basic_simulation<Traits>::deformable)
    s.body = decode_body_state<decltype(s.body)>(section("body"), source);
  try {
    sim.restore_state(std::move(s));
  } catch (const invalid_parameter& e) {
    throw checkpoint_error("checkpoint '" + source + "': inconsistent state: " + e.what());
  }
  checkpoint_sections extra;
  for (const auto& [name, b] : all.items())
    if (!detail::reserved_section(name)) extra.add(name, b);
  return extra;
}

// Reads `path` into `sim` (see restore_checkpoint); io_error when it cannot be read.
template <class Traits>
checkpoint_sections load_checkpoint(basic_simulation<Traits>& sim, const std::string& path) {
  return restore_checkpoint(sim, read_whole_file(path), path);
}

}  // namespace sbfdem::io
