// Box2D 2.4.1 on the same pile as bench_dem (benchmarks/dem_pile.hpp: same polygons, density,
// gravity, friction, box): time per step at equal N, with the touching contact count. Box2D is an
// impulse-based rigid-body solver (default 8 velocity / 3 position iterations, Δt = 1/60 s),
// sleeping off so that every body is solved in every step as in the DEM; continuous collision
// (time of impact) on as Box2D's default (`box2d_step/N`) or off (`box2d_step_no_ccd/N`,
// b2World::SetContinuousPhysics(false), what a user would choose for a dense pile). Built only when CMake
// finds box2d (Debian libbox2d-dev); it is not a dependency of sbfdem.
#include <benchmark/benchmark.h>
#include <box2d/box2d.h>

#include <cstddef>
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "dem_pile.hpp"

namespace {

constexpr float time_step = 1.0f / 60.0f;

struct box2d_pile {
  std::unique_ptr<b2World> world;
  std::size_t touching() const {
    std::size_t n = 0;
    for (const b2Contact* c = world->GetContactList(); c; c = c->GetNext()) n += c->IsTouching();
    return n;
  }
};

// Built and settled (300 steps = 5 s for N <= 1e4, 120 for N = 1e5) once per N and setting of
// continuous collision.
box2d_pile& settled(std::size_t n, bool continuous) {
  static std::map<std::pair<std::size_t, bool>, box2d_pile> cache;
  box2d_pile& p = cache[{n, continuous}];
  if (p.world) return p;
  const bench::pile pile = bench::make_pile(n);
  p.world = std::make_unique<b2World>(b2Vec2(0.0f, -float(pile.gravity)));
  p.world->SetAllowSleeping(false);
  p.world->SetContinuousPhysics(continuous);
  const b2BodyDef ground_def;
  b2Body* ground = p.world->CreateBody(&ground_def);
  const float w = float(pile.width), h = float(2 * pile.width + 10);
  const b2Vec2 corners[4] = {{0, h}, {0, 0}, {w, 0}, {w, h}};
  for (int k = 0; k < 3; ++k) {
    b2EdgeShape edge;
    edge.SetTwoSided(corners[k], corners[k + 1]);
    ground->CreateFixture(&edge, 0.0f);
  }
  for (const std::vector<sbfdem::vec2>& g : pile.grains) {
    sbfdem::vec2 c = sbfdem::vec2::Zero();
    for (const sbfdem::vec2& v : g) c += v / double(g.size());
    b2BodyDef def;
    def.type = b2_dynamicBody;
    def.position.Set(float(c.x()), float(c.y()));
    b2Body* body = p.world->CreateBody(&def);
    b2Vec2 local[b2_maxPolygonVertices];
    for (std::size_t k = 0; k < g.size(); ++k) local[k].Set(float(g[k].x() - c.x()), float(g[k].y() - c.y()));
    b2PolygonShape shape;
    shape.Set(local, int(g.size()));
    b2FixtureDef fixture;
    fixture.shape = &shape;
    fixture.density = float(pile.density);
    fixture.friction = 0.5f;
    body->CreateFixture(&fixture);
  }
  for (int i = 0, m = n <= 10000 ? 300 : 120; i < m; ++i) p.world->Step(time_step, 8, 3);
  return p;
}

std::size_t steps_for(std::size_t n) { return n <= 100 ? 1000 : n <= 1000 ? 200 : n <= 10000 ? 40 : 10; }

void step(benchmark::State& state, std::size_t n, bool continuous) {
  box2d_pile& p = settled(n, continuous);
  for (auto _ : state) p.world->Step(time_step, 8, 3);
  const double steps = double(state.iterations());
  state.counters["grains"] = double(n);
  state.counters["contacts"] = double(p.touching());
  state.counters["steps_per_s"] = benchmark::Counter(steps, benchmark::Counter::kIsRate);
  state.counters["grain_steps_per_s"] = benchmark::Counter(steps * double(n), benchmark::Counter::kIsRate);
  state.counters["dt"] = time_step;
  state.counters["continuous"] = continuous ? 1 : 0;
}

}  // namespace

int main(int argc, char** argv) {
  for (const bool continuous : {true, false})
    for (std::size_t n : {100, 1000, 10000, 100000})
      benchmark::RegisterBenchmark(((continuous ? "box2d_step/" : "box2d_step_no_ccd/") + std::to_string(n)).c_str(),
                                   [n, continuous](benchmark::State& s) { step(s, n, continuous); })
          ->Iterations(static_cast<benchmark::IterationCount>(steps_for(n)))
          ->Unit(benchmark::kMicrosecond);
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
