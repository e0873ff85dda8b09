#pragma once
/// @file
/// The LEGO micro-tractor co-model: kinematic bicycle plant, a pose sensor at
/// its own period, the method-1 heading-error tracker at the control period,
/// a tracking recorder at the logging period, and optional extra observers
/// (an LCM publisher). A scenario file fills LegoTractorScenario.

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "furrow/control/heading_error_tracker.h"
#include "furrow/core/contract.h"
#include "furrow/plant/kinematic_bicycle.h"
#include "furrow/sensors/pose_sensor.h"
#include "furrow/sim/cosimulator.h"
#include "furrow/sim/metrics.h"

namespace furrow {

/// Everything one run of the LEGO co-model needs (plain data).
struct LegoTractorScenario {
  std::string name = "lego_tractor";
  KinematicBicycleParams vehicle;
  double wheel_radius_m = 0.04;    ///< Rear wheel radius (from URDF).
  double mass_kg = 1.0;            ///< Total mass (from URDF).
  PoseSensorParams pose_sensor;
  HeadingErrorTrackerParams tracker;
  double control_period_s = 0.05;  ///< Tracker period, > 0.
  double log_period_s = 0.05;      ///< Trace/metrics period, > 0.
  std::vector<Vec2> waypoints;     ///< The route, >= 2 points.
  CoSimOptions sim;                ///< Duration, integrator, stop rule.
  std::uint64_t seed = 1;          ///< Seed of every random stream.

  /// The scenario's design parameters, by name with units.
  DesignParameters design_parameters() const;
};

/// Outcome of a run: the simulator's summary plus the tracking metrics.
struct LegoTractorResult {
  RunSummary run;
  XteStats xte;
  double distance_m = 0.0;
  bool route_complete = false;
  double route_length_m = 0.0;
  std::vector<TraceRow> trace;
};

/// An extra observer for a run: the name, period and a factory.
struct ExtraObserver {
  std::string name;
  TimeNs period_ns = 0;
  std::unique_ptr<ObserverTask> task;
};

/// Builds every model of the co-model without running it, so that their
/// checks run; throws ArgumentError naming what is invalid.
void CheckLegoTractorScenario(const LegoTractorScenario& scenario);

/// Builds and runs the co-model. Throws ArgumentError for an invalid
/// scenario; a solver failure is reported in the result, with the trace up
/// to the failure kept.
LegoTractorResult RunLegoTractor(const LegoTractorScenario& scenario,
                                 std::vector<ExtraObserver> extra = {});

}  // namespace furrow
