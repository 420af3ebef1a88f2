// Link test: link_a.cpp and link_b.cpp (generated) each include every public header, so a
// function or variable defined in a header without `inline` is defined twice and the link fails.
// Running it checks that version.hpp agrees with project(VERSION) in CMakeLists.txt, passed in as
// SBFDEM_PROJECT_VERSION_{MAJOR,MINOR,PATCH,STRING}, and that both translation units saw it.
// The program is header-only (no SBFDEM_SEPARATE_COMPILATION); link_kernels.cpp calls every
// kernel, whose patch-test error must stay at round-off.
#include <cstdio>
#include <string_view>

#include "sbfdem/version.hpp"

int sbfdem_link_tu_a();
int sbfdem_link_tu_b();
double sbfdem_link_kernels();

int main() {
  const int expected = SBFDEM_PROJECT_VERSION_MAJOR * 100 + SBFDEM_PROJECT_VERSION_MINOR;
  const bool same_version = sbfdem::version_major == SBFDEM_PROJECT_VERSION_MAJOR &&
                            sbfdem::version_minor == SBFDEM_PROJECT_VERSION_MINOR &&
                            sbfdem::version_patch == SBFDEM_PROJECT_VERSION_PATCH &&
                            std::string_view(sbfdem::version_string) == SBFDEM_PROJECT_VERSION_STRING;
  const double patch_error = sbfdem_link_kernels();
  std::printf("version %s, header-only kernels: patch-test error %.3g (tolerance 1e-10)\n", sbfdem::version_string,
              patch_error);
  return same_version && sbfdem_link_tu_a() == expected && sbfdem_link_tu_b() == expected && patch_error < 1e-10 ? 0
                                                                                                                 : 1;
}
