// GeoJSON fields: the WGS84 -> local ENU conversion against an independent
// local-tangent-plane computation, a known distance and a round trip;
// reading features, holes, origins and a projected CRS; and the located
// errors, messages checked.
#include "furrow/config/geojson_field.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include "../argument_error_message.h"
#include "../input_error_message.h"
#include "../temp_dir.h"

namespace furrow {
namespace {

constexpr double kPi = 3.14159265358979323846;

// WGS84 geodetic (height 0) -> ECEF -> ENU at the origin, written out.
Vec2 ReferenceEnu(const GeoPoint& o, const GeoPoint& p) {
  const double a = 6378137.0, f = 1.0 / 298.257223563, e2 = f * (2 - f);
  auto ecef = [&](const GeoPoint& g) {
    const double lat = g.lat_deg * kPi / 180, lon = g.lon_deg * kPi / 180;
    const double n = a / std::sqrt(1 - e2 * std::sin(lat) * std::sin(lat));
    return Eigen::Vector3d(n * std::cos(lat) * std::cos(lon), n * std::cos(lat) * std::sin(lon),
                           n * (1 - e2) * std::sin(lat));
  };
  const Eigen::Vector3d d = ecef(p) - ecef(o);
  const double lat = o.lat_deg * kPi / 180, lon = o.lon_deg * kPi / 180;
  const double e = -std::sin(lon) * d.x() + std::cos(lon) * d.y();
  const double nn = -std::sin(lat) * std::cos(lon) * d.x() - std::sin(lat) * std::sin(lon) * d.y() +
                    std::cos(lat) * d.z();
  return Vec2(e, nn);
}

TEST(EnuFrameTest, AgreesWithTheLocalTangentPlane) {
  const GeoPoint o{10.1343, 56.2220};
  const EnuFrame frame(o);
  EXPECT_NEAR(frame.ToEnu(o).norm(), 0.0, 1e-9);
  for (const GeoPoint& p : {GeoPoint{10.1350, 56.2225}, GeoPoint{10.1200, 56.2100},
                            GeoPoint{10.1500, 56.2300}}) {
    const Vec2 got = frame.ToEnu(p), want = ReferenceEnu(o, p);
    EXPECT_NEAR(got.x(), want.x(), 1e-6);
    EXPECT_NEAR(got.y(), want.y(), 1e-6);
  }
}

TEST(EnuFrameTest, AThousandthOfADegreeOfLatitudeAt56North) {
  const EnuFrame frame(GeoPoint{10.0, 56.0});
  const Vec2 north = frame.ToEnu(GeoPoint{10.0, 56.001});
  // Meridian radius of curvature M = a (1 - e^2) / (1 - e^2 sin^2 lat)^1.5
  // = 6,379,457 m at 56 deg: 1e-3 deg is 111.34 m.
  EXPECT_NEAR(north.y(), 111.34, 0.01);
  EXPECT_NEAR(north.x(), 0.0, 1e-6);
  // East: N cos(lat) with N = a / sqrt(1 - e^2 sin^2 lat) = 6,392,853 m:
  // 62.39 m.
  EXPECT_NEAR(frame.ToEnu(GeoPoint{10.001, 56.0}).x(), 62.39, 0.01);
}

TEST(EnuFrameTest, RoundTrips) {
  const EnuFrame frame(GeoPoint{10.1343, 56.2220});
  for (const Vec2& en : {Vec2(0, 0), Vec2(120.5, -80.25), Vec2(-900, 1500)}) {
    const GeoPoint g = frame.ToGeo(en);
    const Vec2 back = frame.ToEnu(g);
    EXPECT_NEAR(back.x(), en.x(), 1e-6);
    EXPECT_NEAR(back.y(), en.y(), 1e-6);
  }
  EXPECT_EQ(ArgumentErrorMessage([] { EnuFrame f(GeoPoint{10.0, 91.0}); }),
            "origin: (10, 91) deg is not a longitude in [-180, 180] and a latitude in [-90, 90]");
}

class GeoJsonFieldTest : public ::testing::Test {
 protected:
  // In the test's own scratch directory (furrow_test::TempDir).
  std::string Write(const std::string& name, const std::string& text) {
    return dir_.Write(name, text);
  }
  furrow_test::TempDir dir_;
};

// A 100 x 60 m rectangle with a 20 x 20 m square hole, in lon/lat near
// Aarhus (1e-3 deg of latitude 111.35 m, of longitude 62.0 m at 56.22 N).
std::string Polygon(const std::string& extra = "") {
  return R"({"type": "Feature", "properties": {"name": "test field"},)" + extra + R"(
 "geometry": {"type": "Polygon", "coordinates": [
  [[10.13, 56.22], [10.1316, 56.22], [10.1316, 56.2205], [10.13, 56.2205], [10.13, 56.22]],
  [[10.1305, 56.2201], [10.1305, 56.2203], [10.1308, 56.2203], [10.1308, 56.2201], [10.1305, 56.2201]]
 ]}})";
}

TEST_F(GeoJsonFieldTest, ReadsAFeatureWithAHoleAroundTheBoundingBoxCentre) {
  const GeoJsonField g = ReadGeoJsonField(Write("f.geojson", Polygon()), {});
  ASSERT_EQ(g.field.outer.size(), 4u);  // the closing position dropped
  ASSERT_EQ(g.field.holes.size(), 1u);
  EXPECT_EQ(g.crs, "OGC:CRS84");
  EXPECT_EQ(g.feature, "feature 'test field'");
  EXPECT_FALSE(g.origin_given);
  EXPECT_NEAR(g.origin.lon_deg, 10.1308, 1e-12);
  EXPECT_NEAR(g.origin.lat_deg, 56.22025, 1e-12);
  const EnuFrame frame(g.origin);
  const Vec2 sw = frame.ToEnu(GeoPoint{10.13, 56.22});
  EXPECT_NEAR(g.field.outer[0].x(), sw.x(), 1e-9);
  EXPECT_NEAR(g.field.outer[0].y(), sw.y(), 1e-9);
  // 0.0016 deg x 0.0005 deg less 0.0003 x 0.0002 deg.
  const double ex = ReferenceEnu(g.origin, GeoPoint{10.1316, 56.22025}).x() * 2;
  const double ny = ReferenceEnu(g.origin, GeoPoint{10.1308, 56.2205}).y() * 2;
  EXPECT_NEAR(FieldArea(g.field), ex * ny - (ex * 3 / 16) * (ny * 2 / 5), 0.01 * ex * ny / 100);
  GeoJsonFieldOptions o;
  o.origin = GeoPoint{10.13, 56.22};
  const GeoJsonField h = ReadGeoJsonField(Write("f.geojson", Polygon()), o);
  EXPECT_TRUE(h.origin_given);
  EXPECT_NEAR(h.field.outer[0].norm(), 0.0, 1e-6);
}

TEST_F(GeoJsonFieldTest, PicksAFeatureOfACollection) {
  const std::string fc = R"({"type": "FeatureCollection", "features": [)" + Polygon() + R"(,
    {"type": "Feature", "id": "track", "properties": {}, "geometry": {"type": "LineString",
     "coordinates": [[10.13, 56.22], [10.14, 56.23]]}}]})";
  const std::string path = Write("fc.geojson", fc);
  GeoJsonFieldOptions o;
  o.feature_name = "test field";
  EXPECT_EQ(ReadGeoJsonField(path, o).field.holes.size(), 1u);
  o.feature_name.reset();
  o.feature_index = 0;
  EXPECT_EQ(ReadGeoJsonField(path, o).feature, "feature 'test field'");
  o.feature_index = 1;
  EXPECT_EQ(InputErrorMessage([&] { ReadGeoJsonField(path, o); }),
            path + ":6:70: field 'features[1].geometry': feature id 'track': the geometry is a "
                   "LineString; expected a Polygon (outer ring and holes)");
  o.feature_index = 5;
  EXPECT_EQ(ArgumentErrorMessage([&] { ReadGeoJsonField(path, o); }),
            "feature: index 5 is not in " + path + "'s 2 features; expected 0 to 1");
  o.feature_index.reset();
  o.feature_name = "pond";
  EXPECT_EQ(ArgumentErrorMessage([&] { ReadGeoJsonField(path, o); }),
            "feature: no feature of " + path +
                " is named 'pond' (by properties.name or id); it has: feature 'test field', "
                "feature id 'track'");
  EXPECT_EQ(InputErrorMessage([&] { ReadGeoJsonField(path, {}); }),
            path + ":1:43: field 'features': the collection has 2 features; expected exactly "
                   "one, or name one with the scenario's 'feature' key (a name or an index)");
}

TEST_F(GeoJsonFieldTest, ProjectedCoordinatesGoThroughWgs84) {
  // UTM 32N, about where the lon/lat field above is: a 100 x 60 m rectangle.
  const std::string text = R"({"type": "Polygon", "crs": {"type": "name", "properties": {"name": "EPSG:32632"}},
   "coordinates": [[[570000, 6231000], [570100, 6231000], [570100, 6231060], [570000, 6231060], [570000, 6231000]]]})";
  const GeoJsonField g = ReadGeoJsonField(Write("utm.geojson", text), {});
  EXPECT_EQ(g.crs, "EPSG:32632");
  // Grid distances are true ones times the scale factor (0.9996 to 0.99967
  // here): the area within 0.1 %.
  EXPECT_NEAR(FieldArea(g.field), 6000.0 / (0.99963 * 0.99963), 6.0);
  EXPECT_NEAR(g.origin.lat_deg, 56.22, 0.01);
  // The same CRS from the scenario, and a scenario CRS at odds with the file's.
  GeoJsonFieldOptions o;
  o.crs = "EPSG:25832";
  EXPECT_EQ(ArgumentErrorMessage([&] { ReadGeoJsonField(Write("utm.geojson", text), o); }),
            "crs: 'EPSG:25832' disagrees with the CRS " + Write("utm.geojson", text) +
                " names, 'EPSG:32632'; give one of them");
  o.crs = "EPSG:999999";
  EXPECT_EQ(ArgumentErrorMessage([&] { ReadGeoJsonField(Write("f.geojson", Polygon()), o); }),
            "crs: 'EPSG:999999' is not a CRS PROJ knows; expected e.g. EPSG:32632 (UTM 32N)");
}

struct BadCase {
  const char* name;
  std::string text;
  std::string message;  // after "<path>:"
};

TEST_F(GeoJsonFieldTest, BadInputIsALocatedError) {
  const std::string ring3 = R"([[10.13, 56.22], [10.131, 56.22], [10.13, 56.22]])";
  const std::vector<BadCase> cases = {
      {"syntax", "{\"type\": \"Polygon\",\n \"coordinates\": [[[10.13, 56.22],, ]]}",
       "2:34: invalid JSON: syntax error while parsing value - unexpected ','; expected '[', '{', "
       "or a literal"},
      {"not_polygon", R"({"type": "Point", "coordinates": [10.13, 56.22]})",
       "1:1: the geometry: the geometry is a Point; expected a Polygon (outer ring and holes)"},
      {"few", R"({"type": "Polygon", "coordinates": [)" + ring3 + "]}",
       "1:37: field 'coordinates[0]': the geometry: the outer ring has 3 positions; expected at "
       "least 4 (3 vertices and the first again)"},
      {"open",
       R"({"type": "Polygon", "coordinates": [[[10.13, 56.22], [10.131, 56.22], [10.131, 56.221], [10.13, 56.221]]]})",
       "1:89: field 'coordinates[0][3]': the geometry: the outer ring is not closed: its last "
       "position must repeat its first (RFC 7946, 3.1.6)"},
      {"bow_tie",
       "{\"type\": \"Polygon\", \"coordinates\": [[\n [10.13, 56.22],\n [10.131, 56.221],\n "
       "[10.131, 56.22],\n [10.13, 56.221],\n [10.13, 56.22]]]}",
       "2:2: field 'coordinates[0][0]': the geometry: the outer ring at position 0 is "
       "self-intersecting: edge 0-1 meets edge 2-3"},
      {"latitude",
       R"({"type": "Polygon", "coordinates": [[[10.13, 56.22], [10.131, 96.22], [10.131, 56.221], [10.13, 56.22]]]})",
       "1:54: field 'coordinates[0][1]': the geometry: the outer ring position 1 has latitude "
       "96.22; expected [longitude, latitude] degrees with latitude in [-90, 90] (projected "
       "coordinates need a crs)"},
      {"infinite",
       R"({"type": "Polygon", "coordinates": [[[10.13, 56.22], [1e999, 56.22], [10.131, 56.221], [10.13, 56.22]]]})",
       "1:60: invalid JSON: number overflow parsing '1e999'; expected finite numbers"},
      {"hole_outside",
       R"({"type": "Feature", "properties": {"name": "north"}, "geometry": {"type": "Polygon", "coordinates": [
  [[10.13, 56.22], [10.1316, 56.22], [10.1316, 56.2205], [10.13, 56.2205], [10.13, 56.22]],
  [[10.14, 56.23], [10.141, 56.23], [10.141, 56.231], [10.14, 56.23]]]}})",
       "3:3: field 'geometry.coordinates[1]': feature 'north': hole 1 lies outside the field's "
       "outer ring"},
      {"hole_crossing",
       R"({"type": "Feature", "properties": {"name": "north"}, "geometry": {"type": "Polygon", "coordinates": [
  [[10.13, 56.22], [10.1316, 56.22], [10.1316, 56.2205], [10.13, 56.2205], [10.13, 56.22]],
  [[10.1314, 56.2201], [10.1320, 56.2201], [10.1320, 56.2203], [10.1314, 56.2201]]]}})",
       "3:4: field 'geometry.coordinates[1][0]': feature 'north': hole 1 at position 0 crosses "
       "the field's boundary: its edge 0-1 meets the outer ring's edge 1-2"},
      {"deep", "{\"type\": \"Polygon\", \"coordinates\": " + std::string(100000, '[') +
                   std::string(100000, ']') + "}",
       "1:99: invalid JSON for a field: arrays and objects nested more than 64 deep; expected "
       "a GeoJSON Feature, FeatureCollection or geometry (a few levels)"},
      {"unknown_crs",
       R"({"type": "Polygon", "crs": {"type": "name", "properties": {"name": "EPSG:999999"}}, "coordinates": [[[0, 0], [1, 0], [1, 1], [0, 0]]]})",
       "1:28: field 'crs': 'EPSG:999999' is not a CRS PROJ knows; expected e.g. EPSG:32632 (UTM "
       "32N)"},
  };
  for (const BadCase& c : cases) {
    SCOPED_TRACE(c.name);
    const std::string path = Write(std::string(c.name) + ".geojson", c.text);
    EXPECT_EQ(InputErrorMessage([&] { ReadGeoJsonField(path, {}); }), path + ":" + c.message);
  }
}

}  // namespace
}  // namespace furrow
