#pragma once
/// @file
/// Fields from GeoJSON files (RFC 7946) in a local east-north-up frame.
///
/// The file is a FeatureCollection, a Feature or a bare geometry; the
/// geometry is a Polygon (outer ring, then holes) or a MultiPolygon of
/// exactly one polygon (what GIS tools often write for one). In a
/// FeatureCollection the feature is the only one, or the one named by a
/// string (its `properties.name`, else its `id`) or an index.
///
/// Coordinates are WGS84 longitude, latitude in degrees (RFC 7946's only
/// CRS), unless a CRS is named: by the file's legacy (2008 GeoJSON) member
/// `"crs": {"type": "name", "properties": {"name": "EPSG:32632"}}` or by
/// the caller (the scenario's `crs` key); when both are given they must
/// agree. Any CRS PROJ knows is accepted (EPSG codes, OGC URNs); its
/// coordinates are taken in GIS order (easting/longitude first).
///
/// Every position becomes metres in the local ENU frame (x east, y north)
/// tangent to the WGS84 ellipsoid at the origin: WGS84 geodetic -> ECEF ->
/// topocentric (PROJ `cart` + `topocentric`), the height taken as 0. The
/// origin is the caller's, or else the centre of the outer ring's
/// longitude/latitude bounding box.
///
/// Every problem is an InputError naming the file, the line and column of
/// the offending JSON value, the feature and what is wrong: JSON syntax,
/// no polygon, too few vertices, an unclosed ring, non-numeric or
/// non-finite coordinates, latitude or longitude out of range, an unknown
/// CRS, a self-intersecting ring, a hole outside or crossing the field.

#include <memory>
#include <optional>
#include <string>

#include "furrow/control/field.h"
#include "furrow/core/error.h"
#include "furrow/core/geometry.h"

namespace furrow {

/// A point on the WGS84 ellipsoid, degrees.
struct GeoPoint {
  double lon_deg = 0.0;  ///< Longitude, east positive, in [-180, 180].
  double lat_deg = 0.0;  ///< Latitude, north positive, in [-90, 90].
};

/// The local east-north-up frame at an origin on the WGS84 ellipsoid (a
/// PROJ pipeline; the class keeps PROJ out of this header). Not copyable;
/// one object per thread.
class EnuFrame {
 public:
  /// Throws ArgumentError for an origin out of range or if PROJ cannot
  /// build the pipeline.
  explicit EnuFrame(const GeoPoint& origin);
  ~EnuFrame();
  EnuFrame(const EnuFrame&) = delete;
  EnuFrame& operator=(const EnuFrame&) = delete;

  const GeoPoint& origin() const { return origin_; }
  /// East and north of the point at height 0 (the ellipsoid), metres.
  Vec2 ToEnu(const GeoPoint& p) const;
  /// The point on the ellipsoid whose ToEnu is en (the up component found
  /// by iteration, to well below a micrometre).
  GeoPoint ToGeo(const Vec2& en) const;

 private:
  struct Proj;
  GeoPoint origin_;
  std::unique_ptr<Proj> proj_;
};

/// How to read a GeoJSON field.
struct GeoJsonFieldOptions {
  /// Which feature of a FeatureCollection: by name (or id), or index;
  /// neither: the collection must hold exactly one.
  std::optional<std::string> feature_name;
  std::optional<long long> feature_index;
  /// The CRS of the coordinates when the file does not name one ("EPSG:xxxx",
  /// anything proj_create accepts); must match the file's if it does.
  std::optional<std::string> crs;
  /// The ENU frame's origin; default: the centre of the outer ring's
  /// bounding box in longitude and latitude.
  std::optional<GeoPoint> origin;
};

/// A field read from GeoJSON, and where its frame is.
struct GeoJsonField {
  Field field;              ///< ENU metres; rings without their closing vertex.
  GeoPoint origin;          ///< The ENU frame's origin.
  bool origin_given = false;  ///< From the options, not the bounding box.
  std::string crs;          ///< The coordinates' CRS ("OGC:CRS84" by default).
  std::string feature;      ///< "name 'X'", "id 'X'", "index N" or "the geometry".
};

/// Where a scenario's GeoJSON field came from and where its local frame is
/// (summary.json records it, `furrow validate` prints it).
struct GeoFieldSource {
  std::string file;            ///< The GeoJSON file, resolved.
  std::string feature;         ///< GeoJsonField::feature.
  std::string crs;             ///< The coordinates' CRS.
  GeoPoint origin;             ///< The local ENU frame's origin.
  bool origin_given = false;   ///< From the scenario, not the bounding box.
};

/// Reads the field from the GeoJSON file at `path` (as given: messages
/// name it so). Throws InputError for the file's problems (see the file
/// comment), and ArgumentError for the options' own (an unknown CRS, an
/// origin out of range, a feature name or index the file does not have),
/// which the caller locates at its keys; the message starts with the
/// option's name: "crs: ...", "origin: ...", "feature: ...".
GeoJsonField ReadGeoJsonField(const std::string& path, const GeoJsonFieldOptions& options);

}  // namespace furrow
