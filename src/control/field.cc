#include "furrow/control/field.h"

#include <algorithm>
#include <cmath>

namespace furrow {
namespace {

double Cross(const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); }

// Orientation of c against the line a -> b: +1 left, -1 right, 0 on it.
int Orient(const Vec2& a, const Vec2& b, const Vec2& c) {
  const double v = Cross(b - a, c - a);
  return v > 0.0 ? 1 : (v < 0.0 ? -1 : 0);
}

bool OnSegment(const Vec2& a, const Vec2& b, const Vec2& p) {
  return std::min(a.x(), b.x()) <= p.x() && p.x() <= std::max(a.x(), b.x()) &&
         std::min(a.y(), b.y()) <= p.y() && p.y() <= std::max(a.y(), b.y());
}

std::vector<const Ring*> Rings(const Field& f) {
  std::vector<const Ring*> r{&f.outer};
  for (const Ring& h : f.holes) r.push_back(&h);
  return r;
}

std::string Edge(std::size_t i, std::size_t n) {
  return std::to_string(i) + "-" + std::to_string((i + 1) % n);
}

}  // namespace

double SignedArea(const Ring& q) {
  double a = 0.0;
  for (std::size_t i = 0; i < q.size(); ++i) {
    a += Cross(q[i], q[(i + 1) % q.size()]);
  }
  return 0.5 * a;
}

double FieldArea(const Field& f) {
  double a = std::fabs(SignedArea(f.outer));
  for (const Ring& h : f.holes) a -= std::fabs(SignedArea(h));
  return a;
}

bool InsideRing(const Ring& q, const Vec2& p) {
  bool in = false;
  for (std::size_t i = 0, j = q.size() - 1; i < q.size(); j = i++) {
    const Vec2& a = q[i];
    const Vec2& b = q[j];
    if ((a.y() > p.y()) != (b.y() > p.y()) &&
        p.x() < (b.x() - a.x()) * (p.y() - a.y()) / (b.y() - a.y()) + a.x()) {
      in = !in;
    }
  }
  return in;
}

bool InsideField(const Field& f, const Vec2& p) {
  if (!InsideRing(f.outer, p)) return false;
  for (const Ring& h : f.holes) {
    if (InsideRing(h, p)) return false;
  }
  return true;
}

double DistanceToBoundary(const Field& f, const Vec2& p) {
  double d = 1e300;
  for (const Ring* r : Rings(f)) {
    for (std::size_t i = 0; i < r->size(); ++i) {
      d = std::min(d, ProjectOntoSegment(p, (*r)[i], (*r)[(i + 1) % r->size()]).distance_m);
    }
  }
  return d;
}

bool SegmentsIntersect(const Vec2& a, const Vec2& b, const Vec2& c, const Vec2& d) {
  const int o1 = Orient(a, b, c), o2 = Orient(a, b, d);
  const int o3 = Orient(c, d, a), o4 = Orient(c, d, b);
  if (o1 != o2 && o3 != o4) return true;
  if (o1 == 0 && OnSegment(a, b, c)) return true;
  if (o2 == 0 && OnSegment(a, b, d)) return true;
  if (o3 == 0 && OnSegment(c, d, a)) return true;
  if (o4 == 0 && OnSegment(c, d, b)) return true;
  return false;
}

bool SegmentInField(const Field& f, const Vec2& a, const Vec2& b) {
  const Vec2 ab = b - a;
  const double len2 = ab.squaredNorm();
  std::vector<double> ts{0.0, 1.0};
  if (len2 > 0.0) {
    for (const Ring* r : Rings(f)) {
      for (std::size_t i = 0; i < r->size(); ++i) {
        const Vec2& c = (*r)[i];
        const Vec2& d = (*r)[(i + 1) % r->size()];
        if (!SegmentsIntersect(a, b, c, d)) continue;
        const double den = Cross(ab, d - c);
        if (std::fabs(den) > 1e-12 * std::sqrt(len2 * (d - c).squaredNorm())) {
          ts.push_back(std::clamp(Cross(c - a, d - c) / den, 0.0, 1.0));
        } else {  // collinear: cut at the edge's ends
          ts.push_back(std::clamp((c - a).dot(ab) / len2, 0.0, 1.0));
          ts.push_back(std::clamp((d - a).dot(ab) / len2, 0.0, 1.0));
        }
      }
    }
  }
  std::sort(ts.begin(), ts.end());
  for (std::size_t k = 0; k + 1 < ts.size(); ++k) {
    if (ts[k + 1] - ts[k] < 1e-12 && k + 2 < ts.size()) continue;
    const Vec2 m = a + 0.5 * (ts[k] + ts[k + 1]) * ab;
    if (!InsideField(f, m) && DistanceToBoundary(f, m) > 1e-7) return false;
  }
  return true;
}

std::optional<FieldProblem> CheckField(const Field& f) {
  const std::vector<const Ring*> rings = Rings(f);
  for (std::size_t r = 0; r < rings.size(); ++r) {
    const Ring& q = *rings[r];
    const int ri = static_cast<int>(r);
    const std::size_t n = q.size();
    if (n < 3) {
      return FieldProblem{ri, -1, "has " + std::to_string(n) +
                                      " distinct vertices; expected at least 3"};
    }
    for (std::size_t i = 0; i < n; ++i) {
      if (!std::isfinite(q[i].x()) || !std::isfinite(q[i].y())) {
        return FieldProblem{ri, static_cast<int>(i), "has a non-finite coordinate"};
      }
    }
    for (std::size_t i = 0; i < n; ++i) {
      if (q[i] == q[(i + 1) % n]) {
        return FieldProblem{ri, static_cast<int>((i + 1) % n),
                            "repeats the vertex before it"};
      }
    }
    for (std::size_t i = 0; i < n; ++i) {
      for (std::size_t j = i + 1; j < n; ++j) {
        const bool next = j == i + 1, wrap = i == 0 && j == n - 1;
        const Vec2 &a = q[i], &b = q[(i + 1) % n], &c = q[j], &d = q[(j + 1) % n];
        if (next || wrap) {
          // Neighbours share one vertex; they may not fold back onto each other.
          const Vec2 shared = next ? b : a;
          const Vec2 u = (next ? a : b) - shared, v = (next ? d : c) - shared;
          if (std::fabs(Cross(u, v)) <= 1e-12 * u.norm() * v.norm() && u.dot(v) > 0.0) {
            return FieldProblem{ri, static_cast<int>(next ? j : i),
                                "folds back on itself at this vertex (edges " +
                                    Edge(i, n) + " and " + Edge(j, n) + " overlap)"};
          }
          continue;
        }
        if (SegmentsIntersect(a, b, c, d)) {
          return FieldProblem{ri, static_cast<int>(i),
                              "is self-intersecting: edge " + Edge(i, n) +
                                  " meets edge " + Edge(j, n)};
        }
      }
    }
    if (!(std::fabs(SignedArea(q)) > 0.0)) {
      return FieldProblem{ri, -1, "has zero area"};
    }
  }
  const Ring& o = f.outer;
  for (std::size_t h = 0; h < f.holes.size(); ++h) {
    const Ring& q = f.holes[h];
    const int ri = static_cast<int>(h + 1);
    for (std::size_t i = 0; i < q.size(); ++i) {
      for (std::size_t j = 0; j < o.size(); ++j) {
        if (SegmentsIntersect(q[i], q[(i + 1) % q.size()], o[j], o[(j + 1) % o.size()])) {
          return FieldProblem{ri, static_cast<int>(i),
                              "crosses the field's boundary: its edge " +
                                  Edge(i, q.size()) + " meets the outer ring's edge " +
                                  Edge(j, o.size())};
        }
      }
    }
    if (!InsideRing(o, q[0])) {
      return FieldProblem{ri, -1, "lies outside the field's outer ring"};
    }
    for (std::size_t g = 0; g < h; ++g) {
      const Ring& p = f.holes[g];
      bool meet = false;
      for (std::size_t i = 0; i < q.size() && !meet; ++i) {
        for (std::size_t j = 0; j < p.size() && !meet; ++j) {
          meet = SegmentsIntersect(q[i], q[(i + 1) % q.size()], p[j], p[(j + 1) % p.size()]);
        }
      }
      if (meet || InsideRing(p, q[0]) || InsideRing(q, p[0])) {
        return FieldProblem{ri, -1, "overlaps hole " + std::to_string(g + 1)};
      }
    }
  }
  return std::nullopt;
}

Ring CounterClockwise(Ring ring) {
  if (SignedArea(ring) < 0.0) std::reverse(ring.begin(), ring.end());
  return ring;
}

Ring OffsetRing(const Ring& ring, double d) {
  const Ring q = CounterClockwise(ring);
  const std::size_t n = q.size();
  Ring out(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2& a0 = q[(i + n - 1) % n];
    const Vec2& a1 = q[i];
    const Vec2& b1 = q[(i + 1) % n];
    const Vec2 ea = (a1 - a0).normalized(), eb = (b1 - a1).normalized();
    const Vec2 na(-ea.y(), ea.x()), nb(-eb.y(), eb.x());  // left of each edge
    const Vec2 pa = a1 + d * na, pb = a1 + d * nb;
    const double den = Cross(ea, eb);
    if (std::fabs(den) < 1e-12) {
      out[i] = pa;
      continue;
    }
    out[i] = pa + (Cross(pb - pa, eb) / den) * ea;
  }
  return out;
}

}  // namespace furrow
