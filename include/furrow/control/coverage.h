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
/// Fields with holes or a non-convex boundary (PlanFieldCoverage) are cut
/// into cells by a boustrophedon decomposition along the driving direction
/// (cell_decomposition.h), each covered by the same passes and turns, the
/// cells and the headland loops joined by transfer paths that keep off the
/// holes.
/// Coverage metrics over a trace: worked, overlapped and missed area of the
/// field (on a grid of cells), non-working distance and operational time.

#include <cstdint>
#include <vector>

#include "furrow/control/cell_decomposition.h"
#include "furrow/control/field.h"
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
  /// PlanFieldCoverage only: the cells of the decomposed headland-free
  /// area, in the order they are worked.
  std::vector<FieldCell> cells;
  /// PlanFieldCoverage only: the transfer paths (line elements) between
  /// cells and to the headland loops, each as the route elements
  /// [first, second).
  std::vector<std::pair<std::size_t, std::size_t>> transfers;
};

/// Plans the coverage route; throws ArgumentError for a non-convex or
/// degenerate field, or one too small for a pass inside its headland.
CoveragePlan PlanCoverage(const CoverageParams& params);

/// Parameters of a coverage plan over a field with holes.
struct FieldCoverageParams {
  Field field;                      ///< A valid field (CheckField).
  double working_width_m = 0.25;    ///< w, > 0.
  double driving_angle_rad = 0.0;   ///< Direction of the passes.
  int headland_passes = 1;          ///< h, >= 0.
  double turn_radius_m = 0.3;       ///< R, > 0 (the vehicle's minimum).
};

/// Plans the coverage of a field with holes and a boundary of any shape:
///  1. the headland: the outer ring moved in and the holes out by h w
///     (OffsetRing) bound the inner area;
///  2. the inner area is decomposed into cells along the driving angle
///     (DecomposeField);
///  3. each cell gets passes one w apart across it, as PlanCoverage's, each
///     spanning the cell's chord along its centre line (so a pass stays
///     inside the inner area), joined by the same turns, which lie in the
///     headland: a one-pass headland holds semicircle turns (w >= 2 R);
///     bulb turns reach R (1 + 2 sin theta) past a pass's end and R - w / 2
///     beside it, so need h w at least that;
///  4. cells are worked nearest first (from the end of the last, the
///     nearest of the next cell's four corner passes to start from); a
///     next cell whose first pass runs back beside the last pass, within
///     2.5 w across and 3 w along, is joined by a turn like those between
///     passes (a semicircle or a bulb of that width), not a transfer;
///  5. then the headland loops, innermost first, each the outer ring and
///     every hole at (i + 1/2) w from its edge;
///  6. transfer paths join the cells and loops: the shortest polyline
///     inside the field with its outer ring moved in and its holes out by
///     w / 2 (by nothing without a headland), through the corners of those
///     rings (a visibility graph), so that the swath of a transfer never
///     reaches into a hole; each ends with a lead-in along the pass or
///     loop it joins (up to 2 R, as the headland has room), so a vehicle
///     meets a pass heading along it, not across its neighbours.
/// Throws ArgumentError for an invalid field (CheckField's message), one
/// too narrow for its headland, or one with no pass inside its headland.
CoveragePlan PlanFieldCoverage(const FieldCoverageParams& params);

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
  /// Over a field with holes: a cell is field when its centre is inside
  /// the outer ring and in no hole (InsideField; a hole's cells count as
  /// outside: neither field, worked nor missed area). Without holes and
  /// with a convex outer ring, the same cells as the constructor above.
  CoverageMeter(const Field& field, double working_width_m, double cell_m);
  /// The implement at p at time t, on route element `element`, working or
  /// not.
  void Add(double t_s, const Vec2& p, int element, bool working);
  CoverageMetrics metrics() const;
  /// Every cell's state so far: outside the field, missed, worked by one
  /// pass, or overlapped (the areas of metrics() are these counts times
  /// cell_m^2).
  CoverageGrid grid() const;

 private:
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
