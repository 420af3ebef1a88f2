// core: the parameter description (describe.hpp) and its range checks.
#include <doctest/doctest.h>

#include <limits>
#include <string>
#include <vector>

#include "sbfdem/core/describe.hpp"
#include "sbfdem/core/described_values.hpp"
#include "sbfdem/core/reproducible.hpp"

namespace {

struct inner_params {
  double ratio = 0.25;
  std::vector<double> sizes{0.01, 0.04};
};
template <class V>
void describe(V& v, inner_params& p) {
  v.field("ratio", p.ratio, {"-", sbfdem::interval::closed_open(0, 0.5), "a fraction"});
  v.field("sizes", p.sizes, {"m", sbfdem::interval::positive(), "sieve sizes", 2});
}

struct outer_params {
  double stiffness = 1e12;
  unsigned count = 3;
  inner_params inner{};
};
template <class V>
void describe(V& v, outer_params& p) {
  v.field("stiffness", p.stiffness, {"N/m^4", sbfdem::interval::positive(), "k"});
  v.field("count", p.count, {"-", sbfdem::interval::closed(1, 64), "how many"});
  v.object("inner", p.inner);
}

std::string refusal(const outer_params& p) {
  try {
    sbfdem::check_fields(p, "scene");
  } catch (const sbfdem::invalid_parameter& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST_CASE("interval: NaN and infinities are outside, ends open or closed as stated") {
  using sbfdem::interval;
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  CHECK_FALSE(interval::any().contains(nan));
  CHECK_FALSE(interval::any().contains(inf));
  CHECK_FALSE(interval::positive().contains(0.0));
  CHECK(interval::positive().contains(5e-324));
  CHECK(interval::closed_open(0, 0.5).contains(0.0));
  CHECK_FALSE(interval::closed_open(0, 0.5).contains(0.5));
  CHECK(interval::open_closed(0, 1).contains(1.0));
  CHECK(interval::open_closed(0, 1).text() == "in (0, 1]");
  CHECK(interval::at_least(1).text() == ">= 1");
  CHECK(interval::any().text() == "finite");
}

TEST_CASE("check_fields names the dotted field, the rule, the unit and the value") {
  outer_params p;
  CHECK(refusal(p).empty());
  p.stiffness = -1;
  CHECK(refusal(p) == "scene.stiffness: must be > 0 [N/m^4], got -1");
  p = {};
  p.stiffness = std::numeric_limits<double>::quiet_NaN();
  CHECK(refusal(p) == "scene.stiffness: must be > 0 [N/m^4], got nan");
  p = {};
  p.count = 65;
  CHECK(refusal(p) == "scene.count: must be in [1, 64], got 65");
  p = {};
  p.inner.ratio = 0.5;
  CHECK(refusal(p) == "scene.inner.ratio: must be in [0, 0.5), got 0.5");
  p = {};
  p.inner.sizes = {0.01, 0.0};
  CHECK(refusal(p) == "scene.inner.sizes[1]: must be > 0 [m], got 0");
  p.inner.sizes = {0.01};
  CHECK(refusal(p) == "scene.inner.sizes: must hold at least 2 values, got 1");
}

TEST_CASE("described_values lists the numbers in description order; has_described_values compares") {
  outer_params p;
  const std::vector<double> v = sbfdem::described_values(p);
  CHECK(v == std::vector<double>{1e12, 3, 0.25, 0.01, 0.04});
  CHECK(sbfdem::has_described_values(p, v));
  p.inner.sizes[1] = 0.05;
  CHECK_FALSE(sbfdem::has_described_values(p, v));
  p = {};
  p.inner.sizes.push_back(0.1);  // one number more
  CHECK_FALSE(sbfdem::has_described_values(p, v));
  p = {};
  p.stiffness = std::numeric_limits<double>::quiet_NaN();  // NaN equals nothing, not even itself
  CHECK_FALSE(sbfdem::has_described_values(p, sbfdem::described_values(p)));
}

TEST_CASE("pin_product_blocking gives Eigen the pinned cache sizes") {
  // tests/main.cpp pins them before any test runs; pinning again leaves them as they are.
  sbfdem::pin_product_blocking();
  CHECK(Eigen::l1CacheSize() == sbfdem::pinned_l1_cache);
  CHECK(Eigen::l2CacheSize() == sbfdem::pinned_l2_cache);
  CHECK(Eigen::l3CacheSize() == sbfdem::pinned_l3_cache);
}
