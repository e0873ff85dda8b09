#pragma once
/// @file
/// Run outputs: trace.csv (one row per logging period, SI units) and
/// summary.json (status, times, tracking metrics, integrator counters,
/// design parameters).

#include <cstdint>
#include <string>

#include "furrow/io/scenario_loader.h"
#include "furrow/sim/lego_tractor.h"

namespace furrow {

/// Columns of trace.csv, in order.
inline constexpr const char* kTraceHeader =
    "t,x,y,yaw,speed,steer,xte,speed_cmd,steer_cmd,distance,segment";

/// Writes the trace as CSV with the kTraceHeader header row. Doubles are
/// written with 17 significant digits, so the file round-trips exactly.
/// Throws std::runtime_error naming the path if it cannot be written.
void WriteTraceCsv(const std::string& path, const LegoTractorResult& result);

/// Writes summary.json. Throws std::runtime_error naming the path on failure.
void WriteSummaryJson(const std::string& path, const LoadedScenario& loaded,
                      const LegoTractorResult& result);

/// The short human summary printed by `furrow run`.
std::string HumanSummary(const LoadedScenario& loaded,
                         const LegoTractorResult& result);

}  // namespace furrow
