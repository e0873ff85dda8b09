#pragma once
// Strict integer command-line options (see integer_option.cc).

#include <CLI/CLI.hpp>

#include <cstdint>
#include <string>

namespace furrow_cli {

/// The largest --seed: the scenario file's simulation.seed range, a
/// non-negative int64 (0..2^63-1), so that a seed given on the command line
/// can be written back to a scenario or a study file.
constexpr std::uint64_t kMaxSeed = 9223372036854775807ULL;

/// The largest --max-runs: 1e12 runs, centuries of computing at
/// milliseconds a run. Run ids (and the counts behind them) then stay far
/// inside 64 bits whatever a search multiplies them by.
constexpr std::uint64_t kMaxStudyRuns = 1000000000000ULL;

/// A CLI11 check that accepts only plain decimal integers in [min, max]:
/// digits, with a leading '-' only when min < 0. Signs, fractions ("1.5"),
/// exponents ("1e23"), hex, separators, spaces and values that overflow are
/// rejected, so that CLI11's own conversion never wraps or saturates. The
/// parse error reads "--seed: -5: expected an integer in 0..9223372036854775807"
/// (exit 2); the help shows "INT in MIN..MAX".
CLI::Validator IntegerIn(std::int64_t min, std::uint64_t max);

}  // namespace furrow_cli
