#pragma once
/// @file
/// Coverage routes for a convex field (the thesis' LEGO test platform):
/// back-and-forth passes one working width w apart at a driving angle,
/// inside a headland of h passes (when the inner width is not a multiple of
/// w, a last pass lies against its far edge, overlapping its neighbour),
/// each spanning the inner area across its whole swath, joined by turns in
/// the headland, then the headland passes around the field. Turns: a semicircle of radius w / 2
/// when that is at least the turning radius R; otherwise a bulb of three
/// arcs of radius R (right theta, left pi + 2 theta, right theta for a left
/// turn) with cos(theta) = 1/2 + w / (4 R), whose middle arc is centred on
/// the line midway between the passes.
/// Coverage metrics over a trace: worked, overlapped and missed area of the
/// field (on a grid of cells), non-working distance and operational time.

#include <cstdint>
#include <vector>

#include "furrow/control/route.h"
#include "furrow/core/geometry.h"

namespace furrow {

/// Parameters of a coverage plan.
struct CoverageParams {
  std::vector<Vec2> field;          ///< Convex polygon, >= 3 vertices.
  double working_width_m = 0.25;    ///< w, > 0.
  double driving_angle_rad = 0.0;   ///< Direction of the passes.
  int headland_passes = 1;          ///< h, >= 0.
  double turn_radius_m = 0.3;       ///< R, > 0 (the vehicle's minimum).
};

/// A planned coverage route.
struct CoveragePlan {
  Route route;
  /// Per route element: true on a working pass (passes and headland
  /// passes), false on a turn or a connection.
  std::vector<bool> working;
  /// The interior passes as segments (start, stop), in driving order.
  std::vector<std::pair<Vec2, Vec2>> passes;
};

/// Plans the coverage route; throws ArgumentError for a non-convex or
/// degenerate field, or one too small for a pass inside its headland.
CoveragePlan PlanCoverage(const CoverageParams& params);

/// Coverage measures (thesis: worked, overlapped and missed area,
/// non-working distance, operational time).
struct CoverageMetrics {
  double field_area_m2 = 0.0;
  double worked_area_m2 = 0.0;      ///< Field cells covered at least once.
  double overlapped_area_m2 = 0.0;  ///< Covered by two or more passes.
  double missed_area_m2 = 0.0;      ///< Field cells never covered.
  double working_distance_m = 0.0;
  double non_working_distance_m = 0.0;
  double cell_m = 0.0;              ///< Side of the grid's cells.
  double operational_time_s = 0.0;
};

/// The coverage grid's cells, for pictures: cell (i, j), with centre
/// origin + ((i + 0.5) cell_m, (j + 0.5) cell_m), is cells[j * nx + i].
struct CoverageGrid {
  /// A cell's state.
  enum Cell : std::uint8_t { kOutside = 0, kMissed = 1, kWorked = 2, kOverlapped = 3 };
  Vec2 origin{0.0, 0.0};  ///< Lower-left corner of the field's bounding box.
  double cell_m = 0.0;    ///< Side of a cell.
  int nx = 0, ny = 0;     ///< Cells along x and y.
  std::vector<std::uint8_t> cells;  ///< nx * ny Cell values, row by row.
};

/// Accumulates coverage from successive implement positions: while working,
/// the swath of width w centred on the path between two positions covers
/// the cells whose centres it contains. Cells of `cell_m` side over the
/// field's bounding box; a cell counts as overlapped when two different
/// working elements (passes) covered it. The grid has at most kMaxCells
/// cells (about 100 MB): over a larger bounding box the cell side grows
/// to the smallest that keeps it within that bound (metrics().cell_m says
/// which was used).
class CoverageMeter {
 public:
  /// The most cells a grid may have.
  static constexpr double kMaxCells = 16e6;

  CoverageMeter(const std::vector<Vec2>& field, double working_width_m,
                double cell_m);
  /// The implement at p at time t, on route element `element`, working or
  /// not.
  void Add(double t_s, const Vec2& p, int element, bool working);
  CoverageMetrics metrics() const;
  /// Every cell's state so far: outside the field, missed, worked by one
  /// pass, or overlapped (the areas of metrics() are these counts times
  /// cell_m^2).
  CoverageGrid grid() const;

 private:
  std::vector<Vec2> field_;
  double w_, cell_;
  Vec2 origin_;
  int nx_ = 0, ny_ = 0;
  std::vector<int> first_pass_;   // -1: not covered
  std::vector<char> overlapped_, inside_;
  bool has_last_ = false;
  Vec2 last_;
  double t0_ = 0.0, t_last_ = 0.0;
  double work_dist_ = 0.0, idle_dist_ = 0.0;
};

}  // namespace furrow
