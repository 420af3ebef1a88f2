// Checkpoints (io/checkpoint.hpp): a run stopped at step k, saved, loaded into a new simulation
// and continued ends in the same state, bit for bit, as the run never stopped (a scene with
// friction history, a servo wall, local damping and breakage with random strengths); a file that
// is truncated, corrupted, of another format version or of another build is refused saying which,
// and the simulation is unchanged; a failed write or a killed writer leaves the previous file valid.
#include <doctest/doctest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "sanitizer.hpp"
#include "sbfdem/body/deformable.hpp"
#include "sbfdem/breakage/criteria.hpp"
#include "sbfdem/breakage/model.hpp"
#include "sbfdem/breakage/strength.hpp"
#include "sbfdem/dem/damping.hpp"
#include "sbfdem/experiments/biaxial.hpp"
#include "sbfdem/experiments/breakage_settings.hpp"
#include "sbfdem/io/checkpoint.hpp"
#include "sbfdem/simulation/simulation.hpp"
#include "sbfdem/testing/grain_stub.hpp"

namespace b = sbfdem::breakage;
namespace io = sbfdem::io;
namespace fs = std::filesystem;
using sbfdem::vec2;

namespace {

struct crush_traits : sbfdem::default_traits<> {
  using damping = sbfdem::dem::local_damping;
  using breakage_model = b::stress_breakage<b::tensile_at_centre<double>>;
};
struct rigid_traits : sbfdem::default_traits<> {
  using damping = sbfdem::dem::local_damping;
};
using crush_sim = sbfdem::basic_simulation<crush_traits>;

// A unique scratch directory, removed at the end of the test.
struct scratch_dir {
  fs::path path;
  scratch_dir() {
    std::string t = (fs::temp_directory_path() / "sbfdem_test_checkpoint_XXXXXX").string();
    REQUIRE(mkdtemp(t.data()) != nullptr);
    path = t;
  }
  ~scratch_dir() {
    std::error_code ignored;
    fs::remove_all(path, ignored);
  }
  std::string file(const std::string& name) const { return (path / name).string(); }
};

crush_traits::breakage_model crush_model() {
  b::model_params mp = b::default_model_params();
  mp.guards.min_size = 0.003;
  mp.check_interval = 3;  // the check counter is state too
  mp.on_unstable_fragments = b::time_step_rule::reduce_time_step;
  // The checkpoint is under test, not the stress: one linear element per edge keeps the S-element
  // builds cheap (the resolved default made this file 20x slower).
  mp.discretisation = b::grain_discretisation::uniform();
  return crush_traits::breakage_model(b::tensile_at_centre<double>{2e3, {0.01, 3.0, true, 5}}, {}, mp);
}

sbfdem::simulation_params_for<crush_traits> crush_params() {
  sbfdem::simulation_params_for<crush_traits> p;
  p.contact.law.area_stiffness = 1e13;
  p.contact.friction.tangential_stiffness = 2e8;
  p.contact.damping.coefficient = 0.3;
  p.gravity = vec2(0, -9.81);
  p.time_step = 4e-6;
  p.time_step_safety = 0.5;  // as the crushing runs of test_breakage_model
  return p;
}

// 4 x 4 heptagons of random orientation in a box: floor, left wall, a servo-controlled right wall
// pushing in at 2e5 Pa, a platen moving down; weak grains break.
template <class Sim>
void build_crush_scene(Sim& sim) {
  const int cols = 4;
  const double cell = 0.01, w = cols * cell;
  for (int i = 0; i < cols * cols; ++i) {
    const double turn = b::uniform_open01(9, std::uint64_t(i)) * 2 * sbfdem::pi;
    const vec2 centre((i % cols + 0.5) * cell, (i / cols + 0.5) * cell);
    sim.add_grain(sbfdem::testing::regular_polygon<double>(7, 0.47 * cell, turn, centre), 2650.0);
  }
  sim.add_half_plane(vec2(0, 0), vec2(1, 0));
  sim.add_half_plane(vec2(0, 1), vec2(0, 0));
  const auto right = sim.add_half_plane(vec2(w, 0), vec2(w, 1));
  sim.add_half_plane(vec2(1, w), vec2(0, w), vec2(0, -2.0));
  sim.set_servo(right, {2e5, w, 1e-6, 0.5});
  sim.set_wall_friction(right, 0.3);
}

crush_sim new_crush_sim() { return crush_sim(crush_params(), crush_model()); }

bool has_friction_history(const crush_sim& sim) {
  for (const auto& p : sim.save_state().pairs.grain_pairs)
    if (p.history.touching && p.history.spring.norm() > 0) return true;
  return false;
}

std::vector<unsigned char> read_bytes(const std::string& path) { return io::read_whole_file(path); }
void write_bytes(const std::string& path, const std::vector<unsigned char>& b) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(b.data()), std::streamsize(b.size()));
}

// The message of the checkpoint_error a load of `path` into a new crushing simulation throws.
std::string refusal(const std::string& path) {
  crush_sim sim = new_crush_sim();
  build_crush_scene(sim);
  const std::uint64_t before = sim.state_hash();
  try {
    io::load_checkpoint(sim, path);
  } catch (const sbfdem::checkpoint_error& e) {
    CHECK(sim.state_hash() == before);  // nothing loaded
    CHECK(sim.grain_count() == 16);
    return e.what();
  }
  return "(accepted)";
}

}  // namespace

TEST_CASE("resume bit for bit: friction history, a servo wall and breakage, stopped during the crushing") {
  const scratch_dir dir;
  const std::size_t total = 1500, stop = 700;
  crush_sim whole = new_crush_sim();
  build_crush_scene(whole);
  whole.run(stop);
  const auto events_at_stop = whole.breakage().stats().events;
  REQUIRE(has_friction_history(whole));
  REQUIRE(whole.wall(2).control == sbfdem::dem::wall_control::servo);
  REQUIRE(whole.wall(2).a.x() != 0.04);  // the servo has moved the wall
  io::save_checkpoint(whole, dir.file("stop.sbfck"));
  whole.run(total - stop);
  MESSAGE("breakage events: " << events_at_stop << " before the stop, " << whole.breakage().stats().events
                              << " at the end; Δt " << whole.params().time_step);
  REQUIRE(events_at_stop > 0);
  REQUIRE(whole.breakage().stats().events > events_at_stop);  // splits after the resume too

  crush_sim resumed = new_crush_sim();  // no grains, no walls: everything comes from the file
  const io::checkpoint_sections extra = io::load_checkpoint(resumed, dir.file("stop.sbfck"));
  CHECK(extra.items().empty());
  CHECK(resumed.stats().steps == stop);
  resumed.run(total - stop);
  CHECK(resumed.state_hash() == whole.state_hash());
  CHECK(resumed.stats().steps == whole.stats().steps);
  CHECK(resumed.stats().force_evaluations == whole.stats().force_evaluations);
  CHECK(resumed.breakage().stats().elements_built == whole.breakage().stats().elements_built);
  CHECK(resumed.breakage().stats().events == whole.breakage().stats().events);
  CHECK(resumed.energy().dissipated_friction == whole.energy().dissipated_friction);
  // The strongest check: every byte of the two final states (pairs, histories, counters, energy).
  CHECK(io::checkpoint_bytes(resumed) == io::checkpoint_bytes(whole));
}

namespace {
struct deformable_crush_traits : crush_traits {
  using body_model = sbfdem::body::deformable;
};
using deformable_crush_sim = sbfdem::basic_simulation<deformable_crush_traits>;

// The crushing scene with deformable grains (E = 1e9 Pa: the elements' stable step sets Δt, the
// host's automatic step follows it and the fragments).
deformable_crush_sim new_deformable_crush_sim() {
  sbfdem::body::deformable_params body;
  body.material = {1e9, 0.25, 0, sbfdem::sbfem::plane::stress};
  auto p = crush_params();
  p.auto_time_step = true;
  return deformable_crush_sim(p, crush_model(), sbfdem::body::deformable(body));
}
}  // namespace

TEST_CASE("deformable grains resume bit for bit: their deformations are in the checkpoint") {
  const scratch_dir dir;
  // The sanitizer build runs 600 steps (the same paths, the stop before any split).
  const std::size_t total = sbfdem_test::sanitized ? 600 : 1500, stop = total / 2;
  deformable_crush_sim whole = new_deformable_crush_sim();
  build_crush_scene(whole);
  whole.run(stop);
  REQUIRE(whole.body_energy().strain > 0);  // deformed at the stop
  io::save_checkpoint(whole, dir.file("stop.sbfck"));
  whole.run(total - stop);
  MESSAGE("deformable: breakage events " << whole.breakage().stats().events << ", Δt " << whole.params().time_step);

  deformable_crush_sim resumed = new_deformable_crush_sim();
  io::load_checkpoint(resumed, dir.file("stop.sbfck"));
  CHECK(resumed.stats().steps == stop);
  resumed.run(total - stop);
  CHECK(resumed.state_hash() == whole.state_hash());  // the hash covers the displacements and velocities
  CHECK(resumed.body_energy().strain == whole.body_energy().strain);
  CHECK(resumed.body().released_energy().strain == whole.body().released_energy().strain);
  CHECK(io::checkpoint_bytes(resumed) == io::checkpoint_bytes(whole));

  // A body state that does not fit its grain's element is refused whole: the simulation unchanged.
  auto bad = whole.save_state();
  REQUIRE(!bad.body.grains.empty());
  bad.body.grains[0].velocity.pop_back();
  const std::uint64_t before = resumed.state_hash();
  CHECK_THROWS_WITH_AS(resumed.restore_state(bad), doctest::Contains("dofs saved"), sbfdem::invalid_parameter);
  CHECK(resumed.state_hash() == before);
}

TEST_CASE("save, load, save: the same bytes; the program's own sections come back") {
  const scratch_dir dir;
  crush_sim sim = new_crush_sim();
  build_crush_scene(sim);
  sim.run(200);
  io::checkpoint_sections mine;
  mine.add("driver", {1, 2, 3, 250});
  io::save_checkpoint(sim, dir.file("a.sbfck"), mine);
  crush_sim back = new_crush_sim();
  const io::checkpoint_sections extra = io::load_checkpoint(back, dir.file("a.sbfck"));
  REQUIRE(extra.find("driver") != nullptr);
  CHECK(*extra.find("driver") == std::vector<unsigned char>{1, 2, 3, 250});
  io::save_checkpoint(back, dir.file("b.sbfck"), extra);
  CHECK(read_bytes(dir.file("a.sbfck")) == read_bytes(dir.file("b.sbfck")));
  CHECK(!fs::exists(dir.file("a.sbfck.tmp")));
  io::checkpoint_sections bad;
  bad.add("simulation", {});
  CHECK_THROWS_AS(io::save_checkpoint(sim, dir.file("c.sbfck"), bad), sbfdem::invalid_parameter);
}

TEST_CASE("refused: truncated, corrupted, another version, another build, not a checkpoint") {
  const scratch_dir dir;
  crush_sim sim = new_crush_sim();
  build_crush_scene(sim);
  sim.run(100);
  const std::string good = dir.file("good.sbfck"), bad = dir.file("bad.sbfck");
  io::save_checkpoint(sim, good);
  const std::vector<unsigned char> bytes = read_bytes(good);
  REQUIRE(bytes.size() > 1000);
  CHECK(refusal(good) == "(accepted)");

  for (const std::size_t n : {std::size_t(0), std::size_t(5), std::size_t(19), bytes.size() / 2, bytes.size() - 1}) {
    CAPTURE(n);
    write_bytes(bad, std::vector<unsigned char>(bytes.begin(), bytes.begin() + std::ptrdiff_t(n)));
    const std::string m = refusal(bad);
    CHECK(m.find("truncated") != std::string::npos);
    CHECK(m.find(bad) != std::string::npos);
  }
  for (const std::size_t at : {std::size_t(30), bytes.size() / 3, bytes.size() - 9}) {
    CAPTURE(at);
    std::vector<unsigned char> c = bytes;
    c[at] ^= 0x10;
    write_bytes(bad, c);
    CHECK(refusal(bad).find("corrupted: checksum") != std::string::npos);
  }
  std::vector<unsigned char> longer = bytes;
  longer.push_back(0);
  write_bytes(bad, longer);
  CHECK(refusal(bad).find("corrupted") != std::string::npos);

  std::vector<unsigned char> v2 = bytes;
  v2[8] = 2;  // format version 2
  write_bytes(bad, v2);
  CHECK(refusal(bad).find("format version 2; this build reads version 1") != std::string::npos);

  write_bytes(bad, {'{', '"', 'a', '"', ':', '1', '}', '\n', 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0});
  CHECK(refusal(bad).find("not an sbfdem checkpoint") != std::string::npos);

  // Another build: the traits differ (no breakage model), and the message names both.
  sbfdem::basic_simulation<rigid_traits> rigid;
  rigid.add_grain(sbfdem::testing::regular_polygon<double>(5, 0.01), 2650.0);
  io::save_checkpoint(rigid, bad);
  const std::string m = refusal(bad);
  CHECK(m.find("written by another build") != std::string::npos);
  CHECK(m.find("rigid_traits") != std::string::npos);
  CHECK(m.find("crush_traits") != std::string::npos);

  CHECK_THROWS_AS(io::load_checkpoint(sim, dir.file("missing.sbfck")), sbfdem::io_error);
}

TEST_CASE("an inconsistent state is refused whole: the simulation is unchanged") {
  crush_sim sim = new_crush_sim();
  build_crush_scene(sim);
  sim.run(700);
  const std::uint64_t before = sim.state_hash();
  auto s = sim.save_state();
  REQUIRE(!s.pairs.grain_pairs.empty());
  s.grains.grains[3].id = s.grains.grains[2].id;  // a repeated id
  CHECK_THROWS_AS(sim.restore_state(s), sbfdem::invalid_parameter);
  s = sim.save_state();
  s.pairs.grain_pairs.back().second = 999;  // no such grain index
  CHECK_THROWS_AS(sim.restore_state(s), sbfdem::invalid_parameter);
  s = sim.save_state();
  s.breakage.unbreakable = {5, 2};
  CHECK_THROWS_AS(sim.restore_state(s), sbfdem::invalid_parameter);
  CHECK(sim.state_hash() == before);
  sim.restore_state(sim.save_state());  // a consistent state goes in
  CHECK(sim.state_hash() == before);
}

TEST_CASE("a failed write leaves the previous checkpoint as it was") {
  const scratch_dir dir;
  crush_sim sim = new_crush_sim();
  build_crush_scene(sim);
  sim.run(20);
  const std::string path = dir.file("run.sbfck");
  io::save_checkpoint(sim, path);
  const std::vector<unsigned char> first = read_bytes(path);
  sim.run(20);
  fs::create_directory(path + ".tmp");  // the temporary file cannot be opened
  try {
    io::save_checkpoint(sim, path);
    FAIL("the write should have failed");
  } catch (const sbfdem::io_error& e) {
    CHECK(std::string(e.what()).find(path + ".tmp") != std::string::npos);
  }
  CHECK(read_bytes(path) == first);
  CHECK(refusal(path) == "(accepted)");
  CHECK_THROWS_AS(io::save_checkpoint(sim, dir.file("no/such/dir/run.sbfck")), sbfdem::io_error);
  if (fs::exists("/dev/full") && access("/dev", W_OK) != 0) {  // not as root: /dev/full.tmp cannot exist
    CHECK_THROWS_AS(io::save_checkpoint(sim, "/dev/full"), sbfdem::io_error);
  }
}

TEST_CASE("kill -9 while writing: the previous checkpoint stays valid") {
  const scratch_dir dir;
  const std::string path = dir.file("run.sbfck");
  // A few hundred grains make a file that takes a while to encode and write.
  sbfdem::basic_simulation<rigid_traits> sim;
  for (int i = 0; i < 600; ++i)
    sim.add_grain(sbfdem::testing::regular_polygon<double>(8, 0.004, 0.1 * i, vec2(0.01 * (i % 30), 0.01 * (i / 30))),
                  2650.0);
  io::save_checkpoint(sim, path);
  for (int attempt = 0; attempt < 5; ++attempt) {
    const pid_t child = fork();
    REQUIRE(child >= 0);
    if (child == 0) {  // writes checkpoints in a loop until killed
      for (;;) io::save_checkpoint(sim, path);
    }
    std::this_thread::sleep_for(std::chrono::microseconds(3000 + 1700 * attempt));
    kill(child, SIGKILL);
    int status = 0;
    waitpid(child, &status, 0);
    CHECK(WIFSIGNALED(status));
    sbfdem::basic_simulation<rigid_traits> back;
    CHECK_NOTHROW(io::load_checkpoint(back, path));
    CHECK(back.state_hash() == sim.state_hash());
  }
}

// ---- a biaxial test stopped during the consolidation and during the shearing -----------------

namespace {
namespace ex = sbfdem::experiments;
using biaxial = ex::biaxial_test<ex::breakable_biaxial_traits>;

// tests/regression/biaxial_short.json, sheared to 1.5 %, a row every 0.1 %, frames at 0, 0.75 and 1.5 %.
ex::biaxial_params short_biaxial(const std::string& directory) {
  ex::biaxial_params p;
  p.specimen.width = 0.12;
  p.specimen.height = 0.12;
  p.specimen.seed = 2;
  p.confining_stress = 2e6;
  p.strain_rate = 4.0;
  p.target_axial_strain = 0.015;
  p.output.vtk_frames = 2;
  p.output.plots = false;
  p.output.psd_strains = {0.0, 0.01};
  p.output.directory = directory;
  return p;
}
ex::breakable_biaxial_traits::breakage_model short_model() {
  ex::breakage_settings b;
  b.check_interval = 10;
  b.discretisation = sbfdem::breakage::grain_discretisation::rule::uniform;  // as crush_model()
  return ex::make_breakage_model(b, ex::biaxial_params{}.size_cut);
}

std::string text_of(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

// Runs the test into `dir`, checkpointing after step `at`, and "dies" (stops) `more` steps later,
// having written on past the checkpoint; then a new test resumes from the checkpoint to the end.
ex::biaxial_result stop_and_resume(const fs::path& dir, unsigned long long at, unsigned long long more) {
  const std::string ck = (dir / "checkpoint.sbfck").string();
  fs::create_directories(dir);  // the recorder makes it only with its first file
  {
    biaxial t(short_biaxial(dir.string()), short_model());
    auto& sim = t.cell().sim();
    t.set_step_hook([&] {
      if (sim.stats().steps == at)
        io::save_checkpoint(sim, ck, [&] {
          io::checkpoint_sections s;
          s.add("biaxial", t.save_progress());
          return s;
        }());
      return sim.stats().steps == at + more;
    });
    t.run();
    REQUIRE(t.stopped());
  }
  biaxial t(short_biaxial(dir.string()), short_model());
  const io::checkpoint_sections extra = io::load_checkpoint(t.cell().sim(), ck);
  REQUIRE(extra.find("biaxial") != nullptr);
  t.restore_progress(*extra.find("biaxial"), ck);
  REQUIRE(t.cell().sim().stats().steps == at);
  const ex::biaxial_result r = t.run();
  CHECK(!t.stopped());
  return r;
}
}  // namespace

TEST_CASE("biaxial test resumed bit for bit: stopped in the consolidation and in the shearing") {
  const scratch_dir dir;
  const ex::biaxial_result whole = biaxial(short_biaxial(dir.file("whole")), short_model()).run();
  MESSAGE("consolidation " << whole.consolidation_steps << " steps, shearing " << whole.shearing_steps
                           << " steps, breakage events " << whole.breakage_events);
  REQUIRE(whole.consolidation_steps > 100);
  REQUIRE(whole.breakage_events > 0);
  const unsigned long long in_consolidation = whole.consolidation_steps / 2;
  const unsigned long long in_shearing = whole.consolidation_steps + whole.shearing_steps / 2;
  std::vector<std::pair<const char*, unsigned long long>> stops = {{"consolidation", in_consolidation},
                                                                   {"shearing", in_shearing}};
  // Under the sanitizers (about 25x slower) only the stop in the shearing (2 of the 3 runs): the
  // same save/restore code; the stop in the consolidation is asserted by the Release build.
  if (sbfdem_test::sanitized) stops.erase(stops.begin());
  for (const auto& stop : stops) {
    const char* name = stop.first;  // not a structured binding: CAPTURE's lambda captures it
    CAPTURE(name);
    const fs::path d = dir.path / name;
    const ex::biaxial_result r = stop_and_resume(d, stop.second, 40);
    CHECK(r.state_hash == whole.state_hash);
    CHECK(r.consolidation_steps == whole.consolidation_steps);
    CHECK(r.shearing_steps == whole.shearing_steps);
    CHECK(r.breakage_events == whole.breakage_events);
    CHECK(r.records.size() == whole.records.size());
    CHECK(r.psd.size() == whole.psd.size());
    CHECK(r.breakage_counts.elements_built == whole.breakage_counts.elements_built);
    // The files continue without a gap or a duplicate row; frames numbered on, the .pvd whole.
    for (const char* f : {"series.csv", "psd.csv", "biaxial.pvd", "frames/frame_0002.vtp"}) {
      CAPTURE(f);
      CHECK(text_of(d / f) == text_of(dir.path / "whole" / f));
    }
  }
}
