#include "furrow/control/coverage.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <utility>

#include "furrow/core/angles.h"
#include "furrow/core/error.h"

namespace furrow {
namespace {

Vec2 Rot(const Vec2& p, double a) {
  const double c = std::cos(a), s = std::sin(a);
  return Vec2(c * p.x() - s * p.y(), s * p.x() + c * p.y());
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

namespace {

// Shortest paths inside a field (a visibility graph over its rings'
// vertices), for transfers.
class TransferPaths {
 public:
  explicit TransferPaths(Field region) : region_(std::move(region)) {
    for (const Ring& r : std::vector<Ring>{region_.outer}) nodes_.insert(nodes_.end(), r.begin(), r.end());
    for (const Ring& r : region_.holes) nodes_.insert(nodes_.end(), r.begin(), r.end());
    seen_.assign(nodes_.size() * nodes_.size(), -1);
  }

  // The polyline from a to b (both in the region), a and b included.
  std::vector<Vec2> Path(const Vec2& a, const Vec2& b) {
    if (SegmentInField(region_, a, b)) return {a, b};
    const std::size_t n = nodes_.size(), ia = n, ib = n + 1;
    auto point = [&](std::size_t i) { return i == ia ? a : (i == ib ? b : nodes_[i]); };
    auto visible = [&](std::size_t i, std::size_t j) {
      if (i < n && j < n) {
        signed char& v = seen_[i * n + j];
        if (v < 0) v = seen_[j * n + i] = SegmentInField(region_, nodes_[i], nodes_[j]) ? 1 : 0;
        return v == 1;
      }
      return SegmentInField(region_, point(i), point(j));
    };
    std::vector<double> dist(n + 2, 1e300);
    std::vector<std::size_t> prev(n + 2, SIZE_MAX);
    std::vector<char> done(n + 2, 0);
    dist[ia] = 0.0;
    for (;;) {
      std::size_t u = SIZE_MAX;
      for (std::size_t i = 0; i < n + 2; ++i) {
        if (!done[i] && dist[i] < 1e300 && (u == SIZE_MAX || dist[i] < dist[u])) u = i;
      }
      if (u == SIZE_MAX || u == ib) break;
      done[u] = 1;
      for (std::size_t v = 0; v < n + 2; ++v) {
        if (done[v] || v == ia) continue;
        const double d = dist[u] + (point(u) - point(v)).norm();
        if (d < dist[v] && visible(u, v)) {
          dist[v] = d;
          prev[v] = u;
        }
      }
    }
    if (prev[ib] == SIZE_MAX) {
      throw ArgumentError("coverage: no transfer path inside the field from (" +
                          std::to_string(a.x()) + ", " + std::to_string(a.y()) + ") to (" +
                          std::to_string(b.x()) + ", " + std::to_string(b.y()) +
                          ") (driving frame): the headland is cut in two");
    }
    std::vector<Vec2> path;
    for (std::size_t i = ib; i != SIZE_MAX; i = prev[i]) path.push_back(point(i));
    std::reverse(path.begin(), path.end());
    return path;
  }

 private:
  Field region_;
  std::vector<Vec2> nodes_;
  std::vector<signed char> seen_;
};

// A pass in the driving frame: along y from x0 to x1 (x0 < x1).
struct CellPass {
  double y, x0, x1;
};

// The passes over a cell, bottom to top: every w from its bottom, one more
// against its top when its height is not a multiple of w; each spans the
// cell's chord along its centre line. (The widest chord across the swath,
// PlanCoverage's rule, would carry a turn off a slanted edge by up to
// 1.5 w past the inner area, out of a one-pass headland; the narrowest
// would leave a triangle of w^2 cot(alpha) / 2 unworked at each end
// against an edge at alpha to the passes, the centre line a quarter of
// that.)
std::vector<CellPass> CellPasses(const FieldCell& c, double w) {
  std::vector<CellPass> out;
  const double ymin = c.across_min_m, ymax = c.across_max_m;
  const int n_full = static_cast<int>(std::floor((ymax - ymin) / w + 1e-9));
  const bool extra = (ymax - ymin) - n_full * w > 1e-6;
  for (int k = 0; k < n_full + (extra ? 1 : 0); ++k) {
    const double y = k < n_full ? ymin + w / 2 + k * w : ymax - w / 2;
    double x0, x1;
    c.ChordAt(std::clamp(y, ymin, ymax), &x0, &x1);
    if (x1 - x0 > 1e-6) out.push_back({y, x0, x1});
  }
  return out;
}

struct Sweep {
  std::vector<std::pair<Vec2, Vec2>> passes;  // start, stop in driving order
};

// A cell's passes in one of four orders: upwards or downwards, the first
// pass to +x or to -x.
Sweep Order(const std::vector<CellPass>& ps, bool up, bool plus_x) {
  Sweep s;
  for (std::size_t i = 0; i < ps.size(); ++i) {
    const CellPass& p = ps[up ? i : ps.size() - 1 - i];
    const bool fwd = (i % 2 == 0) == plus_x;
    const Vec2 a(p.x0, p.y), b(p.x1, p.y);
    s.passes.push_back(fwd ? std::make_pair(a, b) : std::make_pair(b, a));
  }
  return s;
}

}  // namespace

CoveragePlan PlanFieldCoverage(const FieldCoverageParams& pr) {
  if (!(pr.working_width_m > 0.0)) throw ArgumentError("coverage: working_width_m must be > 0");
  if (!(pr.turn_radius_m > 0.0)) throw ArgumentError("coverage: turn_radius_m must be > 0");
  if (pr.headland_passes < 0) throw ArgumentError("coverage: headland_passes must be >= 0");
  if (auto bad = CheckField(pr.field)) {
    throw ArgumentError("coverage: " +
                        (bad->ring == 0 ? std::string("the field's outer ring")
                                        : "hole " + std::to_string(bad->ring)) +
                        (bad->vertex >= 0 ? " at vertex " + std::to_string(bad->vertex) : "") +
                        " " + bad->message);
  }
  const double a = pr.driving_angle_rad, w = pr.working_width_m, R = pr.turn_radius_m;
  const int hp = pr.headland_passes;
  // The field in the driving frame: passes along +x.
  Field f;
  for (const Vec2& v : pr.field.outer) f.outer.push_back(ToDrivingFrame(v, a));
  for (const Ring& h : pr.field.holes) {
    f.holes.emplace_back();
    for (const Vec2& v : h) f.holes.back().push_back(ToDrivingFrame(v, a));
  }
  auto offset_field = [&f](double d) {
    Field g{OffsetRing(f.outer, d), {}};
    for (const Ring& h : f.holes) g.holes.push_back(OffsetRing(h, -d));
    return g;
  };
  const Field inner = hp > 0 ? offset_field(hp * w) : Field{CounterClockwise(f.outer), f.holes};
  if (hp > 0 && (!(SignedArea(inner.outer) > 0.0) || CheckField(inner))) {
    throw ArgumentError("coverage: the field is too narrow for " + std::to_string(hp) +
                        " headland passes of " + std::to_string(w) +
                        " m (the headland's inner edge folds over itself or meets a hole's)");
  }
  const std::vector<FieldCell> cells = DecomposeField(inner, 0.0);
  std::vector<std::vector<CellPass>> cell_passes;
  for (const FieldCell& c : cells) cell_passes.push_back(CellPasses(c, w));
  // Transfers keep the swath off the holes: inside the field moved in by
  // w / 2 when the headland has room for that.
  Field region = f;
  if (hp > 0) {
    Field t = offset_field(0.5 * w);
    if (SignedArea(t.outer) > 0.0 && !CheckField(t)) region = std::move(t);
  }
  TransferPaths paths(region);

  CoveragePlan plan;
  std::vector<RouteElement> el;
  Vec2 p(0.0, 0.0);
  double heading = 0.0;  // of the last pass
  bool started = false;
  // A transfer ends with a lead-in: a straight stretch along the element it
  // joins (up to 2 R, as far as the headland has room), so the vehicle
  // meets a pass heading along it rather than across the passes next to it.
  const double lead_max = hp > 0 ? std::min(2.0 * R, (hp - 0.5) * w) : 0.0;
  auto transfer = [&](const Vec2& to, const Vec2& dir) {
    if (!started) {
      p = to;
      started = true;
      return;
    }
    Vec2 via = to;
    for (double L = lead_max; L > 0.1 * w; L *= 0.5) {
      const Vec2 q = to - L * dir;
      if (SegmentInField(region, q, to) && (InsideField(region, q) || DistanceToBoundary(region, q) < 1e-7)) {
        via = q;
        break;
      }
    }
    const std::size_t first = el.size();
    std::vector<Vec2> path = paths.Path(p, via);
    if (via != to) path.push_back(to);
    for (std::size_t i = 1; i < path.size(); ++i) {
      if ((path[i] - p).norm() < 1e-9) continue;
      el.push_back(RouteElement::Line(p, path[i]));
      plan.working.push_back(false);
      p = path[i];
    }
    if ((to - p).norm() > 0.0) p = to;
    if (el.size() > first) plan.transfers.push_back({first, el.size()});
  };
  // Cells, nearest first.
  std::vector<char> worked(cells.size(), 0);
  for (std::size_t done = 0; done < cells.size(); ++done) {
    double best = 1e300;
    std::size_t bc = SIZE_MAX;
    Sweep bs;
    for (std::size_t c = 0; c < cells.size(); ++c) {
      if (worked[c] || cell_passes[c].empty()) continue;
      for (int o = 0; o < 4; ++o) {
        Sweep s = Order(cell_passes[c], o < 2, o % 2 == 0);
        const double d = started ? (s.passes.front().first - p).norm() : 0.0;
        if (d < best) {
          best = d;
          bc = c;
          bs = std::move(s);
        }
      }
      if (!started) break;  // the first cell from its bottom left
    }
    if (bc == SIZE_MAX) break;
    worked[bc] = 1;
    plan.cells.push_back(cells[bc]);
    const Vec2 s_first = bs.passes.front().first;
    const Vec2 d_first = (bs.passes.front().second - s_first).normalized();
    const Vec2 hc(std::cos(heading), std::sin(heading)), nc(-hc.y(), hc.x());
    const double lat = (s_first - p).dot(nc), along = (s_first - p).dot(hc);
    // A next cell whose first pass runs back beside the last one, a row or
    // two over: the same turn as between passes (a transfer would have to
    // reverse in the space of a lead-in).
    if (started && hc.dot(d_first) < -0.999 && std::fabs(lat) > 0.1 * w &&
        std::fabs(lat) <= 2.5 * w && std::fabs(along) <= 3.0 * w &&
        SegmentInField(region, p, p + std::max(along, 0.0) * hc)) {
      if (along > 1e-6) {
        el.push_back(RouteElement::Line(p, p + along * hc));
        plan.working.push_back(false);
        p = el.back().stop;
      }
      double hh = heading;
      AppendTurn(&el, &p, &hh, std::fabs(lat), R, lat > 0.0);
      while (plan.working.size() < el.size()) plan.working.push_back(false);
    } else {
      transfer(s_first, d_first);
    }
    const bool up = bs.passes.size() < 2 || bs.passes[1].first.y() > bs.passes[0].first.y();
    for (std::size_t k = 0; k < bs.passes.size(); ++k) {
      const Vec2 s0 = bs.passes[k].first, s1 = bs.passes[k].second;
      const double h = s1.x() > s0.x() ? 0.0 : kPi;
      const Vec2 dir(std::cos(h), std::sin(h));
      if (k > 0) {
        const double ahead = (s0 - p).dot(dir);
        if (ahead > 1e-6) {
          el.push_back(RouteElement::Line(p, p + ahead * dir));
          plan.working.push_back(false);
          p = el.back().stop;
        }
      }
      const double len = (s1 - p).dot(dir);
      if (len > 1e-6) {
        el.push_back(RouteElement::Line(p, p + len * dir));
        plan.working.push_back(true);
        p = el.back().stop;
      }
      plan.passes.push_back({s0, s1});
      heading = h;
      if (k + 1 < bs.passes.size()) {
        const double ext = (bs.passes[k + 1].first - p).dot(dir);
        if (ext > 1e-6) {
          el.push_back(RouteElement::Line(p, p + ext * dir));
          plan.working.push_back(false);
          p = el.back().stop;
        }
        double hh = h;
        const std::size_t before = el.size();
        AppendTurn(&el, &p, &hh, w, R, (h == 0.0) == up);
        for (std::size_t i = before; i < el.size(); ++i) plan.working.push_back(false);
      }
    }
  }
  if (plan.passes.empty()) {
    throw ArgumentError("coverage: the field is too small for a pass inside its headland");
  }
  // Headland loops, innermost first: the outer ring, then the holes, each
  // from its vertex nearest to where the last one ended.
  for (int i = hp - 1; i >= 0; --i) {
    const Field loops = offset_field((i + 0.5) * w);
    std::vector<Ring> rings{loops.outer};
    rings.insert(rings.end(), loops.holes.begin(), loops.holes.end());
    std::vector<char> used(rings.size(), 0);
    for (std::size_t done = 0; done < rings.size(); ++done) {
      std::size_t br = SIZE_MAX, bv = 0;
      double best = 1e300;
      for (std::size_t r = 0; r < rings.size(); ++r) {
        if (used[r]) continue;
        for (std::size_t v = 0; v < rings[r].size(); ++v) {
          const double d = (rings[r][v] - p).norm();
          if (d < best) {
            best = d;
            br = r;
            bv = v;
          }
        }
        if (r == 0 && done == 0) break;  // the outer loop first
      }
      used[br] = 1;
      const Ring& loop = rings[br];
      transfer(loop[bv], (loop[(bv + 1) % loop.size()] - loop[bv]).normalized());
      for (std::size_t j = 1; j <= loop.size(); ++j) {
        const Vec2 q = loop[(bv + j) % loop.size()];
        if ((q - p).norm() < 1e-9) continue;
        el.push_back(RouteElement::Line(p, q));
        plan.working.push_back(true);
        p = q;
      }
    }
  }
  // Back to the field frame.
  for (RouteElement& e : el) {
    e.start = FromDrivingFrame(e.start, a);
    e.stop = FromDrivingFrame(e.stop, a);
    e.centre = FromDrivingFrame(e.centre, a);
  }
  for (auto& ps : plan.passes) {
    ps.first = FromDrivingFrame(ps.first, a);
    ps.second = FromDrivingFrame(ps.second, a);
  }
  for (FieldCell& c : plan.cells) {
    for (Vec2& v : c.polygon) v = FromDrivingFrame(v, a);
  }
  plan.route = Route(std::move(el));
  return plan;
}

CoverageMeter::CoverageMeter(const std::vector<Vec2>& field, double w,
                             double cell)
    : CoverageMeter(Field{field, {}}, w, cell) {}

CoverageMeter::CoverageMeter(const Field& fld, double w, double cell)
    : w_(w), cell_(cell) {
  const std::vector<Vec2>& field = fld.outer;
  if (field.size() < 3 || !(w > 0.0) || !(cell > 0.0)) {
    throw ArgumentError("coverage meter: needs a field polygon, w > 0, cell > 0");
  }
  for (const Ring& h : fld.holes) {
    if (h.size() < 3) throw ArgumentError("coverage meter: a hole needs 3 or more vertices");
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
  // A convex field without holes keeps the edge-side test (cells centred on
  // an edge count as inside); any other, the crossing-number test.
  bool convex = fld.holes.empty();
  for (std::size_t i = 0; i < field.size() && convex; ++i) {
    const Vec2 a = field[(i + 1) % field.size()] - field[i];
    const Vec2 b = field[(i + 2) % field.size()] - field[(i + 1) % field.size()];
    const double cr = a.x() * b.y() - a.y() * b.x();
    const double sgn = SignedArea(field) >= 0.0 ? 1.0 : -1.0;
    convex = cr * sgn >= 0.0;
  }
  for (int j = 0; j < ny_; ++j) {
    for (int i = 0; i < nx_; ++i) {
      const Vec2 c = origin_ + Vec2((i + 0.5) * cell, (j + 0.5) * cell);
      bool in = true;
      if (convex) {
        // Convex field: inside if left of every edge (either winding).
        double sgn = 0.0;
        for (std::size_t k = 0; k < field.size() && in; ++k) {
          const Vec2 a = field[k], b = field[(k + 1) % field.size()];
          const double cr = (b - a).x() * (c - a).y() - (b - a).y() * (c - a).x();
          if (sgn == 0.0) sgn = cr;
          in = cr * sgn >= 0.0;
        }
      } else {
        in = InsideField(fld, c);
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
