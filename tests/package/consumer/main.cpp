#include <cstdio>
#include <sbfdem/sbfdem.hpp>

int main() {
  namespace g = sbfdem::geometry;
  const g::polygon grain({{0, 0}, {2, 0}, {2, 1}, {0, 1}}, "grain 1");   // validated, stored CCW
  const auto halves = g::split(grain, g::line<double>{{1, 0}, {0, 1}});  // cut along x = 1
  std::printf("area %g -> %g + %g\n", g::area(grain), g::area(halves.left), g::area(halves.right));
  return halves && g::area(halves.left) == 1.0 && g::area(halves.right) == 1.0 ? 0 : 1;
}
