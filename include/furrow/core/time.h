#pragma once
/// @file
/// Simulation time. Furrow keeps time as a signed 64-bit count of
/// nanoseconds so that periodic events land on exact instants
/// (`offset + k * period`) with no accumulated floating-point error.

#include <cmath>
#include <cstdint>
#include <limits>
#include <string>

#include "furrow/core/error.h"

namespace furrow {

/// Time in integer nanoseconds since the start of a run.
using TimeNs = std::int64_t;

/// One second in nanoseconds.
inline constexpr TimeNs kNsPerSec = 1'000'000'000;

/// "Never": larger than any reachable time (292 years).
inline constexpr TimeNs kNever = std::numeric_limits<TimeNs>::max();

/// Converts nanoseconds to seconds (double).
constexpr double ToSeconds(TimeNs t_ns) {
  return static_cast<double>(t_ns) * 1e-9;
}

/// Converts a duration or period in nanoseconds to seconds, correctly
/// rounded (t_ns / 1e9): for any x with at most nine decimals,
/// DurationSeconds(FromSeconds(x)) == x, so a period read as "0.15" gives
/// back 0.15 exactly wherever a model needs it in seconds. (ToSeconds, for
/// instants, multiplies by 1e-9 and may differ from it in the last bit.)
constexpr double DurationSeconds(TimeNs t_ns) {
  return static_cast<double>(t_ns) / 1e9;
}

/// One millisecond in nanoseconds.
inline constexpr TimeNs kNsPerMs = 1'000'000;

/// Converts seconds to the nearest nanosecond. Throws ArgumentError for a
/// non-finite value or one outside +/- 9.2e9 s.
inline TimeNs FromSeconds(double t_sec) {
  if (!std::isfinite(t_sec) || std::fabs(t_sec) > 9.2e9) {
    throw ArgumentError("time " + std::to_string(t_sec) +
                        " s is not finite or out of range");
  }
  return static_cast<TimeNs>(std::llround(t_sec * 1e9));
}

}  // namespace furrow
