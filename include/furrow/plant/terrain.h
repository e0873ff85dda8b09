#pragma once
/// @file
/// Terrain: the tyre-surface friction coefficient per region of the field.
///
/// A FrictionMap has a default coefficient and a list of polygon regions
/// (simple polygons, either winding), each with its own coefficient; where
/// regions overlap the later one wins. Passing from one region into another
/// is a state event: SignedDistance() is continuous and changes sign exactly
/// on a region's boundary, so a plant uses it as a root function and switches
/// a wheel's coefficient only at the located crossing (never inside a solver
/// step, where a jump in the right-hand side would upset the error control).

#include <string>
#include <vector>

#include "furrow/core/geometry.h"

namespace furrow {

/// One friction region.
struct FrictionRegion {
  std::string name;
  std::vector<Vec2> polygon;  ///< Vertices, >= 3, not closed explicitly.
  double mu = 0.7;            ///< Friction coefficient inside, > 0.
};

/// Friction coefficient over the ground plane.
class FrictionMap {
 public:
  /// A uniform surface.
  explicit FrictionMap(double default_mu = 0.7) : default_mu_(default_mu) {}

  /// Adds a region; throws ArgumentError for fewer than 3 vertices, a zero
  /// area or a coefficient <= 0.
  void AddRegion(FrictionRegion region);

  /// Index of the region containing p (the last one listed that does), or
  /// -1 for the default surface.
  int RegionAt(const Vec2& p) const;
  /// Coefficient of a region index from RegionAt (-1: the default).
  double Mu(int region) const {
    return region < 0 ? default_mu_ : regions_[region].mu;
  }
  /// Coefficient at p.
  double MuAt(const Vec2& p) const { return Mu(RegionAt(p)); }

  /// Signed distance from p to region i's boundary: negative inside,
  /// positive outside, continuous, zero on the boundary.
  double SignedDistance(int region, const Vec2& p) const;

  int num_regions() const { return static_cast<int>(regions_.size()); }
  double default_mu() const { return default_mu_; }
  const std::vector<FrictionRegion>& regions() const { return regions_; }

 private:
  double default_mu_;
  std::vector<FrictionRegion> regions_;
};

/// True if p lies inside the polygon (even-odd rule).
bool PointInPolygon(const std::vector<Vec2>& polygon, const Vec2& p);

}  // namespace furrow
