// The `route` section: waypoints, a chain of lines and arcs (each with an
// optional tracker method), or a coverage plan over a field.
#include <algorithm>
#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "config/section_readers.h"
#include "furrow/control/coverage.h"
#include "furrow/core/angles.h"
#include "furrow/core/error.h"

namespace furrow::io {
namespace {

// Waypoints for method 1 and the LCM monitor: element ends, and points
// every 10 degrees along arcs.
std::vector<Vec2> SampleWaypoints(const std::vector<RouteElement>& elements) {
  std::vector<Vec2> w{elements.front().start};
  for (const RouteElement& e : elements) {
    if (e.kind == RouteElement::Kind::kArc) {
      const int n = std::max(1, static_cast<int>(std::ceil(e.sweep_rad / DegToRad(10.0))));
      for (int k = 1; k < n; ++k) w.push_back(e.PointAt(e.length_m() * k / n));
    }
    w.push_back(e.stop);
  }
  return w;
}

// A route of elements, each starting where (and heading the way) the
// previous one stops: {line_m: L} or {arc: {radius_m, sweep_deg, turn}},
// each with an optional tracker method.
// Route geometry within 10,000 km of the origin, like every map coordinate.
constexpr double kMaxRouteCoordinateM = kMaxMapCoordinateM;
// The most passes a coverage plan may have: each pass adds a few route
// elements and about twenty waypoints, and ten thousand passes cover 2.5 km
// at a 0.25 m working width or 120 km at a 12 m boom.
constexpr double kMaxCoveragePasses = 10000;

bool WithinRouteRange(const Vec2& q) {
  return std::fabs(q.x()) <= kMaxRouteCoordinateM &&
         std::fabs(q.y()) <= kMaxRouteCoordinateM;
}

// The element just read ends where a route can be followed: a finite point
// within range, and (a line: must_move) somewhere other than its start.
void CheckElementEnd(const Value& ev, const Vec2& from, const Vec2& to,
                     bool must_move) {
  if (!WithinRouteRange(to)) {
    ev.Fail("element ends at (" + Fmt(to.x()) + ", " + Fmt(to.y()) +
            ") m; expected coordinates within +/- " + Fmt(kMaxRouteCoordinateM) +
            " m (check the units)");
  }
  if (must_move && !((to - from).norm() > 0.0)) {
    ev.Fail("element from (" + Fmt(from.x()) + ", " + Fmt(from.y()) +
            ") m has zero length at that position; expected one that moves");
  }
}

void ReadRouteElements(const Value& start_v, double heading, const Value& list,
                       MissionConfig* mc, bool* any_method) {
  Vec2 p = ReadVec2(start_v);
  if (!WithinRouteRange(p)) {
    start_v.Fail("start (" + Fmt(p.x()) + ", " + Fmt(p.y()) +
                 ") m; expected coordinates within +/- " +
                 Fmt(kMaxRouteCoordinateM) + " m");
  }
  double h = heading;
  mc->route_elements.clear();
  mc->element_methods.clear();
  std::vector<std::optional<TrackerMethod>> methods;
  for (const Value& ev : list.AsSequence(1)) {
    MapReader em(ev, {"line_m", "arc", "tracker"});
    std::optional<Value> line = em.Optional("line_m");
    std::optional<Value> arc = em.Optional("arc");
    if (line.has_value() == arc.has_value()) {
      ev.Fail("an element is either {line_m: length} or {arc: {...}}");
    }
    if (line) {
      const double len = line->AsDouble(Range::Positive());
      const Vec2 q = p + len * Vec2(std::cos(h), std::sin(h));
      CheckElementEnd(ev, p, q, true);
      mc->route_elements.push_back(RouteElement::Line(p, q));
      p = q;
    } else {
      MapReader am(*arc, {"radius_m", "sweep_deg", "turn"});
      const double r = am.Double("radius_m", Range::Positive());
      const double sweep = DegToRad(am.Double("sweep_deg", Range::OpenClosed(0.0, 360.0)));
      const bool left = am.Required("turn").AsEnum({"left", "right"}) == "left";
      const Vec2 n = left ? Vec2(-std::sin(h), std::cos(h)) : Vec2(std::sin(h), -std::cos(h));
      if (!(r <= kMaxRouteCoordinateM)) {
        am.Required("radius_m")
            .Fail("value " + Fmt(r) + " m; expected a radius of at most " +
                  Fmt(kMaxRouteCoordinateM) + " m (check the units)");
      }
      const RouteElement e = RouteElement::Arc(p, p + r * n, sweep, left);
      CheckElementEnd(ev, p, e.stop, false);
      mc->route_elements.push_back(e);
      p = e.stop;
      h = WrapToPi(h + (left ? sweep : -sweep));
    }
    if (auto t = em.Optional("tracker")) {
      methods.push_back(ParseMethod(*t));
      *any_method = true;
    } else {
      methods.push_back(std::nullopt);
    }
  }
  for (const auto& m : methods) {
    mc->element_methods.push_back(m.value_or(mc->tracker_method));
  }
  mc->waypoints = SampleWaypoints(mc->route_elements);
}

// The keys of a coverage field given as a file.
const std::vector<std::string> kFieldKeys{"geojson", "feature", "crs", "origin"};

// `field: {geojson: FILE, feature: NAME | INDEX, crs: CRS, origin: [lon, lat]}`.
GeoJsonField ReadGeoJsonFieldKey(const Value& fv) {
  MapReader m(fv, kFieldKeys);
  const Value file = m.Required("geojson");
  const std::string path = Resolve(fv.file(), file.AsString());
  GeoJsonFieldOptions opt;
  const std::optional<Value> feature = m.Optional("feature");
  if (feature) {
    const std::string s = feature->AsString();
    const bool digits = !s.empty() && std::all_of(s.begin(), s.end(), [](char c) {
      return c >= '0' && c <= '9';
    });
    if (digits && feature->node().Tag() != "!") {
      opt.feature_index = feature->AsInt(0, 1000000000);
    } else {
      opt.feature_name = s;
    }
  }
  const std::optional<Value> crs = m.Optional("crs");
  if (crs) opt.crs = crs->AsString();
  const std::optional<Value> origin = m.Optional("origin");
  if (origin) {
    const std::vector<Value> o = origin->AsSequence(2, 2);
    opt.origin = GeoPoint{o[0].AsDouble(Range::Closed(-180, 180)),
                          o[1].AsDouble(Range::Closed(-90, 90))};
  }
  try {
    return ReadGeoJsonField(path, opt);
  } catch (const ArgumentError& e) {
    const std::string what = e.what();
    const std::size_t colon = what.find(": ");
    const std::string key = colon == std::string::npos ? "" : what.substr(0, colon);
    const std::string problem = colon == std::string::npos ? what : what.substr(colon + 2);
    if (key == "crs" && crs) crs->Fail(problem);
    if (key == "origin" && origin) origin->Fail(problem);
    if (key == "feature" && feature) feature->Fail(problem);
    file.Fail(what);
  }
}

}  // namespace

void ReadRoute(const std::optional<Value>& rv, const Value& root,
               MissionConfig* mc, RouteCoverage* coverage) {
  if (rv) {
    MapReader rm(*rv, {"waypoints", "start", "heading_deg", "elements", "coverage"});
    std::optional<Value> wv = rm.Optional("waypoints");
    std::optional<Value> ev = rm.Optional("elements");
    std::optional<Value> cov = rm.Optional("coverage");
    if ((wv ? 1 : 0) + (ev ? 1 : 0) + (cov ? 1 : 0) != 1) {
      rv->Fail("a route has one of: waypoints, start + elements, coverage");
    }
    if (cov) {
      MapReader cm2(*cov, {"field", "working_width_m", "driving_angle_deg",
                           "headland_passes", "turn_radius_m"});
      CoverageParams cp;
      const Value fv = cm2.Required("field");
      std::optional<GeoJsonField> geo;
      if (fv.IsMap()) {
        geo = ReadGeoJsonFieldKey(fv);
        cp.field = geo->field.outer;
      } else {
        cp.field = ReadPoints(fv, 3, true);
      }
      cp.working_width_m = cm2.Double("working_width_m", Range::Positive());
      cp.driving_angle_rad =
          DegToRad(cm2.Double("driving_angle_deg", Range::Closed(-360, 360), 0.0));
      if (auto h = cm2.Optional("headland_passes")) {
        cp.headland_passes = static_cast<int>(h->AsInt(0, 100));
      }
      cp.turn_radius_m = cm2.Double("turn_radius_m", Range::Positive());
      // The passes' count, from the field's extent across the driving
      // direction, bounded before any is planned.
      {
        const Vec2 across(-std::sin(cp.driving_angle_rad), std::cos(cp.driving_angle_rad));
        double lo = 0.0, hi = 0.0;
        for (std::size_t i = 0; i < cp.field.size(); ++i) {
          const double d = across.dot(cp.field[i]);
          lo = i == 0 ? d : std::min(lo, d);
          hi = i == 0 ? d : std::max(hi, d);
        }
        const double passes = (hi - lo) / cp.working_width_m;
        if (!(passes <= kMaxCoveragePasses)) {
          cm2.Required("working_width_m")
              .Fail("the field is " + Fmt(hi - lo) + " m across the passes: at a working width of " +
                    Fmt(cp.working_width_m) + " m that is " + Fmt(std::ceil(passes)) +
                    " passes; expected at most " + Fmt(kMaxCoveragePasses) +
                    " (check the units of the field and the width)");
        }
      }
      CoveragePlan plan;
      try {
        if (geo) {
          FieldCoverageParams fp;
          fp.field = geo->field;
          fp.working_width_m = cp.working_width_m;
          fp.driving_angle_rad = cp.driving_angle_rad;
          fp.headland_passes = cp.headland_passes;
          fp.turn_radius_m = cp.turn_radius_m;
          plan = PlanFieldCoverage(fp);
        } else {
          plan = PlanCoverage(cp);
        }
      } catch (const ArgumentError& e) {
        fv.Fail(e.what());
      }
      mc->route_elements = plan.route.elements();
      coverage->element_working = plan.working;
      coverage->field = cp.field;
      coverage->working_width_m = cp.working_width_m;
      if (geo) {
        coverage->holes = geo->field.holes;
        MapReader gm(fv, kFieldKeys);
        coverage->source = GeoFieldSource{Resolve(fv.file(), gm.String("geojson")),
                                               geo->feature, geo->crs, geo->origin,
                                               geo->origin_given};
      }
      mc->element_methods.assign(mc->route_elements.size(), mc->tracker_method);
      mc->waypoints = SampleWaypoints(mc->route_elements);
    }
    if (wv || cov) {
      for (const char* k : {"start", "heading_deg"}) {
        if (auto x = rm.Optional(k)) {
          x->Fail(std::string(k) + " applies to a route of elements, not " +
                  (wv ? "waypoints" : "a coverage plan"));
        }
      }
    }
    if (cov) {
      // planned above
    } else if (wv) {
      mc->waypoints = ReadPoints(*wv, 2, true);
    } else {
      bool any_method = false;
      const Value start = rm.Required("start");
      ReadRouteElements(start,
                        DegToRad(rm.Double("heading_deg", Range::Closed(-360, 360), 0.0)),
                        *ev, mc, &any_method);
      if (any_method && mc->kind != ControllerKind::kPathTracker) {
        ev->Fail("per-element trackers apply to controller type path_tracker");
      }
    }
  } else if (mc->kind != ControllerKind::kPlayback) {
    root.Fail("missing required key 'route' (the heading_error controllers "
              "follow a route)");
  }
}

}  // namespace furrow::io
