#include "furrow/plant/terrain.h"

#include <cmath>
#include <limits>
#include <utility>

#include "furrow/core/error.h"

namespace furrow {

bool PointInPolygon(const std::vector<Vec2>& poly, const Vec2& p) {
  bool inside = false;
  const std::size_t n = poly.size();
  for (std::size_t i = 0, j = n - 1; i < n; j = i++) {
    const Vec2& a = poly[i];
    const Vec2& b = poly[j];
    if ((a.y() > p.y()) != (b.y() > p.y())) {
      const double x_cross =
          a.x() + (p.y() - a.y()) * (b.x() - a.x()) / (b.y() - a.y());
      if (p.x() < x_cross) inside = !inside;
    }
  }
  return inside;
}

void FrictionMap::AddRegion(FrictionRegion region) {
  if (region.polygon.size() < 3) {
    throw ArgumentError("friction region '" + region.name + "' has " +
                        std::to_string(region.polygon.size()) +
                        " vertices; expected at least 3");
  }
  double area2 = 0.0;
  const auto& q = region.polygon;
  for (std::size_t i = 0; i < q.size(); ++i) {
    const Vec2& a = q[i];
    const Vec2& b = q[(i + 1) % q.size()];
    area2 += a.x() * b.y() - b.x() * a.y();
  }
  if (!(std::fabs(area2) > 0.0)) {
    throw ArgumentError("friction region '" + region.name +
                        "' has zero area");
  }
  if (!(region.mu > 0.0) || !std::isfinite(region.mu)) {
    throw ArgumentError("friction region '" + region.name + "': mu " +
                        std::to_string(region.mu) + " must be > 0");
  }
  regions_.push_back(std::move(region));
}

int FrictionMap::RegionAt(const Vec2& p) const {
  for (int i = num_regions() - 1; i >= 0; --i) {
    if (PointInPolygon(regions_[i].polygon, p)) return i;
  }
  return -1;
}

double FrictionMap::SignedDistance(int region, const Vec2& p) const {
  const auto& q = regions_[region].polygon;
  double d = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < q.size(); ++i) {
    d = std::min(d, ProjectOntoSegment(p, q[i], q[(i + 1) % q.size()]).distance_m);
  }
  return PointInPolygon(q, p) ? -d : d;
}

}  // namespace furrow
