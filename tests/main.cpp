// The doctest main of every test program. Eigen's product blocking is pinned first, so that the
// tests see the same bits on every machine (core/reproducible.hpp).
#define DOCTEST_CONFIG_IMPLEMENT
#include <doctest/doctest.h>

#include "sbfdem/core/reproducible.hpp"

int main(int argc, char** argv) {
  sbfdem::pin_product_blocking();
  return doctest::Context(argc, argv).run();
}
