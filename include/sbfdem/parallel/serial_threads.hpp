#pragma once
// The threading policy of the host (Traits::threads) runs the per-pair and per-grain loops of a
// step. A policy has
//   thread_count()                 the most threads it uses (per-thread scratch is sized by it);
//   for_blocks(n, block, body)     body(begin, end, thread) for every block [begin, end) of the
//                                  fixed partition [0, block), [block, 2 block), ... of [0, n),
//                                  each block on one thread (0 <= thread < thread_count()), its
//                                  items in order.
// The partition does not depend on the thread count, and when bodies throw, the exception of the
// lowest block is the one rethrown; so a body that writes only the slots of its own items gives the
// same bits under every policy and thread count (the host then sums the slots in a fixed order).
//
// serial_threads, the default: every block in order on the calling thread. No OpenMP, no cost.
#include <algorithm>
#include <cstddef>

namespace sbfdem::parallel {

struct serial_threads {
  static constexpr std::size_t thread_count() noexcept { return 1; }

  // `block` >= 1.
  template <class Body>
  void for_blocks(std::size_t n, std::size_t block, Body&& body) const {
    for (std::size_t b = 0; b < n; b += block) body(b, std::min(n, b + block), std::size_t(0));
  }
};

}  // namespace sbfdem::parallel
