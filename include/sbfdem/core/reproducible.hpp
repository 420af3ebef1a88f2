#pragma once
// Bitwise reproducibility across machines. Eigen chooses the blocking of its matrix products
// (and so the order in which a product's terms are summed) from the cache sizes it reads from the
// CPU at run time. Two machines with different caches then round the products inside an
// S-element's decomposition differently, and a run with breakage ends in different bits (measured:
// the brazilian_disc example scene ends in three different state hashes for L1/L2/L3 cache sizes
// of 16K/256K/4M, 32K/512K/256M and 64K/512K/32M). Results on one machine are deterministic either
// way.
//
// pin_product_blocking() gives Eigen fixed cache sizes, so that the same program gives the same
// bits on any x86-64 machine. It changes Eigen's process-wide setting (Eigen::setCpuCacheSizes), so
// the library never calls it: a program calls it once at start, before any computation and before
// starting threads (the sbfdem program and the test programs do).
#include <Eigen/Core>
#include <cstddef>

namespace sbfdem {

// The cache sizes the results are pinned to [bytes]: L1 64 KiB, L2 512 KiB, L3 32 MiB, the sizes
// that reproduce the state hashes first recorded in tests/regression/.
inline constexpr std::ptrdiff_t pinned_l1_cache = 64 * 1024;
inline constexpr std::ptrdiff_t pinned_l2_cache = 512 * 1024;
inline constexpr std::ptrdiff_t pinned_l3_cache = 32 * 1024 * 1024;

inline void pin_product_blocking() { Eigen::setCpuCacheSizes(pinned_l1_cache, pinned_l2_cache, pinned_l3_cache); }

}  // namespace sbfdem
