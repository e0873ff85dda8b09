// The files a scenario names (a playback's commands, a recorded path): one
// that cannot be opened is an error at the scenario's key, and a value the
// clock cannot hold is an error at its row and column.
#include <gtest/gtest.h>

#include <regex>
#include <string>

#include "furrow/core/error.h"
#include "furrow/io/scenario_loader.h"
#include "../file_text.h"
#include "../input_error_message.h"
#include "../temp_dir.h"

namespace furrow {
namespace {

// lego_open_loop.yaml in `dir`, its vehicle and data paths absolute, with
// `from` replaced by `to`.
std::string OpenLoop(const furrow_test::TempDir& dir, const std::string& from,
                     const std::string& to) {
  const std::string src = FURROW_SOURCE_DIR;
  std::string text = furrow_test::ReadFile(src + "/config/scenarios/lego_open_loop.yaml");
  text = std::regex_replace(text, std::regex("\\.\\./vehicles/"), src + "/config/vehicles/");
  text = std::regex_replace(text, std::regex(": data/"), ": " + src + "/config/scenarios/data/");
  const std::string before = text;
  text = std::regex_replace(text, std::regex(from), to);
  EXPECT_NE(text, before) << from;
  return dir.Write("scenario.yaml", text);
}

TEST(ScenarioFilesTest, AMissingCommandFileIsAnErrorAtTheCommandsKey) {
  furrow_test::TempDir dir;
  const std::string p = OpenLoop(dir, "commands: .*", "commands: nothere.csv");
  const InputError e = CatchInputError([&] { LoadScenario(p); });
  EXPECT_EQ(e.where().file, p);
  EXPECT_EQ(e.where().line, 12);
  EXPECT_EQ(e.field(), "controller.commands");
  EXPECT_NE(std::string(e.what()).find("nothere.csv"), std::string::npos) << e.what();
}

TEST(ScenarioFilesTest, ADirectoryAsTheRecordedPathIsAnErrorAtItsKey) {
  furrow_test::TempDir dir;
  const std::string p = OpenLoop(dir, "recorded_path: .*",
                                 "recorded_path: " + dir.path().string());
  const InputError e = CatchInputError([&] { LoadScenario(p); });
  EXPECT_EQ(e.where().file, p);
  EXPECT_GT(e.where().line, 0);
  EXPECT_EQ(e.field(), "validation.recorded_path");
  EXPECT_NE(std::string(e.what()).find("directory"), std::string::npos) << e.what();
}

TEST(ScenarioFilesTest, ACommandTimeBeyondTheClockIsAnErrorAtItsRow) {
  furrow_test::TempDir dir;
  const std::string csv = dir.Write("big.csv", "t,speed\n0,0.1\n1e10,0.2\n");
  const std::string p = OpenLoop(dir, "commands: .*", "commands: " + csv);
  const InputError e = CatchInputError([&] { LoadScenario(p); });
  EXPECT_EQ(e.where().file, csv);
  EXPECT_EQ(e.where().line, 3);
  EXPECT_EQ(e.where().column, 1);
  EXPECT_EQ(e.field(), "t");
  EXPECT_NE(std::string(e.what()).find("9.2e9"), std::string::npos) << e.what();
}

TEST(ScenarioFilesTest, ACageRowOfTooManyTagsIsAnErrorAtTheSpacing) {
  // 20 cages of 1 m with a tag every 0.1 um would be 2e8 tags (gigabytes of
  // root functions): refused before anything is allocated.
  furrow_test::TempDir dir;
  const std::string src = FURROW_SOURCE_DIR;
  std::string text = furrow_test::ReadFile(src + "/config/scenarios/mink_feeding.yaml");
  text = std::regex_replace(text, std::regex("\\.\\./vehicles/"), src + "/config/vehicles/");
  text = std::regex_replace(text, std::regex("tag_spacing_m: [0-9.]+"), "tag_spacing_m: 1e-7");
  const std::string p = dir.Write("scenario.yaml", text);
  const InputError e = CatchInputError([&] { LoadScenario(p); });
  EXPECT_EQ(e.where().file, p);
  EXPECT_GT(e.where().line, 0);
  EXPECT_EQ(e.field(), "world.cage_row.tag_spacing_m");
  EXPECT_NE(std::string(e.what()).find("expected at most 10000"), std::string::npos)
      << e.what();
}

// asubot_route.yaml with `from` replaced by `to`.
std::string AsubotRoute(const furrow_test::TempDir& dir, const std::string& from,
                        const std::string& to) {
  const std::string src = FURROW_SOURCE_DIR;
  std::string text = furrow_test::ReadFile(src + "/config/scenarios/asubot_route.yaml");
  text = std::regex_replace(text, std::regex("\\.\\./vehicles/"), src + "/config/vehicles/");
  const std::string before = text;
  text = std::regex_replace(text, std::regex(from), to);
  EXPECT_NE(text, before) << from;
  return dir.Write("scenario.yaml", text);
}

TEST(ScenarioFilesTest, RouteElementsThatCannotBeFollowedAreLocated) {
  furrow_test::TempDir dir;
  // A line too short to move in double precision.
  InputError e = CatchInputError(
      [&] { LoadScenario(AsubotRoute(dir, "line_m: 30.0", "line_m: 1e-300")); });
  EXPECT_GT(e.where().line, 0);
  EXPECT_EQ(e.field(), "route.elements[0]");
  EXPECT_NE(std::string(e.what()).find("zero length"), std::string::npos) << e.what();
  // An arc of astronomical radius.
  e = CatchInputError(
      [&] { LoadScenario(AsubotRoute(dir, "radius_m: 8.0", "radius_m: 1e300")); });
  EXPECT_GT(e.where().line, 0);
  EXPECT_EQ(e.field(), "route.elements[1].arc.radius_m");
  // A full circle is a route element (it ends where it starts).
  EXPECT_NO_THROW(LoadScenario(AsubotRoute(dir, "sweep_deg: 180", "sweep_deg: 360")));
}

}  // namespace
}  // namespace furrow
