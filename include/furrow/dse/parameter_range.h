#pragma once
/// @file
/// Design-parameter ranges for design-space exploration: a continuous range
/// sampled with a fixed step, expanded to exact grid values.
///
/// The i-th value is min + i * step (one multiplication, never accumulated),
/// for i = 0..n-1 with n = floor((max - min) / step + 1e-9) + 1, so that a
/// range such as 1.0:0.2:2.0 yields exactly six values ending at 2.0 rather
/// than losing or overshooting the last one to rounding. The last value is
/// snapped to max when it lies within 1e-9 steps of it.

#include <cstddef>
#include <string>
#include <vector>

namespace furrow {

/// A continuous range [min, max] sampled every `step`.
struct ParameterRange {
  double min = 0.0;   ///< First value.
  double max = 0.0;   ///< Last value, >= min.
  double step = 1.0;  ///< Spacing, > 0.

  /// False with a message naming the field, value and range if invalid.
  bool IsValid(std::string* error) const;
  /// Number of grid values.
  std::size_t size() const;
  /// The grid values; throws ArgumentError if invalid.
  std::vector<double> Values() const;
};

/// All combinations of the given value lists (Cartesian product), the last
/// list varying fastest. An empty input gives one empty combination.
std::vector<std::vector<double>> CartesianProduct(
    const std::vector<std::vector<double>>& lists);

}  // namespace furrow
