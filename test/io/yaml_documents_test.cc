// What a scenario file may hold as YAML: one document, and quoted strings
// that are closed. yaml-cpp would read a second document's absence of
// content as nothing and an unclosed quote as a string running to the end
// of the file, both then reported as some other, misleading error; these
// are located at the second document and at the quote.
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

// lego_tractor.yaml with its vehicle path made absolute and `edit` applied.
std::string Lego(const furrow_test::TempDir& dir, const std::string& from,
                 const std::string& to) {
  std::string text = furrow_test::ReadFile(std::string(FURROW_SOURCE_DIR) +
                                           "/config/scenarios/lego_tractor.yaml");
  text = std::regex_replace(text, std::regex("\\.\\./vehicles/"),
                            std::string(FURROW_SOURCE_DIR) + "/config/vehicles/");
  const std::string before = text;
  text = std::regex_replace(text, std::regex(from), to);
  EXPECT_NE(text, before) << from;
  return dir.Write("scenario.yaml", text);
}

TEST(YamlDocumentsTest, AnUnclosedDoubleQuoteIsReportedAtTheQuote) {
  furrow_test::TempDir dir;
  const std::string p = Lego(dir, "name: lego_tractor", "name: \"lego_tractor");
  const InputError e = CatchInputError([&] { LoadScenario(p); });
  EXPECT_EQ(e.where().file, p);
  EXPECT_EQ(e.where().line, 5);
  EXPECT_EQ(e.where().column, 7);
  EXPECT_NE(std::string(e.what()).find("unterminated quoted string"), std::string::npos)
      << e.what();
}

TEST(YamlDocumentsTest, AnUnclosedSingleQuoteIsReportedAtTheQuote) {
  furrow_test::TempDir dir;
  const std::string p = Lego(dir, "  type: heading_error", "  type: 'heading_error");
  const InputError e = CatchInputError([&] { LoadScenario(p); });
  EXPECT_EQ(e.where().line, 18);
  EXPECT_EQ(e.where().column, 9);
  EXPECT_NE(std::string(e.what()).find("single quote"), std::string::npos) << e.what();
}

TEST(YamlDocumentsTest, ASecondDocumentIsRefused) {
  furrow_test::TempDir dir;
  const std::string p = Lego(dir, "(# Indoor GPS)", "---\nname: other\n$1");
  const InputError e = CatchInputError([&] { LoadScenario(p); });
  EXPECT_EQ(e.where().file, p);
  EXPECT_EQ(e.where().line, 11);
  EXPECT_NE(std::string(e.what()).find("second YAML document"), std::string::npos)
      << e.what();
}

// A ',' outside a flow collection stops yaml-cpp's parser without being
// consumed: LoadAll would count empty documents there until memory ran out
// (found by fuzz/scenario_loader_fuzz). It is a syntax error at the comma.
TEST(YamlDocumentsTest, AStrayCommaIsASyntaxErrorAtTheComma) {
  furrow_test::TempDir dir;
  const std::string p = dir.Write("comma.yaml", ",\n");
  const InputError e = CatchInputError([&] { LoadScenario(p); });
  EXPECT_EQ(e.where().file, p);
  EXPECT_EQ(e.where().line, 1);
  EXPECT_EQ(e.where().column, 1);
  EXPECT_NE(std::string(e.what()).find("YAML syntax error: unexpected ','"),
            std::string::npos)
      << e.what();
  // The fuzzer's case: a top-level node, then a comma less indented.
  const std::string q = dir.Write("after.yaml", "    - [-0.36, 0.72]\n   , 1.68]\n");
  const InputError f = CatchInputError([&] { LoadScenario(q); });
  EXPECT_EQ(f.where().line, 2);
  EXPECT_EQ(f.where().column, 4);
  EXPECT_NE(std::string(f.what()).find("unexpected ','"), std::string::npos)
      << f.what();
}

TEST(YamlDocumentsTest, ClosedQuotesBlockScalarsApostrophesAndCommentsAreFine) {
  furrow_test::TempDir dir;
  const std::string p = Lego(
      dir, "description: .*",
      "description: |\n  the robot's \"first\n  run # not a comment\n"
      "# a comment with an unclosed \" quote\n"
      "# and ' another\n");
  EXPECT_NO_THROW(LoadScenario(p));
  const std::string q = Lego(dir, "name: lego_tractor",
                             "name: \"lego \\\"tractor\\\" \\\\\"  # \"x");
  EXPECT_EQ(LoadScenario(q).scenario.name, "lego \"tractor\" \\");
  const std::string r = Lego(dir, "name: lego_tractor", "name: 'lego ''tractor'''");
  EXPECT_EQ(LoadScenario(r).scenario.name, "lego 'tractor'");
  const std::string m = Lego(dir, "name: lego_tractor", "name: \"lego\n  tractor\"");
  EXPECT_EQ(LoadScenario(m).scenario.name, "lego tractor");
}

// A byte-order mark (Windows editors write one) is not content: the file
// loads, and an error on its first line is at the column an editor shows.
TEST(YamlDocumentsTest, AByteOrderMarkIsNotContent) {
  furrow_test::TempDir dir;
  const std::string text = furrow_test::ReadFile(Lego(dir, "name: lego_tractor", "name: lego"));
  const std::string p = dir.Write("bom.yaml", "\xEF\xBB\xBF" + text);
  EXPECT_EQ(LoadScenario(p).scenario.name, "lego");
  const std::string q = dir.Write("bom_bad.yaml", "\xEF\xBB\xBFnames: x\n" + text);
  const InputError e = CatchInputError([&] { LoadScenario(q); });
  EXPECT_EQ(e.where().line, 1);
  EXPECT_EQ(e.where().column, 1);
  EXPECT_NE(std::string(e.what()).find("unknown key 'names'"), std::string::npos) << e.what();
}

}  // namespace
}  // namespace furrow
