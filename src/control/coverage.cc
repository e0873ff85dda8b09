#include "furrow/control/coverage.h"

#include <algorithm>
#include <cmath>

#include "furrow/core/angles.h"
#include "furrow/core/error.h"

namespace furrow {
namespace {

Vec2 Rot(const Vec2& p, double a) {
  const double c = std::cos(a), s = std::sin(a);
  return Vec2(c * p.x() - s * p.y(), s * p.x() + c * p.y());
}

double SignedArea(const std::vector<Vec2>& q) {
  double a = 0.0;
  for (std::size_t i = 0; i < q.size(); ++i) {
    const Vec2& p0 = q[i];
    const Vec2& p1 = q[(i + 1) % q.size()];
    a += p0.x() * p1.y() - p1.x() * p0.y();
  }
  return 0.5 * a;
}

// Counter-clockwise convex polygon offset inwards by d (each edge's line
// moved in by d, consecutive lines intersected).
std::vector<Vec2> Inset(const std::vector<Vec2>& q, double d) {
  const std::size_t n = q.size();
  std::vector<Vec2> out(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2& a0 = q[(i + n - 1) % n];
    const Vec2& a1 = q[i];
    const Vec2& b1 = q[(i + 1) % n];
    const Vec2 ea = (a1 - a0).normalized(), eb = (b1 - a1).normalized();
    const Vec2 na(-ea.y(), ea.x()), nb(-eb.y(), eb.x());  // inward (ccw)
    const Vec2 pa = a1 + d * na, pb = a1 + d * nb;
    // pa + s ea = pb + t eb
    const double den = ea.x() * eb.y() - ea.y() * eb.x();
    if (std::fabs(den) < 1e-12) {
      out[i] = pa;
      continue;
    }
    const Vec2 r = pb - pa;
    const double s = (r.x() * eb.y() - r.y() * eb.x()) / den;
    out[i] = pa + s * ea;
  }
  return out;
}

// x-extent of a convex polygon along the horizontal line y = c.
bool Chord(const std::vector<Vec2>& q, double c, double* x0, double* x1) {
  double lo = 1e300, hi = -1e300;
  for (std::size_t i = 0; i < q.size(); ++i) {
    const Vec2& a = q[i];
    const Vec2& b = q[(i + 1) % q.size()];
    if ((a.y() - c) * (b.y() - c) > 0.0 || a.y() == b.y()) continue;
    const double x = a.x() + (c - a.y()) * (b.x() - a.x()) / (b.y() - a.y());
    lo = std::min(lo, x);
    hi = std::max(hi, x);
  }
  if (!(hi > lo)) return false;
  *x0 = lo;
  *x1 = hi;
  return true;
}

// A 180-degree turn from heading h at p to the parallel pass w to the left
// (left = true) or right: a semicircle or a bulb.
void AppendTurn(std::vector<RouteElement>* out, Vec2* p, double* h, double w,
                double R, bool left) {
  auto arc = [&](double radius, double sweep, bool ccw) {
    const Vec2 n = ccw ? Vec2(-std::sin(*h), std::cos(*h))
                       : Vec2(std::sin(*h), -std::cos(*h));
    const RouteElement e = RouteElement::Arc(*p, *p + radius * n, sweep, ccw);
    out->push_back(e);
    *p = e.stop;
    *h = WrapToPi(*h + (ccw ? sweep : -sweep));
  };
  if (w >= 2 * R) {
    arc(w / 2, kPi, left);
    return;
  }
  const double theta = std::acos(0.5 + w / (4 * R));
  arc(R, theta, !left);
  arc(R, kPi + 2 * theta, left);
  arc(R, theta, !left);
}

}  // namespace

CoveragePlan PlanCoverage(const CoverageParams& pr) {
  if (pr.field.size() < 3) throw ArgumentError("coverage: the field needs at least 3 vertices");
  if (!(pr.working_width_m > 0.0)) throw ArgumentError("coverage: working_width_m must be > 0");
  if (!(pr.turn_radius_m > 0.0)) throw ArgumentError("coverage: turn_radius_m must be > 0");
  if (pr.headland_passes < 0) throw ArgumentError("coverage: headland_passes must be >= 0");
  // Work in a frame where the passes run along +x.
  std::vector<Vec2> f;
  for (const Vec2& v : pr.field) f.push_back(Rot(v, -pr.driving_angle_rad));
  if (SignedArea(f) < 0.0) std::reverse(f.begin(), f.end());
  if (!(SignedArea(f) > 0.0)) throw ArgumentError("coverage: the field has zero area");
  for (std::size_t i = 0; i < f.size(); ++i) {
    const Vec2 a = f[(i + 1) % f.size()] - f[i];
    const Vec2 b = f[(i + 2) % f.size()] - f[(i + 1) % f.size()];
    if (a.x() * b.y() - a.y() * b.x() < -1e-12) {
      throw ArgumentError("coverage: the field is not convex (vertex " +
                          std::to_string((i + 1) % f.size()) + ")");
    }
  }
  const double w = pr.working_width_m;
  const double inset = pr.headland_passes * w;
  const std::vector<Vec2> inner = Inset(f, inset);
  // Every inner vertex must lie at least `inset` inside every edge, or the
  // headland has eaten the field.
  for (const Vec2& v : inner) {
    for (std::size_t i = 0; i < f.size(); ++i) {
      const Vec2 a = f[i], b = f[(i + 1) % f.size()];
      const Vec2 e = (b - a).normalized();
      const double left = e.x() * (v - a).y() - e.y() * (v - a).x();
      if (left < inset - 1e-9) {
        throw ArgumentError("coverage: the field is too small for " +
                            std::to_string(pr.headland_passes) +
                            " headland passes of " + std::to_string(w) + " m");
      }
    }
  }
  double ymin = 1e300, ymax = -1e300;
  for (const Vec2& v : inner) {
    ymin = std::min(ymin, v.y());
    ymax = std::max(ymax, v.y());
  }
  std::vector<std::pair<Vec2, Vec2>> passes;
  // Passes every w from the bottom; when the width is not a multiple of w,
  // one more pass against the top edge (overlapping its neighbour) leaves
  // no strip unworked.
  const int n_full = static_cast<int>(std::floor((ymax - ymin) / w + 1e-9));
  const bool extra = (ymax - ymin) - n_full * w > 1e-6;
  for (int k = 0; k < n_full + (extra ? 1 : 0); ++k) {
    const double y = k < n_full ? ymin + w / 2 + k * w : ymax - w / 2;
    // The pass spans the inner area across its whole swath: the widest of
    // the chords at its centre line and its two swath edges.
    double x0 = 1e300, x1 = -1e300;
    for (double dy : {-w / 2, 0.0, w / 2}) {
      double a, b;
      if (Chord(inner, y + dy, &a, &b)) {
        x0 = std::min(x0, a);
        x1 = std::max(x1, b);
      }
    }
    if (!(x1 > x0)) continue;
    if (k % 2 == 0) {
      passes.push_back({Vec2(x0, y), Vec2(x1, y)});
    } else {
      passes.push_back({Vec2(x1, y), Vec2(x0, y)});
    }
  }
  if (passes.empty()) {
    throw ArgumentError("coverage: the field is too small for a pass inside "
                        "its headland");
  }
  CoveragePlan plan;
  std::vector<RouteElement> el;
  Vec2 p = passes.front().first;
  double h = 0.0;
  for (std::size_t k = 0; k < passes.size(); ++k) {
    const Vec2 a = passes[k].first, b = passes[k].second;
    if (k > 0) {
      // From the previous turn's end to this pass start (the chords differ
      // in length on a non-rectangular field).
      const double along = (a - p).dot(Vec2(std::cos(h), std::sin(h)));
      if (along > 1e-6) {
        el.push_back(RouteElement::Line(p, a));
        plan.working.push_back(false);
      }
      p = el.empty() ? a : el.back().stop;
    }
    const Vec2 dir(std::cos(h), std::sin(h));
    const double len = (b - p).dot(dir);
    if (len > 1e-6) {
      el.push_back(RouteElement::Line(p, p + len * dir));
      plan.working.push_back(true);
      p = el.back().stop;
    }
    if (k + 1 < passes.size()) {
      // Extend to the longer of this and the next chord's end, then turn.
      const Vec2 next_start = passes[k + 1].first;
      const double ext = (next_start - p).dot(dir);
      if (ext > 1e-6) {
        el.push_back(RouteElement::Line(p, p + ext * dir));
        plan.working.push_back(false);
        p = el.back().stop;
      }
      const std::size_t before = el.size();
      AppendTurn(&el, &p, &h, w, pr.turn_radius_m, k % 2 == 0);
      for (std::size_t i = before; i < el.size(); ++i) plan.working.push_back(false);
    }
  }
  // Headland passes: loops around the field at (i + 1/2) w inside its edge.
  for (int i = pr.headland_passes - 1; i >= 0; --i) {
    const std::vector<Vec2> loop = Inset(f, (i + 0.5) * w);
    el.push_back(RouteElement::Line(p, loop[0]));
    plan.working.push_back(false);
    p = loop[0];
    for (std::size_t j = 1; j <= loop.size(); ++j) {
      const Vec2 q = loop[j % loop.size()];
      el.push_back(RouteElement::Line(p, q));
      plan.working.push_back(true);
      p = q;
    }
  }
  // Back to the field frame.
  std::vector<RouteElement> world;
  for (RouteElement e : el) {
    e.start = Rot(e.start, pr.driving_angle_rad);
    e.stop = Rot(e.stop, pr.driving_angle_rad);
    e.centre = Rot(e.centre, pr.driving_angle_rad);
    world.push_back(e);
  }
  for (auto& ps : passes) {
    ps.first = Rot(ps.first, pr.driving_angle_rad);
    ps.second = Rot(ps.second, pr.driving_angle_rad);
  }
  plan.route = Route(std::move(world));
  plan.passes = std::move(passes);
  return plan;
}

CoverageMeter::CoverageMeter(const std::vector<Vec2>& field, double w,
                             double cell)
    : field_(field), w_(w), cell_(cell) {
  if (field.size() < 3 || !(w > 0.0) || !(cell > 0.0)) {
    throw ArgumentError("coverage meter: needs a field polygon, w > 0, cell > 0");
  }
  double x0 = 1e300, y0 = 1e300, x1 = -1e300, y1 = -1e300;
  for (const Vec2& v : field) {
    x0 = std::min(x0, v.x());
    y0 = std::min(y0, v.y());
    x1 = std::max(x1, v.x());
    y1 = std::max(y1, v.y());
  }
  origin_ = Vec2(x0, y0);
  const double dx = x1 - x0, dy = y1 - y0;
  if (!std::isfinite(dx) || !std::isfinite(dy)) {
    throw ArgumentError("coverage meter: the field's extent is not finite");
  }
  const auto count = [dx, dy](double c) {
    return std::max(1.0, std::ceil(dx / c)) * std::max(1.0, std::ceil(dy / c));
  };
  if (count(cell) > kMaxCells) {
    cell = std::max(cell, std::sqrt(dx * dy / kMaxCells));
    while (count(cell) > kMaxCells) cell *= 1.001;
    cell_ = cell;
  }
  nx_ = static_cast<int>(std::ceil(dx / cell));
  ny_ = static_cast<int>(std::ceil(dy / cell));
  const std::size_t n = static_cast<std::size_t>(nx_) * static_cast<std::size_t>(ny_);
  first_pass_.assign(n, -1);
  overlapped_.assign(n, 0);
  inside_.assign(n, 0);
  for (int j = 0; j < ny_; ++j) {
    for (int i = 0; i < nx_; ++i) {
      const Vec2 c = origin_ + Vec2((i + 0.5) * cell, (j + 0.5) * cell);
      // Convex field: inside if left of every edge (either winding).
      double sgn = 0.0;
      bool in = true;
      for (std::size_t k = 0; k < field.size() && in; ++k) {
        const Vec2 a = field[k], b = field[(k + 1) % field.size()];
        const double cr = (b - a).x() * (c - a).y() - (b - a).y() * (c - a).x();
        if (sgn == 0.0) sgn = cr;
        in = cr * sgn >= 0.0;
      }
      inside_[static_cast<std::size_t>(j * nx_ + i)] = in ? 1 : 0;
    }
  }
}

void CoverageMeter::Add(double t, const Vec2& p, int element, bool working) {
  if (!has_last_) {
    has_last_ = true;
    last_ = p;
    t0_ = t_last_ = t;
    return;
  }
  const double d = (p - last_).norm();
  t_last_ = t;
  if (!working) {
    idle_dist_ += d;
    last_ = p;
    return;
  }
  work_dist_ += d;
  // Cells whose centre is within w/2 of the segment last_ -> p, projected
  // inside it (a swath, squared-off ends).
  const double r = w_ / 2;
  const int i0 = std::max(0, static_cast<int>(std::floor((std::min(p.x(), last_.x()) - r - origin_.x()) / cell_)));
  const int i1 = std::min(nx_ - 1, static_cast<int>(std::floor((std::max(p.x(), last_.x()) + r - origin_.x()) / cell_)));
  const int j0 = std::max(0, static_cast<int>(std::floor((std::min(p.y(), last_.y()) - r - origin_.y()) / cell_)));
  const int j1 = std::min(ny_ - 1, static_cast<int>(std::floor((std::max(p.y(), last_.y()) + r - origin_.y()) / cell_)));
  const Vec2 seg = p - last_;
  const double len2 = seg.squaredNorm();
  for (int j = j0; j <= j1; ++j) {
    for (int i = i0; i <= i1; ++i) {
      const Vec2 c = origin_ + Vec2((i + 0.5) * cell_, (j + 0.5) * cell_);
      const double f = len2 > 0 ? (c - last_).dot(seg) / len2 : 0.0;
      if (f < 0.0 || f > 1.0) continue;
      if ((c - (last_ + f * seg)).norm() > r) continue;
      const std::size_t k = static_cast<std::size_t>(j * nx_ + i);
      if (first_pass_[k] < 0) {
        first_pass_[k] = element;
      } else if (first_pass_[k] != element) {
        overlapped_[k] = 1;
      }
    }
  }
  last_ = p;
}

CoverageMetrics CoverageMeter::metrics() const {
  CoverageMetrics m;
  m.cell_m = cell_;
  const double a = cell_ * cell_;
  for (std::size_t k = 0; k < inside_.size(); ++k) {
    if (!inside_[k]) continue;
    m.field_area_m2 += a;
    if (first_pass_[k] >= 0) m.worked_area_m2 += a;
    if (overlapped_[k]) m.overlapped_area_m2 += a;
  }
  m.missed_area_m2 = m.field_area_m2 - m.worked_area_m2;
  m.working_distance_m = work_dist_;
  m.non_working_distance_m = idle_dist_;
  m.operational_time_s = t_last_ - t0_;
  return m;
}

CoverageGrid CoverageMeter::grid() const {
  CoverageGrid g;
  g.origin = origin_;
  g.cell_m = cell_;
  g.nx = nx_;
  g.ny = ny_;
  g.cells.resize(inside_.size(), CoverageGrid::kOutside);
  for (std::size_t k = 0; k < inside_.size(); ++k) {
    if (!inside_[k]) continue;
    g.cells[k] = overlapped_[k]        ? CoverageGrid::kOverlapped
                 : first_pass_[k] >= 0 ? CoverageGrid::kWorked
                                       : CoverageGrid::kMissed;
  }
  return g;
}

}  // namespace furrow
