#pragma once
/// @file
/// Design-parameter ranges for design-space exploration: a continuous range
/// sampled with a fixed step; its i-th grid value is computed on demand
/// (Value), so a long range costs no memory.
///
/// The i-th value is min + i * step (one multiplication, never accumulated),
/// for i = 0..n-1 with n = floor((max - min) / step + 1e-9) + 1, so that a
/// range such as 1.0:0.2:2.0 yields exactly six values ending at 2.0 rather
/// than losing or overshooting the last one to rounding. The last value is
/// snapped to max when it lies within 1e-9 steps of it.
///
/// A range has at most kMaxGridValues grid values: beyond 2^53 the index i
/// is no longer exact in a double, and long before that no study could run
/// them (a study's run count is bounded separately, see CountRuns).

#include <cstddef>
#include <string>
#include <vector>

namespace furrow {

/// A continuous range [min, max] sampled every `step`.
struct ParameterRange {
  /// The most grid values a range may have (1e15).
  static constexpr double kMaxGridValues = 1e15;

  double min = 0.0;   ///< First value.
  double max = 0.0;   ///< Last value, >= min.
  double step = 1.0;  ///< Spacing, > 0.

  /// False with a message naming the field, value and range if invalid.
  bool IsValid(std::string* error) const;
  /// Number of grid values.
  std::size_t size() const;
  /// The i-th grid value, min + i * step (max for the last one when within
  /// 1e-9 steps of it), for i < size(); throws ArgumentError if invalid or
  /// i >= size().
  double Value(std::size_t i) const;
  /// All size() grid values (materialised: for short ranges only); throws
  /// ArgumentError if invalid.
  std::vector<double> Values() const;
};

/// All combinations of the given value lists (Cartesian product), the last
/// list varying fastest. An empty input gives one empty combination.
std::vector<std::vector<double>> CartesianProduct(
    const std::vector<std::vector<double>>& lists);

}  // namespace furrow
