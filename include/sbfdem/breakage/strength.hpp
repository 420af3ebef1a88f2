#pragma once
// Weibull statistics of grain strength: the size effect sigma_f(d) = sigma_f0 (d/d0)^(-2/m) and an
// optional per-grain random strength, drawn from a generator seeded by (seed, grain id) so that the
// draw does not depend on the order in which grains are evaluated (docs/method.md §3.6).
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <string>

#include "sbfdem/core/error.hpp"

namespace sbfdem::breakage {

namespace detail {
// SplitMix64 finaliser (Steele, Lea, Flood 2014): a bijective 64-bit mixer.
inline std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}
}  // namespace detail

// A uniform number in the open interval (0, 1), a pure function of (seed, key).
inline double uniform_open01(std::uint64_t seed, std::uint64_t key) {
  const std::uint64_t bits = detail::splitmix64(seed ^ detail::splitmix64(key)) >> 11;
  return (static_cast<double>(bits) + 0.5) * 0x1.0p-53;
}

// Multiplies a criterion's nominal strengths. With reference_size = 0 and random = false it is 1.
template <class Scalar = double>
struct weibull_strength {
  Scalar reference_size = 0;  // d0 [m]; 0 switches the size effect off
  Scalar modulus = 0;         // Weibull modulus m [-], needed by the size effect and random draws
  bool random = false;        // per-grain random strength
  std::uint64_t seed = 0;     // seed of the random draws

  // Strength factor of grain `id` of equivalent diameter `size` [m]:
  // (d/d0)^(-2/m) (Weibull size effect in 2D, McDowell & Bolton 1998 with the area as the volume)
  // times (-ln U)^(1/m), U uniform in (0,1) (inverse of P_s = exp(-(sigma/sigma_0)^m)).
  Scalar factor(std::size_t id, Scalar size) const {
    if (reference_size == Scalar(0) && !random) return Scalar(1);
    if (!(modulus > 0) || !std::isfinite(modulus)) {
      throw invalid_parameter("weibull_strength.modulus must be positive and finite, got " + std::to_string(modulus));
    }
    if (!(reference_size >= 0) || !std::isfinite(reference_size)) {
      throw invalid_parameter("weibull_strength.reference_size must be >= 0 [m], got " +
                              std::to_string(reference_size));
    }
    if (!(size > 0)) {
      throw invalid_parameter("weibull_strength: grain " + std::to_string(id) + " has a non-positive size " +
                              std::to_string(size));
    }
    Scalar f(1);
    if (reference_size > 0) f = std::pow(size / reference_size, Scalar(-2) / modulus);
    if (random) {
      const Scalar u = static_cast<Scalar>(uniform_open01(seed, static_cast<std::uint64_t>(id)));
      f *= std::pow(-std::log(u), Scalar(1) / modulus);
    }
    // A tiny modulus overflows the size effect or the draw (an infinite or zero factor, or their
    // product NaN): refused, never a strength that no comparison can use.
    if (!(f > 0) || !std::isfinite(f)) {
      throw numerical_error("weibull_strength: grain " + std::to_string(id) + " of size " + std::to_string(size) +
                            " m gets a strength factor that is not a positive finite number (modulus " +
                            std::to_string(modulus) + " is too small for this size range)");
    }
    return f;
  }
};

}  // namespace sbfdem::breakage
