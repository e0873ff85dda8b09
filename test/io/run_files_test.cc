// The files of a run directory beside trace.csv and summary.json, on
// hand-made inputs: trace.csv's optional column groups (every row as wide
// as the header, the estimator's and the feeding sequence's values where
// they belong), route.csv against the route's own geometry (arc points on
// the circle, arc length increasing to the route's length), coverage.json
// against the meter's areas, feeding.csv's success rule and columns.json
// covering every column written.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "../file_text.h"
#include "../temp_dir.h"
#include "furrow/control/coverage.h"
#include "furrow/control/route.h"
#include "furrow/core/angles.h"
#include "furrow/io/outputs.h"

namespace furrow {
namespace {

using furrow_test::Lines;
using furrow_test::ReadFile;
using furrow_test::TempDir;

std::vector<std::string> Cells(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream s(line);
  for (std::string f; std::getline(s, f, ',');) out.push_back(f);
  if (!line.empty() && line.back() == ',') out.emplace_back();
  return out;
}

std::string Join(const std::vector<TraceColumn>& cols) {
  std::string h;
  for (const TraceColumn& c : cols) h += (h.empty() ? "" : ",") + std::string(c.name);
  return h;
}

TraceRow Row(double t) {
  TraceRow r{};
  r.t_s = t;
  r.x_m = 1.0 + t;
  r.y_m = 2.0;
  r.segment = 0;
  return r;
}

MissionReport Report(double t, FeedingPhase phase) {
  MissionReport m;
  m.has_estimate = true;
  m.estimate = Pose2{1.5 + t, 2.25, 0.125};
  m.var_x_m2 = 0.0625;
  m.var_y_m2 = 0.25;
  m.var_yaw_rad2 = 0.001;
  m.cov_xy_m2 = -0.03125;
  m.wheel_radius_m = 0.2;
  m.wheel_radius_sigma_m = 0.004;
  m.radius_passes = 3;
  m.stats.landmark_updates = 5;
  m.stats.wall_updates = 6;
  m.stats.tag_updates = 7;
  m.stats.gnss_updates = 8;
  m.stats.rejected = 9;
  m.has_feeding = true;
  m.feeding_phase = phase;
  m.next_target = 4;
  return m;
}

// Without an estimator or collision checks the trace is the base columns.
TEST(RunFilesTest, ABareRunHasTheBaseColumnsOnly) {
  ScenarioResult r;
  r.trace = {Row(0.0)};
  EXPECT_EQ(Join(TraceColumns(r)), kTraceHeader);
}

// The estimator's and the feeding sequence's columns follow the base ones,
// each row as wide as the header, with the report's values in place.
TEST(RunFilesTest, EstimateAndFeedingColumnsHoldTheReport) {
  ScenarioResult r;
  r.trace = {Row(0.0), Row(0.5)};
  r.mission_trace = {Report(0.0, FeedingPhase::kApproach), Report(0.5, FeedingPhase::kRetracting)};
  const std::vector<TraceColumn> cols = TraceColumns(r);
  const std::string header = Join(cols);
  EXPECT_EQ(header.rfind(std::string(kTraceHeader) +
                             ",est_x,est_y,est_yaw,est_var_x,est_var_y,est_var_yaw,est_cov_xy,"
                             "radius_used,radius_sigma,radius_passes,landmark_updates,wall_updates,"
                             "tag_updates,gnss_updates,rejected,feeding_phase,feeding_target",
                         0),
            0u)
      << header;
  for (const TraceColumn& c : cols) {
    EXPECT_NE(std::string(c.meaning), "") << c.name;
  }

  const TempDir dir;
  const std::string path = (dir.path() / "trace.csv").string();
  WriteTraceCsv(path, r);
  const std::vector<std::string> lines = Lines(ReadFile(path));
  ASSERT_EQ(lines.size(), 3u);
  EXPECT_EQ(lines[0], header);
  const std::vector<std::string> names = Cells(lines[0]);
  for (std::size_t k = 1; k < lines.size(); ++k) {
    const std::vector<std::string> cells = Cells(lines[k]);
    ASSERT_EQ(cells.size(), names.size()) << lines[k];
    auto at = [&](const std::string& name) {
      for (std::size_t i = 0; i < names.size(); ++i) {
        if (names[i] == name) return cells[i];
      }
      ADD_FAILURE() << "no column " << name;
      return std::string();
    };
    EXPECT_EQ(std::stod(at("est_x")), r.mission_trace[k - 1].estimate.x_m);
    EXPECT_EQ(at("est_var_y"), "0.25");
    EXPECT_EQ(at("est_cov_xy"), "-0.03125");
    EXPECT_EQ(at("radius_sigma"), "0.004");
    EXPECT_EQ(at("radius_passes"), "3");
    EXPECT_EQ(at("landmark_updates"), "5");
    EXPECT_EQ(at("rejected"), "9");
    EXPECT_EQ(at("feeding_phase"), k == 1 ? "approach" : "retracting");
    EXPECT_EQ(at("feeding_target"), "4");
  }
}

// A mission trace that does not line up with the trace is not written
// beside it (no misaligned rows).
TEST(RunFilesTest, AMisalignedReportTraceIsLeftOut) {
  ScenarioResult r;
  r.trace = {Row(0.0), Row(0.5)};
  r.mission_trace = {Report(0.0, FeedingPhase::kFeeding)};
  EXPECT_EQ(Join(TraceColumns(r)), kTraceHeader);
}

// route.csv of a line then a quarter circle: the points of the arc are on
// its circle, arc length grows from 0 to the route's length, each point's
// arc length and heading are the route's own there, and the segment column
// names the element.
TEST(RunFilesTest, RouteCsvTracesTheRoutesGeometry) {
  const RouteElement line = RouteElement::Line(Vec2(0, 0), Vec2(10, 0));
  const RouteElement arc = RouteElement::Arc(Vec2(10, 0), Vec2(10, 2), kPi / 2, true);
  const Route route({line, arc});
  const TempDir dir;
  const std::string path = (dir.path() / "route.csv").string();
  WriteRouteCsv(path, route);
  const std::vector<std::string> lines = Lines(ReadFile(path));
  ASSERT_GE(lines.size(), 4u);
  EXPECT_EQ(lines[0], "s_m,x_m,y_m,heading_rad,segment");
  double last_s = -1.0;
  int arc_points = 0;
  for (std::size_t k = 1; k < lines.size(); ++k) {
    const std::vector<std::string> c = Cells(lines[k]);
    ASSERT_EQ(c.size(), 5u) << lines[k];
    const double s = std::stod(c[0]), x = std::stod(c[1]), y = std::stod(c[2]);
    const double heading = std::stod(c[3]);
    const int seg = std::stoi(c[4]);
    EXPECT_GE(s, last_s) << lines[k];
    last_s = s;
    const Vec2 p = route.PointAt(s);
    EXPECT_NEAR(p.x(), x, 1e-9) << lines[k];
    EXPECT_NEAR(p.y(), y, 1e-9) << lines[k];
    EXPECT_NEAR(WrapToPi(heading - route.HeadingAt(s)), 0.0, 1e-9) << lines[k];
    if (seg == 1) {
      ++arc_points;
      EXPECT_NEAR(std::hypot(x - 10.0, y - 2.0), 2.0, 1e-12) << lines[k];
    } else {
      EXPECT_EQ(seg, 0);
      EXPECT_DOUBLE_EQ(y, 0.0);
    }
  }
  EXPECT_DOUBLE_EQ(last_s, route.length_m());
  // 90 degrees at most 2 degrees (and 0.1 m) apart: 46 points or more.
  EXPECT_GE(arc_points, 46);
  const std::vector<std::string> first = Cells(lines[1]);
  EXPECT_EQ(first[0], "0");
  EXPECT_EQ(first[1], "0");
}

// coverage.json's cells, counted, are the meter's areas; a pass down the
// middle of a 4 m x 2 m field with a 1 m swath leaves missed cells on both
// sides and none outside the field inside its bounding box.
TEST(RunFilesTest, CoverageJsonCellsAddUpToTheMetersAreas) {
  const std::vector<Vec2> field = {Vec2(0, 0), Vec2(4, 0), Vec2(4, 2), Vec2(0, 2)};
  CoverageMeter meter(field, 1.0, 0.05);
  for (int i = 0; i <= 40; ++i) meter.Add(0.1 * i, Vec2(0.1 * i, 1.0), 0, true);
  for (int i = 0; i <= 20; ++i) meter.Add(4.0 + 0.1 * i, Vec2(2.0, 0.8 + 0.02 * i), 1, true);
  ScenarioResult r;
  r.has_coverage = true;
  r.coverage = meter.metrics();
  r.coverage_grid = meter.grid();
  const TempDir dir;
  const std::string path = (dir.path() / "coverage.json").string();
  WriteCoverageJson(path, r);
  const nlohmann::json j = nlohmann::json::parse(ReadFile(path));
  const int nx = j["nx"].get<int>(), ny = j["ny"].get<int>();
  EXPECT_EQ(nx, 80);
  EXPECT_EQ(ny, 40);
  EXPECT_EQ(j["cell_m"].get<double>(), 0.05);
  EXPECT_EQ(j["origin_m"], nlohmann::json::parse("[0.0, 0.0]"));
  EXPECT_EQ(j["legend"]["3"], "overlapped");
  ASSERT_EQ(j["rows"].size(), static_cast<std::size_t>(ny));
  double count[4] = {0, 0, 0, 0};
  for (const auto& row : j["rows"]) {
    const std::string text = row.get<std::string>();
    ASSERT_EQ(text.size(), static_cast<std::size_t>(nx));
    for (char c : text) {
      ASSERT_TRUE(c >= '0' && c <= '3') << text;
      ++count[c - '0'];
    }
  }
  const double a = 0.05 * 0.05;
  EXPECT_EQ(count[0], 0);
  EXPECT_GT(count[1], 0);
  EXPECT_GT(count[3], 0);  // where the second pass crossed the first
  EXPECT_NEAR((count[2] + count[3]) * a, r.coverage.worked_area_m2, 1e-9);
  EXPECT_NEAR(count[3] * a, r.coverage.overlapped_area_m2, 1e-9);
  EXPECT_NEAR(count[1] * a, r.coverage.missed_area_m2, 1e-9);
  // Row 0 is the lowest: its cells (centres at y = 0.025) are beyond the
  // swath's half width of the pass at y = 1, away from the crossing pass.
  EXPECT_EQ(j["rows"][0].get<std::string>().substr(0, 10), "1111111111");
  EXPECT_EQ(j["rows"][20].get<std::string>().substr(0, 10), "2222222222");
}

// feeding.csv: one row per portion; success needs |error| within the
// tolerance and 99 % of the portion landed; nothing landed is nan.
TEST(RunFilesTest, FeedingCsvJudgesEachPortion) {
  ScenarioResult r;
  r.has_feeding = true;
  FeedingMetrics& f = r.feeding;
  f.tolerance_m = 0.08;
  f.target_s_m = {0.5, 1.5, 2.5, 3.5};
  f.landed_s_m = {0.52, 1.6, 2.5, std::nan("")};
  f.landing_error_m = {0.02, 0.1, 0.0, std::nan("")};
  f.landed_portion_kg = {0.15, 0.15, 0.1, 0.0};
  f.portion_kg = {0.15, 0.15, 0.15, 0.15};
  f.landing_row = {0, 0, 1, 1};
  const TempDir dir;
  const std::string path = (dir.path() / "feeding.csv").string();
  WriteFeedingCsv(path, r);
  const std::vector<std::string> lines = Lines(ReadFile(path));
  ASSERT_EQ(lines.size(), 5u);
  EXPECT_EQ(lines[0], "portion,row,target_s_m,landed_s_m,error_m,mass_kg,portion_kg,tolerance_m,success");
  EXPECT_EQ(lines[1], "0,0,0.5,0.52,0.02,0.15,0.15,0.08,1");
  EXPECT_EQ(lines[2], "1,0,1.5,1.6,0.1,0.15,0.15,0.08,0");   // too far
  EXPECT_EQ(lines[3], "2,1,2.5,2.5,0,0.1,0.15,0.08,0");      // too little
  EXPECT_EQ(lines[4], "3,1,3.5,nan,nan,0,0.15,0.08,0");       // nothing landed
}

// columns.json names every column of the files it covers, each with a
// unit and a meaning, and only the files the run has.
TEST(RunFilesTest, ColumnsJsonDescribesEveryColumn) {
  ScenarioResult r;
  r.trace = {Row(0.0)};
  r.mission_trace = {Report(0.0, FeedingPhase::kFeeding)};
  const nlohmann::json without_route = nlohmann::json::parse(ColumnsJson(r, false));
  EXPECT_FALSE(without_route.contains("route.csv"));
  EXPECT_FALSE(without_route.contains("feeding.csv"));
  r.has_feeding = true;
  const nlohmann::json j = nlohmann::json::parse(ColumnsJson(r, true));
  for (const char* file : {"trace.csv", "route.csv", "feeding.csv"}) {
    ASSERT_TRUE(j.contains(file)) << file;
  }
  std::vector<std::string> names;
  for (const TraceColumn& c : TraceColumns(r)) names.emplace_back(c.name);
  ASSERT_EQ(j["trace.csv"].size(), names.size());
  for (const std::string& n : names) {
    ASSERT_TRUE(j["trace.csv"].contains(n)) << n;
    EXPECT_TRUE(j["trace.csv"][n]["unit"].is_string()) << n;
    EXPECT_FALSE(j["trace.csv"][n]["meaning"].get<std::string>().empty()) << n;
  }
  EXPECT_EQ(j["trace.csv"]["t"]["unit"], "s");
  EXPECT_EQ(j["trace.csv"]["est_var_yaw"]["unit"], "rad^2");
  EXPECT_EQ(j["route.csv"]["heading_rad"]["unit"], "rad");
}

}  // namespace
}  // namespace furrow
