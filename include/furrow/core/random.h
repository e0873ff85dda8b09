#pragma once
/// @file
/// Seeded random numbers whose sequences are fixed by this code, not by the
/// standard library's distribution implementations: the same seed gives the
/// same numbers on every platform with IEEE doubles and a correctly rounded
/// libm log/sqrt/cos.

#include <cmath>
#include <cstdint>
#include <random>

#include "furrow/core/angles.h"

namespace furrow {

/// Derives an independent stream seed from a run seed and a stream id
/// (SplitMix64 finaliser), so that each sensor has its own sequence.
constexpr std::uint64_t DeriveSeed(std::uint64_t seed, std::uint64_t stream) {
  std::uint64_t z = seed + 0x9E3779B97F4A7C15ULL * (stream + 1);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

/// A seeded generator of uniform and Gaussian numbers.
class Random {
 public:
  explicit Random(std::uint64_t seed) : engine_(seed) {}

  /// Uniform in [0, 1), 53 random bits.
  double Uniform() {
    return static_cast<double>(engine_() >> 11) * 0x1.0p-53;
  }

  /// Standard normal N(0, 1) by the Box-Muller transform.
  double Normal() {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    double u1 = Uniform();
    while (u1 <= 0.0) u1 = Uniform();
    const double u2 = Uniform();
    const double r = std::sqrt(-2.0 * std::log(u1));
    spare_ = r * std::sin(2.0 * kPi * u2);
    has_spare_ = true;
    return r * std::cos(2.0 * kPi * u2);
  }

  /// Normal with the given mean and standard deviation (>= 0).
  double Normal(double mean, double stddev) {
    return stddev > 0.0 ? mean + stddev * Normal() : mean;
  }

 private:
  std::mt19937_64 engine_;
  bool has_spare_ = false;
  double spare_ = 0.0;
};

}  // namespace furrow
