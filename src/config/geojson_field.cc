#include "furrow/config/geojson_field.h"

#include <proj.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <vector>

namespace furrow {

using Json = nlohmann::json;

// ---- PROJ -------------------------------------------------------------------

struct EnuFrame::Proj {
  PJ_CONTEXT* ctx = nullptr;
  PJ* pipeline = nullptr;
  ~Proj() {
    if (pipeline != nullptr) proj_destroy(pipeline);
    if (ctx != nullptr) proj_context_destroy(ctx);
  }
};

namespace {

std::string Num(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.10g", v);
  return b;
}

bool GeoInRange(const GeoPoint& p) {
  return std::fabs(p.lat_deg) <= 90.0 && std::fabs(p.lon_deg) <= 180.0;
}

}  // namespace

EnuFrame::EnuFrame(const GeoPoint& origin) : origin_(origin), proj_(std::make_unique<Proj>()) {
  if (!GeoInRange(origin)) {
    throw ArgumentError("origin: (" + Num(origin.lon_deg) + ", " + Num(origin.lat_deg) +
                        ") deg is not a longitude in [-180, 180] and a latitude in [-90, 90]");
  }
  proj_->ctx = proj_context_create();
  proj_log_level(proj_->ctx, PJ_LOG_NONE);
  const std::string def =
      "+proj=pipeline +step +proj=unitconvert +xy_in=deg +xy_out=rad "
      "+step +proj=cart +ellps=WGS84 "
      "+step +proj=topocentric +ellps=WGS84 +lon_0=" + Num(origin.lon_deg) +
      " +lat_0=" + Num(origin.lat_deg) + " +h_0=0";
  proj_->pipeline = proj_create(proj_->ctx, def.c_str());
  if (proj_->pipeline == nullptr) {
    throw ArgumentError("origin: PROJ cannot build the local frame (" +
                        std::string(proj_context_errno_string(proj_->ctx, proj_context_errno(proj_->ctx))) +
                        ")");
  }
}

EnuFrame::~EnuFrame() = default;

Vec2 EnuFrame::ToEnu(const GeoPoint& p) const {
  const PJ_COORD out = proj_trans(proj_->pipeline, PJ_FWD, proj_coord(p.lon_deg, p.lat_deg, 0.0, 0.0));
  return Vec2(out.xyz.x, out.xyz.y);
}

GeoPoint EnuFrame::ToGeo(const Vec2& en) const {
  double up = 0.0;
  PJ_COORD g{};
  for (int k = 0; k < 6; ++k) {
    g = proj_trans(proj_->pipeline, PJ_INV, proj_coord(en.x(), en.y(), up, 0.0));
    // Moving along the local vertical by -h puts the point on the ellipsoid.
    up -= g.xyz.z;
    if (std::fabs(g.xyz.z) < 1e-9) break;
  }
  return GeoPoint{g.xyz.x, g.xyz.y};
}

namespace {

// ---- JSON with positions ----------------------------------------------------

// A char iterator that reports how far the parser has read.
class CountingIterator {
 public:
  using iterator_category = std::input_iterator_tag;
  using value_type = char;
  using difference_type = std::ptrdiff_t;
  using pointer = const char*;
  using reference = const char&;
  CountingIterator(const char* p, const char* base, std::size_t* read)
      : p_(p), base_(base), read_(read) {}
  reference operator*() const { return *p_; }
  CountingIterator& operator++() {
    ++p_;
    *read_ = static_cast<std::size_t>(p_ - base_);
    return *this;
  }
  CountingIterator operator++(int) {
    CountingIterator t = *this;
    ++*this;
    return t;
  }
  bool operator==(const CountingIterator& o) const { return p_ == o.p_; }
  bool operator!=(const CountingIterator& o) const { return p_ != o.p_; }

 private:
  const char* p_;
  const char* base_;
  std::size_t* read_;
};

// The parsed document and the byte offset of each array and object in it,
// by JSON pointer ("/features/0/geometry").
struct Document {
  std::string path;
  std::string text;
  Json json;
  std::map<std::string, std::size_t> offsets;

  SourceLocation At(std::size_t offset) const {
    SourceLocation l{path, 1, 1};
    for (std::size_t i = 0; i < offset && i < text.size(); ++i) {
      if (text[i] == '\n') {
        ++l.line;
        l.column = 1;
      } else {
        ++l.column;
      }
    }
    return l;
  }
  SourceLocation At(const std::string& pointer) const {
    // The nearest recorded container at or above the pointer.
    std::string p = pointer;
    for (;;) {
      auto it = offsets.find(p);
      if (it != offsets.end()) return At(it->second);
      if (p.empty()) return SourceLocation{path, 0, 0};
      p = p.substr(0, p.rfind('/'));
    }
  }
};

// "/features/0/geometry/coordinates/1" -> "features[0].geometry.coordinates[1]".
std::string Dotted(const std::string& pointer) {
  std::string out;
  std::size_t i = 1;
  while (i <= pointer.size() && !pointer.empty()) {
    const std::size_t j = std::min(pointer.find('/', i), pointer.size());
    const std::string tok = pointer.substr(i, j - i);
    const bool index = !tok.empty() && std::all_of(tok.begin(), tok.end(), ::isdigit);
    if (index) {
      out += "[" + tok + "]";
    } else {
      out += (out.empty() ? "" : ".") + tok;
    }
    i = j + 1;
  }
  return out;
}

Document Parse(const std::string& path) {
  constexpr std::size_t kMaxDepth = 64;
  Document d;
  d.path = path;
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(SourceLocation{path, 0, 0}, "", "cannot open the GeoJSON file");
  std::ostringstream ss;
  ss << in.rdbuf();
  d.text = ss.str();
  std::size_t read = 0;
  struct Frame {
    bool array;
    std::size_t index;
    std::string key;
  };
  std::vector<Frame> stack;
  auto here = [&stack]() {
    std::string p;
    for (const Frame& f : stack) p += "/" + (f.array ? std::to_string(f.index) : f.key);
    return p;
  };
  auto element_done = [&stack]() {
    if (!stack.empty() && stack.back().array) ++stack.back().index;
  };
  const char* base = d.text.data();
  const auto callback = [&](int, Json::parse_event_t ev, Json& parsed) {
    switch (ev) {
      case Json::parse_event_t::object_start:
      case Json::parse_event_t::array_start:
        // A field nests a few levels (collection, feature, geometry,
        // coordinates, ring, point); the bound keeps a broken file from
        // costing time and memory in the square of its depth (here()).
        if (stack.size() >= kMaxDepth) {
          throw InputError(d.At(read == 0 ? 0 : read - 1), "",
                           "invalid JSON for a field: arrays and objects nested more than " +
                               std::to_string(kMaxDepth) +
                               " deep; expected a GeoJSON Feature, FeatureCollection "
                               "or geometry (a few levels)");
        }
        d.offsets[here()] = read == 0 ? 0 : read - 1;
        stack.push_back({ev == Json::parse_event_t::array_start, 0, ""});
        break;
      case Json::parse_event_t::key:
        stack.back().key = parsed.get<std::string>();
        break;
      case Json::parse_event_t::object_end:
      case Json::parse_event_t::array_end:
        stack.pop_back();
        element_done();
        break;
      case Json::parse_event_t::value:
        element_done();
        break;
    }
    return true;
  };
  try {
    d.json = Json::parse(CountingIterator(base, base, &read),
                         CountingIterator(base + d.text.size(), base, &read), callback);
  } catch (const Json::parse_error& e) {
    std::string what = e.what();
    // "[json.exception.parse_error.101] parse error at line 3, column 5: <why>"
    const std::size_t col = what.find("column ");
    const std::size_t colon = col == std::string::npos ? std::string::npos : what.find(": ", col);
    if (colon != std::string::npos) what = what.substr(colon + 2);
    throw InputError(d.At(e.byte == 0 ? 0 : e.byte - 1), "", "invalid JSON: " + what);
  } catch (const Json::out_of_range& e) {
    // A number too large for a double (1e999): where the parser stopped.
    std::string what = e.what();
    const std::size_t close = what.find("] ");
    if (close != std::string::npos) what = what.substr(close + 2);
    throw InputError(d.At(read == 0 ? 0 : read - 1), "",
                     "invalid JSON: " + what + "; expected finite numbers");
  }
  return d;
}

// ---- the field ----------------------------------------------------------------

class Reader {
 public:
  Reader(const Document& d, std::string feature) : d_(d), feature_(std::move(feature)) {}

  [[noreturn]] void Fail(const std::string& pointer, const std::string& problem) const {
    throw InputError(d_.At(pointer), Dotted(pointer), feature_ + ": " + problem);
  }
  const Json& At(const std::string& pointer) const { return d_.json.at(Json::json_pointer(pointer)); }

 private:
  const Document& d_;
  std::string feature_;
};

std::string TypeOf(const Json& j) {
  if (j.is_object() && j.contains("type") && j["type"].is_string()) return j["type"].get<std::string>();
  return "";
}

std::string Describe(const Json& j) {
  std::string s = j.dump();
  if (s.size() > 40) s = s.substr(0, 37) + "...";
  return s;
}

// The CRS the file names in its legacy `crs` member, if any.
std::optional<std::string> FileCrs(const Document& d) {
  if (!d.json.is_object() || !d.json.contains("crs")) return std::nullopt;
  const Json& c = d.json["crs"];
  if (c.is_null()) return std::nullopt;
  if (c.is_object() && TypeOf(c) == "name" && c.contains("properties") &&
      c["properties"].is_object() && c["properties"].contains("name") &&
      c["properties"]["name"].is_string()) {
    return c["properties"]["name"].get<std::string>();
  }
  throw InputError(d.At(std::string("/crs")), "crs",
                   "value " + Describe(c) +
                       "; expected a named CRS: {\"type\": \"name\", \"properties\": {\"name\": "
                       "\"EPSG:32632\"}}");
}

bool IsWgs84LonLat(const std::string& crs) {
  return crs == "OGC:CRS84" || crs == "urn:ogc:def:crs:OGC:1.3:CRS84" ||
         crs == "urn:ogc:def:crs:OGC::CRS84" || crs == "CRS84";
}

// Converts positions of a CRS to WGS84 longitude and latitude.
class ToWgs84 {
 public:
  explicit ToWgs84(const std::string& crs) {
    ctx_ = proj_context_create();
    proj_log_level(ctx_, PJ_LOG_NONE);
    PJ* src = proj_create(ctx_, crs.c_str());
    if (src == nullptr || !proj_is_crs(src)) {
      if (src != nullptr) proj_destroy(src);
      Cleanup();
      throw ArgumentError("crs: '" + crs + "' is not a CRS PROJ knows; expected e.g. EPSG:32632 (UTM 32N)");
    }
    PJ* wgs84 = proj_create(ctx_, "EPSG:4326");
    PJ* t = wgs84 == nullptr ? nullptr
                             : proj_create_crs_to_crs_from_pj(ctx_, src, wgs84, nullptr, nullptr);
    proj_destroy(src);
    if (wgs84 != nullptr) proj_destroy(wgs84);
    if (t == nullptr) {
      Cleanup();
      throw ArgumentError("crs: PROJ has no transformation from '" + crs + "' to WGS84");
    }
    pj_ = proj_normalize_for_visualization(ctx_, t);
    proj_destroy(t);
    if (pj_ == nullptr) {
      Cleanup();
      throw ArgumentError("crs: PROJ cannot order the axes of '" + crs + "'");
    }
  }
  ~ToWgs84() { Cleanup(); }
  ToWgs84(const ToWgs84&) = delete;
  ToWgs84& operator=(const ToWgs84&) = delete;
  GeoPoint operator()(double x, double y) const {
    const PJ_COORD o = proj_trans(pj_, PJ_FWD, proj_coord(x, y, 0.0, 0.0));
    return GeoPoint{o.lp.lam, o.lp.phi};
  }

 private:
  void Cleanup() {
    if (pj_ != nullptr) proj_destroy(pj_);
    if (ctx_ != nullptr) proj_context_destroy(ctx_);
    pj_ = nullptr;
    ctx_ = nullptr;
  }
  PJ_CONTEXT* ctx_ = nullptr;
  PJ* pj_ = nullptr;
};

std::string FeatureLabel(const Json& f, std::size_t index) {
  if (f.contains("properties") && f["properties"].is_object() && f["properties"].contains("name") &&
      f["properties"]["name"].is_string()) {
    return "feature '" + f["properties"]["name"].get<std::string>() + "'";
  }
  if (f.contains("id") && (f["id"].is_string() || f["id"].is_number_integer())) {
    return "feature id " + (f["id"].is_string() ? "'" + f["id"].get<std::string>() + "'" : f["id"].dump());
  }
  return "feature " + std::to_string(index);
}

}  // namespace

GeoJsonField ReadGeoJsonField(const std::string& path, const GeoJsonFieldOptions& opt) {
  const Document d = Parse(path);
  const Json& root = d.json;
  const std::string type = TypeOf(root);
  if (type.empty()) {
    throw InputError(d.At(std::string()), "",
                     "expected a GeoJSON object with a \"type\" (FeatureCollection, Feature or "
                     "Polygon)");
  }
  // The feature, and the pointer to its geometry.
  std::string geometry = "", label = "the geometry";
  if (type == "FeatureCollection") {
    if (!root.contains("features") || !root["features"].is_array()) {
      throw InputError(d.At(std::string()), "features", "a FeatureCollection needs a \"features\" array");
    }
    const Json& fs = root["features"];
    std::optional<std::size_t> pick;
    if (opt.feature_index) {
      if (*opt.feature_index < 0 || *opt.feature_index >= static_cast<long long>(fs.size())) {
        throw ArgumentError("feature: index " + std::to_string(*opt.feature_index) + " is not in " +
                            path + "'s " + std::to_string(fs.size()) + " features; expected 0 to " +
                            std::to_string(static_cast<long long>(fs.size()) - 1));
      }
      pick = static_cast<std::size_t>(*opt.feature_index);
    } else if (opt.feature_name) {
      std::vector<std::string> names;
      for (std::size_t i = 0; i < fs.size(); ++i) {
        const Json& f = fs[i];
        const bool by_name = f.contains("properties") && f["properties"].is_object() &&
                             f["properties"].contains("name") && f["properties"]["name"] == *opt.feature_name;
        const bool by_id = f.contains("id") && f["id"] == *opt.feature_name;
        if (by_name || by_id) {
          if (pick) {
            throw ArgumentError("feature: '" + *opt.feature_name + "' names features " +
                                std::to_string(*pick) + " and " + std::to_string(i) + " of " +
                                path + "; use an index");
          }
          pick = i;
        }
        names.push_back(FeatureLabel(f, i));
      }
      if (!pick) {
        std::string all;
        for (const auto& n : names) all += (all.empty() ? "" : ", ") + n;
        throw ArgumentError("feature: no feature of " + path + " is named '" + *opt.feature_name +
                            "' (by properties.name or id); it has: " + (all.empty() ? "none" : all));
      }
    } else {
      if (fs.size() != 1) {
        throw InputError(d.At(std::string("/features")), "features",
                         "the collection has " + std::to_string(fs.size()) +
                             " features; expected exactly one, or name one with the scenario's "
                             "'feature' key (a name or an index)");
      }
      pick = 0;
    }
    geometry = "/features/" + std::to_string(*pick);
    label = FeatureLabel(fs[*pick], *pick);
    if (TypeOf(fs[*pick]) != "Feature") {
      throw InputError(d.At(geometry), Dotted(geometry), label + ": expected an object of type Feature");
    }
    geometry += "/geometry";
  } else if (type == "Feature") {
    label = FeatureLabel(root, 0);
    geometry = "/geometry";
  } else if (opt.feature_name || opt.feature_index) {
    throw ArgumentError("feature: " + path + " is a bare " + type + ", not a FeatureCollection");
  }
  const Reader rd(d, label);
  if (geometry != "" && !(root.contains(Json::json_pointer(geometry)) && rd.At(geometry).is_object())) {
    rd.Fail(geometry.substr(0, geometry.rfind('/')), "has no geometry; expected a Polygon");
  }
  const Json& g = geometry.empty() ? root : rd.At(geometry);
  const std::string gtype = TypeOf(g);
  std::string rings_ptr = geometry + "/coordinates";
  if (gtype == "MultiPolygon") {
    if (!g.contains("coordinates") || !g["coordinates"].is_array() || g["coordinates"].size() != 1) {
      rd.Fail(geometry, "a MultiPolygon of " +
                            std::to_string(g.contains("coordinates") && g["coordinates"].is_array()
                                               ? g["coordinates"].size()
                                               : 0) +
                            " polygons; expected one polygon (one field per feature)");
    }
    rings_ptr += "/0";
  } else if (gtype != "Polygon") {
    rd.Fail(geometry, "the geometry is " + (gtype.empty() ? std::string("not a GeoJSON geometry") : "a " + gtype) +
                          "; expected a Polygon (outer ring and holes)");
  }
  if (!root.contains(Json::json_pointer(rings_ptr)) || !rd.At(rings_ptr).is_array() || rd.At(rings_ptr).empty()) {
    rd.Fail(rings_ptr, "a Polygon needs \"coordinates\": an array of rings, the outer ring first");
  }
  // The CRS.
  const std::optional<std::string> file_crs = FileCrs(d);
  if (file_crs && opt.crs && *file_crs != *opt.crs) {
    throw ArgumentError("crs: '" + *opt.crs + "' disagrees with the CRS " + path + " names, '" +
                        *file_crs + "'; give one of them");
  }
  GeoJsonField out;
  out.crs = file_crs ? *file_crs : (opt.crs ? *opt.crs : "OGC:CRS84");
  out.feature = label;
  std::unique_ptr<ToWgs84> to_wgs84;
  if (!IsWgs84LonLat(out.crs)) {
    try {
      to_wgs84 = std::make_unique<ToWgs84>(out.crs);
    } catch (const ArgumentError& e) {
      if (!file_crs) throw;
      throw InputError(d.At(std::string("/crs")), "crs", std::string(e.what()).substr(5));
    }
  }
  // The positions, in longitude and latitude.
  const Json& rings = rd.At(rings_ptr);
  std::vector<std::vector<GeoPoint>> geo;
  for (std::size_t r = 0; r < rings.size(); ++r) {
    const std::string rp = rings_ptr + "/" + std::to_string(r);
    const std::string what = r == 0 ? "the outer ring" : "hole " + std::to_string(r);
    const Json& ring = rings[r];
    if (!ring.is_array()) rd.Fail(rp, what + " is " + Describe(ring) + "; expected an array of positions");
    if (ring.size() < 4) {
      rd.Fail(rp, what + " has " + std::to_string(ring.size()) +
                      " positions; expected at least 4 (3 vertices and the first again)");
    }
    std::vector<GeoPoint> pts;
    for (std::size_t i = 0; i < ring.size(); ++i) {
      const std::string pp = rp + "/" + std::to_string(i);
      const Json& pos = ring[i];
      if (!pos.is_array() || pos.size() < 2 || pos.size() > 3 || !pos[0].is_number() || !pos[1].is_number()) {
        rd.Fail(pp, what + " position " + std::to_string(i) + " is " + Describe(pos) +
                        "; expected [x, y] or [x, y, z] numbers");
      }
      const double x = pos[0].get<double>(), y = pos[1].get<double>();
      if (!std::isfinite(x) || !std::isfinite(y)) {
        rd.Fail(pp, what + " position " + std::to_string(i) + " has a non-finite coordinate");
      }
      GeoPoint p{x, y};
      if (to_wgs84) {
        p = (*to_wgs84)(x, y);
        if (!std::isfinite(p.lon_deg) || !std::isfinite(p.lat_deg) || !GeoInRange(p)) {
          rd.Fail(pp, what + " position " + std::to_string(i) + " (" + Num(x) + ", " + Num(y) +
                          ") is outside where " + out.crs + " converts to WGS84");
        }
      } else if (std::fabs(y) > 90.0) {
        rd.Fail(pp, what + " position " + std::to_string(i) + " has latitude " + Num(y) +
                        "; expected [longitude, latitude] degrees with latitude in [-90, 90] "
                        "(projected coordinates need a crs)");
      } else if (std::fabs(x) > 180.0) {
        rd.Fail(pp, what + " position " + std::to_string(i) + " has longitude " + Num(x) +
                        "; expected longitude in [-180, 180] (projected coordinates need a crs)");
      }
      pts.push_back(p);
    }
    if (ring.front()[0] != ring.back()[0] || ring.front()[1] != ring.back()[1]) {
      rd.Fail(rp + "/" + std::to_string(ring.size() - 1),
              what + " is not closed: its last position must repeat its first (RFC 7946, 3.1.6)");
    }
    pts.pop_back();
    geo.push_back(std::move(pts));
  }
  // The frame.
  if (opt.origin) {
    out.origin = *opt.origin;
    out.origin_given = true;
  } else {
    double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
    for (const GeoPoint& p : geo[0]) {
      x0 = std::min(x0, p.lon_deg);
      x1 = std::max(x1, p.lon_deg);
      y0 = std::min(y0, p.lat_deg);
      y1 = std::max(y1, p.lat_deg);
    }
    out.origin = GeoPoint{0.5 * (x0 + x1), 0.5 * (y0 + y1)};
  }
  const EnuFrame frame(out.origin);
  for (std::size_t r = 0; r < geo.size(); ++r) {
    Ring ring;
    for (const GeoPoint& p : geo[r]) ring.push_back(frame.ToEnu(p));
    if (r == 0) {
      out.field.outer = std::move(ring);
    } else {
      out.field.holes.push_back(std::move(ring));
    }
  }
  if (auto bad = CheckField(out.field)) {
    const std::string rp = rings_ptr + "/" + std::to_string(bad->ring);
    rd.Fail(bad->vertex >= 0 ? rp + "/" + std::to_string(bad->vertex) : rp,
            (bad->ring == 0 ? std::string("the outer ring") : "hole " + std::to_string(bad->ring)) +
                (bad->vertex >= 0 ? " at position " + std::to_string(bad->vertex) : "") + " " +
                bad->message);
  }
  return out;
}

}  // namespace furrow
