// Link test: link_a.cpp and link_b.cpp (generated) each include every public header, so a
// function or variable defined in a header without `inline` is defined twice and the link fails.
// Running it checks that both translation units saw the same version.hpp.
#include "sbfdem/version.hpp"

int sbfdem_link_tu_a();
int sbfdem_link_tu_b();

int main() {
  const int expected = SBFDEM_VERSION_MAJOR * 100 + SBFDEM_VERSION_MINOR;
  return sbfdem_link_tu_a() == expected && sbfdem_link_tu_b() == expected ? 0 : 1;
}
