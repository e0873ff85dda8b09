#include "furrow/control/cell_decomposition.h"

#include <algorithm>
#include <cmath>

namespace furrow {
namespace {

constexpr double kEps = 1e-9;

struct Edge {
  Vec2 a, b;  // a.y < b.y
  double XAt(double y) const { return a.x() + (y - a.y()) * (b.x() - a.x()) / (b.y() - a.y()); }
};

}  // namespace

Vec2 ToDrivingFrame(const Vec2& p, double a) {
  const double c = std::cos(a), s = std::sin(a);
  return Vec2(c * p.x() + s * p.y(), -s * p.x() + c * p.y());
}

Vec2 FromDrivingFrame(const Vec2& p, double a) {
  const double c = std::cos(a), s = std::sin(a);
  return Vec2(c * p.x() - s * p.y(), s * p.x() + c * p.y());
}

void FieldCell::ChordAt(double y, double* x0, double* x1) const {
  const CellSlab* s = &slabs.front();
  for (const CellSlab& c : slabs) {
    s = &c;
    if (y <= c.y1_m) break;
  }
  const double f = std::clamp((y - s->y0_m) / (s->y1_m - s->y0_m), 0.0, 1.0);
  *x0 = s->left0_m + f * (s->left1_m - s->left0_m);
  *x1 = s->right0_m + f * (s->right1_m - s->right0_m);
}

std::vector<FieldCell> DecomposeField(const Field& field, double angle) {
  std::vector<Edge> edges;
  std::vector<double> ys;
  std::vector<const Ring*> rings{&field.outer};
  for (const Ring& h : field.holes) rings.push_back(&h);
  for (const Ring* r : rings) {
    for (std::size_t i = 0; i < r->size(); ++i) {
      Vec2 a = ToDrivingFrame((*r)[i], angle);
      Vec2 b = ToDrivingFrame((*r)[(i + 1) % r->size()], angle);
      ys.push_back(a.y());
      if (a.y() == b.y()) continue;
      if (a.y() > b.y()) std::swap(a, b);
      edges.push_back({a, b});
    }
  }
  std::sort(ys.begin(), ys.end());
  std::vector<double> cuts;
  for (double y : ys) {
    if (cuts.empty() || y - cuts.back() > kEps) cuts.push_back(y);
  }
  // Trapezoids slab by slab, and the cell each belongs to.
  std::vector<FieldCell> cells;
  std::vector<CellSlab> below;     // the previous slab's trapezoids
  std::vector<int> below_cell;     // their cells
  std::vector<int> below_uppers;   // how many trapezoids above each touches
  for (std::size_t k = 0; k + 1 < cuts.size(); ++k) {
    const double y0 = cuts[k], y1 = cuts[k + 1], ym = 0.5 * (y0 + y1);
    std::vector<const Edge*> cross;
    for (const Edge& e : edges) {
      if (e.a.y() < ym && e.b.y() > ym) cross.push_back(&e);
    }
    std::sort(cross.begin(), cross.end(),
              [ym](const Edge* p, const Edge* q) { return p->XAt(ym) < q->XAt(ym); });
    std::vector<CellSlab> here;
    for (std::size_t i = 0; i + 1 < cross.size(); i += 2) {
      here.push_back({y0, y1, cross[i]->XAt(y0), cross[i]->XAt(y1),
                      cross[i + 1]->XAt(y0), cross[i + 1]->XAt(y1)});
    }
    // Which trapezoids below each one touches along y0 (none when the
    // previous slab does not end at y0: it always does, cuts are shared).
    auto touches = [](const CellSlab& lo, const CellSlab& hi) {
      return std::min(lo.right1_m, hi.right0_m) - std::max(lo.left1_m, hi.left0_m) > kEps;
    };
    std::vector<int> here_cell(here.size(), -1);
    std::vector<int> lowers(here.size(), 0), lower_of(here.size(), -1);
    below_uppers.assign(below.size(), 0);
    for (std::size_t j = 0; j < here.size(); ++j) {
      for (std::size_t i = 0; i < below.size(); ++i) {
        if (touches(below[i], here[j])) {
          ++lowers[j];
          lower_of[j] = static_cast<int>(i);
          ++below_uppers[i];
        }
      }
    }
    for (std::size_t j = 0; j < here.size(); ++j) {
      if (lowers[j] == 1 && below_uppers[static_cast<std::size_t>(lower_of[j])] == 1) {
        here_cell[j] = below_cell[static_cast<std::size_t>(lower_of[j])];
      } else {
        here_cell[j] = static_cast<int>(cells.size());
        cells.emplace_back();
      }
      cells[static_cast<std::size_t>(here_cell[j])].slabs.push_back(here[j]);
    }
    below = std::move(here);
    below_cell = std::move(here_cell);
  }
  for (FieldCell& c : cells) {
    c.across_min_m = c.slabs.front().y0_m;
    c.across_max_m = c.slabs.back().y1_m;
    c.along_min_m = 1e300;
    c.along_max_m = -1e300;
    std::vector<Vec2> pts;
    auto add = [&pts](const Vec2& p) {
      if (pts.empty() || (p - pts.back()).norm() > kEps) pts.push_back(p);
    };
    // Right chain bottom to top, then the left chain top to bottom:
    // counter-clockwise.
    add(Vec2(c.slabs.front().right0_m, c.slabs.front().y0_m));
    for (const CellSlab& s : c.slabs) add(Vec2(s.right1_m, s.y1_m));
    for (auto it = c.slabs.rbegin(); it != c.slabs.rend(); ++it) add(Vec2(it->left1_m, it->y1_m));
    add(Vec2(c.slabs.front().left0_m, c.slabs.front().y0_m));
    if (pts.size() > 1 && (pts.front() - pts.back()).norm() <= kEps) pts.pop_back();
    for (const CellSlab& s : c.slabs) {
      c.along_min_m = std::min({c.along_min_m, s.left0_m, s.left1_m});
      c.along_max_m = std::max({c.along_max_m, s.right0_m, s.right1_m});
    }
    for (const Vec2& p : pts) c.polygon.push_back(FromDrivingFrame(p, angle));
  }
  return cells;
}

}  // namespace furrow
