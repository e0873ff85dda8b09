// Tests of LoadCsvTable, and of ParseCsvRecords and FormatCsvRecord. Each
// test writes its files into its own temporary directory; every error is
// checked for its type (InputError), the file, the 1-based line and
// character column, the field and the problem text.

#include "furrow/io/csv_table.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "furrow/core/error.h"
#include "../input_error_message.h"
#include "../temp_dir.h"

namespace furrow {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

const std::vector<std::string> kRequired = {"speed", "steer"};
const std::vector<std::string> kOptional = {"brake"};

// Checks file, line, column and field of an error and that what() begins
// with "file:line:col: field 'field': " (parts left out when unknown/empty).
void CheckLocated(const InputError& e, const std::string& file, int line,
                  int column, const std::string& field) {
  EXPECT_EQ(e.where().file, file);
  EXPECT_EQ(e.where().line, line);
  EXPECT_EQ(e.where().column, column);
  EXPECT_EQ(e.field(), field);
  // Appended piecewise: "lit" + std::string&& trips a GCC 12 -Wrestrict
  // false positive.
  std::string prefix = file;
  if (line > 0) {
    prefix.append(":").append(std::to_string(line));
    if (column > 0) prefix.append(":").append(std::to_string(column));
  }
  prefix.append(": ");
  if (!field.empty()) prefix.append("field '").append(field).append("': ");
  EXPECT_EQ(std::string(e.what()).substr(0, prefix.size()), prefix)
      << "full message: " << e.what();
}
#define EXPECT_LOCATED(e, file, line, column, field) \
  do {                                               \
    SCOPED_TRACE("EXPECT_LOCATED");                  \
    CheckLocated(e, file, line, column, field);      \
  } while (0)

class CsvTableTest : public ::testing::Test {
 protected:
  // Writes text verbatim (binary) to dir_/name and returns the path.
  std::string Write(const std::string& text,
                    const std::string& name = "cmd.csv") const {
    const fs::path p = dir_ / name;
    std::ofstream f(p, std::ios::binary);
    f << text;
    return p.string();
  }

  // Loads text with the command columns; expects an InputError.
  InputError Error(const std::string& text,
                   const std::vector<std::string>& required = kRequired,
                   const std::vector<std::string>& optional = kOptional) {
    path_ = Write(text);
    return CatchInputError(
        [&] { LoadCsvTable(path_, required, optional); });
  }

  furrow_test::TempDir tmp_;
  fs::path dir_ = tmp_.path();
  std::string path_;  // file written by the last Error() call
};

// ---------------------------------------------------------------------------
// Good files.

TEST_F(CsvTableTest, ReadsCommentsBlankLinesCrlfSpacesAndOptionalColumns) {
  const std::string path = Write(
      "# open-loop command, recorded 2024-05-01\r\n"
      "\r\n"
      "   # indented comment\r\n"
      " t , speed,steer ,brake\r\n"
      "0,0.5,-0.1,0\r\n"
      "\r\n"
      "  0.25 ,  +0.5 , 1e-2 , 1\r\n"
      "# between rows\r\n"
      "\t\r\n"
      "1.5,-2.5E+1,.5,3.\r\n");
  const CsvTable t = LoadCsvTable(path, kRequired, kOptional);
  EXPECT_EQ(t.path, path);
  EXPECT_EQ(t.columns,
            (std::vector<std::string>{"t", "speed", "steer", "brake"}));
  ASSERT_EQ(t.rows.size(), 3u);
  EXPECT_EQ(t.rows[0], (std::vector<double>{0.0, 0.5, -0.1, 0.0}));
  EXPECT_EQ(t.rows[1], (std::vector<double>{0.25, 0.5, 0.01, 1.0}));
  EXPECT_EQ(t.rows[2], (std::vector<double>{1.5, -25.0, 0.5, 3.0}));
  EXPECT_EQ(t.lines, (std::vector<int>{5, 7, 10}));
  EXPECT_EQ(t.Column("t"), 0);
  EXPECT_EQ(t.Column("steer"), 2);
  EXPECT_EQ(t.Column("brake"), 3);
  EXPECT_EQ(t.Column("missing"), -1);
  // Each cell's character position, for the errors its users raise.
  EXPECT_EQ(t.cell_columns[1], (std::vector<int>{3, 11, 18, 25}));
  const SourceLocation at = t.CellLocation(1, 2);
  EXPECT_EQ(at.ToString(), path + ":7:18");
}

TEST_F(CsvTableTest, AnInvalidUtf8ByteIsLocated) {
  const InputError e = Error("t,speed,steer\n0,0.5,0.1 # caf\xE9\n");
  EXPECT_EQ(e.where().line, 2);
  EXPECT_EQ(e.where().column, 16);
  EXPECT_THAT(e.problem(), HasSubstr("invalid UTF-8 byte 0xE9"));
}

TEST_F(CsvTableTest, OptionalColumnsMayBeAbsentAndOrderIsFree) {
  // No trailing newline, LF endings, columns in another order.
  const std::string path = Write("t,steer,speed\n0,1,2\n0.1,3,4");
  const CsvTable t = LoadCsvTable(path, kRequired, kOptional);
  EXPECT_EQ(t.columns, (std::vector<std::string>{"t", "steer", "speed"}));
  EXPECT_EQ(t.Column("brake"), -1);
  EXPECT_EQ(t.Column("speed"), 2);
  ASSERT_EQ(t.rows.size(), 2u);
  EXPECT_EQ(t.rows[1], (std::vector<double>{0.1, 3.0, 4.0}));
  EXPECT_EQ(t.lines, (std::vector<int>{2, 3}));
}

TEST_F(CsvTableTest, TAloneIsAValidTableAndTIsImplicitlyRequired) {
  const CsvTable t = LoadCsvTable(Write("t\n0\n2\n"), {});
  EXPECT_EQ(t.columns, (std::vector<std::string>{"t"}));
  ASSERT_EQ(t.rows.size(), 2u);
  EXPECT_EQ(t.rows[1][0], 2.0);
}

TEST_F(CsvTableTest, SkipsUtf8ByteOrderMark) {
  const CsvTable t =
      LoadCsvTable(Write("\xEF\xBB\xBFt,speed,steer\n0,1,2\n"), kRequired);
  EXPECT_EQ(t.columns[0], "t");
}

TEST_F(CsvTableTest, RoundTripsSeventeenDigitNumbers) {
  const CsvTable t =
      LoadCsvTable(Write("t,speed,steer\n0.10000000000000001,"
                         "0.33333333333333331,-1.2345678901234567e-300\n"),
                   kRequired);
  EXPECT_EQ(t.rows[0][0], 0.1);
  EXPECT_EQ(t.rows[0][1], 1.0 / 3.0);
  EXPECT_EQ(t.rows[0][2], -1.2345678901234567e-300);
}

// ---------------------------------------------------------------------------
// File-level errors.

TEST_F(CsvTableTest, MissingFileNamesThePath) {
  const std::string path = (dir_ / "nope.csv").string();
  const InputError e =
      CatchInputError([&] { LoadCsvTable(path, kRequired); });
  EXPECT_LOCATED(e, path, 0, 0, "");
  EXPECT_THAT(e.problem(), HasSubstr("cannot open"));
}

TEST_F(CsvTableTest, DirectoryIsAnError) {
  const std::string path = dir_.string();
  const InputError e =
      CatchInputError([&] { LoadCsvTable(path, kRequired); });
  EXPECT_LOCATED(e, path, 0, 0, "");
  EXPECT_THAT(e.problem(), HasSubstr("directory"));
}

TEST_F(CsvTableTest, FileWithOnlyCommentsHasNoHeader) {
  const InputError e = Error("# nothing\n\n   \n");
  EXPECT_LOCATED(e, path_, 0, 0, "");
  EXPECT_THAT(e.problem(), HasSubstr("no header row"));
}

TEST_F(CsvTableTest, HeaderWithoutRowsIsAnError) {
  const InputError e = Error("# c\nt,speed,steer\n# no data\n\n");
  EXPECT_LOCATED(e, path_, 2, 1, "");
  EXPECT_EQ(e.problem(),
            "no data rows after the header; expected at least one row");
}

// ---------------------------------------------------------------------------
// Header errors.

TEST_F(CsvTableTest, UnknownColumnIsNamedWithTheAllowedOnes) {
  //             1234567890123
  const InputError e = Error("t,speed, stear,steer\n0,1,2,3\n");
  EXPECT_LOCATED(e, path_, 1, 10, "stear");
  EXPECT_EQ(e.problem(),
            "unknown column 'stear'; expected one of: t, speed, steer, brake");
}

TEST_F(CsvTableTest, DuplicateColumnIsAnError) {
  //                          123456789012345
  const InputError e = Error("t,speed,steer, speed\n0,1,2,3\n");
  EXPECT_LOCATED(e, path_, 1, 16, "speed");
  EXPECT_THAT(e.problem(), HasSubstr("duplicate column 'speed'"));
  EXPECT_THAT(e.problem(), HasSubstr("first at character 3"));
}

TEST_F(CsvTableTest, DuplicateTIsAnError) {
  const InputError e = Error("t,speed,steer,t\n0,1,2,3\n");
  EXPECT_LOCATED(e, path_, 1, 15, "t");
  EXPECT_THAT(e.problem(), HasSubstr("duplicate column 't'"));
}

TEST_F(CsvTableTest, MissingRequiredColumnIsNamed) {
  const InputError e = Error("\n# header next\nt,speed,brake\n0,1,2\n");
  EXPECT_LOCATED(e, path_, 3, 1, "steer");
  EXPECT_EQ(e.problem(),
            "required column 'steer' is missing; the header has "
            "t,speed,brake; required: t,speed,steer");
}

TEST_F(CsvTableTest, FirstColumnMustBeT) {
  const InputError e = Error("  time,speed,steer\n0,1,2\n");
  EXPECT_LOCATED(e, path_, 1, 3, "time");
  EXPECT_THAT(e.problem(), HasSubstr("first column is 'time'; expected 't'"));
}

TEST_F(CsvTableTest, TInAnotherPositionIsAnError) {
  const InputError e = Error("speed,t,steer\n1,0,2\n");
  EXPECT_LOCATED(e, path_, 1, 1, "speed");
  EXPECT_THAT(e.problem(), HasSubstr("expected 't'"));
}

TEST_F(CsvTableTest, EmptyHeaderCellIsAnError) {
  //                          1234567890123
  const InputError e = Error("t,speed,steer,\n0,1,2,3\n");
  EXPECT_LOCATED(e, path_, 1, 15, "");
  EXPECT_EQ(e.problem(), "header cell 4 is empty; expected a column name");
}

// ---------------------------------------------------------------------------
// Files other tools write: pandas' to_csv() (an index column under an empty
// header cell, on Windows CRLF), spreadsheets (a BOM, every cell quoted).

TEST_F(CsvTableTest, ReadsWhatPandasToCsvWritesByDefault) {
  // df = pd.DataFrame({"t": [0.0, 0.1], "speed": [0.5, 0.5], "steer": [0.0, 0.01]})
  // df.to_csv("cmd.csv")
  const CsvTable t = LoadCsvTable(Write(",t,speed,steer\n0,0.0,0.5,0.0\n1,0.1,0.5,0.01\n"),
                                  kRequired, kOptional);
  EXPECT_EQ(t.columns, (std::vector<std::string>{"t", "speed", "steer"}));
  ASSERT_EQ(t.rows.size(), 2u);
  EXPECT_EQ(t.rows[1], (std::vector<double>{0.1, 0.5, 0.01}));
  // Positions stay those of the file: row 2's t is at character 3.
  EXPECT_EQ(t.cell_columns[1][0], 3);
}

TEST_F(CsvTableTest, ReadsASpreadsheetsQuotedCellsCrlfAndBom) {
  const CsvTable t = LoadCsvTable(
      Write("\xEF\xBB\xBF\"t\",\"speed\", \"steer\"\r\n\"0\",\"0.5\",\"-0.1\"\r\n"
            "\"1.5\",\"0.5\",\"0.2\"\r\n"),
      kRequired, kOptional);
  EXPECT_EQ(t.columns, (std::vector<std::string>{"t", "speed", "steer"}));
  ASSERT_EQ(t.rows.size(), 2u);
  EXPECT_EQ(t.rows[0], (std::vector<double>{0.0, 0.5, -0.1}));
  EXPECT_EQ(t.rows[1][0], 1.5);
}

TEST_F(CsvTableTest, AnIndexThatIsNotARowNumberIsNamed) {
  //                                         1234
  const InputError e = Error(",t,speed,steer\n0,0,1,2\nx,1,1,2\n");
  EXPECT_LOCATED(e, path_, 3, 1, "");
  EXPECT_THAT(e.problem(), HasSubstr("index value 'x' is not a row number"));
  EXPECT_THAT(e.problem(), HasSubstr("as pandas' to_csv writes it"));
}

TEST_F(CsvTableTest, AnIndexColumnBeforeAnotherFirstColumnStillNeedsT) {
  const InputError e = Error(",time,speed,steer\n0,0,1,2\n");
  EXPECT_LOCATED(e, path_, 1, 2, "time");
  EXPECT_THAT(e.problem(), HasSubstr("first column is 'time'; expected 't' (time, s) (the "
                                     "empty first header cell"));
}

TEST_F(CsvTableTest, AnUnclosedQuoteIsLocatedAtItsOpening) {
  //                                        1234567
  const InputError e = Error("t,speed,steer\n0,\"1,2\n1,1,2\n");
  EXPECT_LOCATED(e, path_, 2, 3, "");
  EXPECT_THAT(e.problem(), HasSubstr("quoted cell that starts here is not closed"));
}

TEST_F(CsvTableTest, TextAfterAClosingQuoteIsAnError) {
  //                                        123456
  const InputError e = Error("t,speed,steer\n0,\"1\"x,2\n");
  EXPECT_LOCATED(e, path_, 2, 6, "");
  EXPECT_THAT(e.problem(), HasSubstr("text after the closing quote"));
}

TEST_F(CsvTableTest, AQuotedWordIsStillNotANumber) {
  //                                        12345
  const InputError e = Error("t,speed,steer\n0,\"fast\",2\n");
  EXPECT_LOCATED(e, path_, 2, 3, "speed");
  EXPECT_THAT(e.problem(), HasSubstr("value 'fast' is not a number"));
}

TEST_F(CsvTableTest, ABomDoesNotCountInLineOnePositions) {
  // The BOM is three bytes an editor does not show: the empty fourth cell is
  // at character 15, as without it.
  const InputError e = Error("\xEF\xBB\xBFt,speed,steer,\n0,1,2,3\n");
  EXPECT_LOCATED(e, path_, 1, 15, "");
  EXPECT_EQ(e.problem(), "header cell 4 is empty; expected a column name");
}

// ---------------------------------------------------------------------------
// Row errors.

TEST_F(CsvTableTest, NonNumberCellNamesItsColumnAndValue) {
  // Line 7 column 12: the brief's example.
  const InputError e = Error(
      "# 1\n# 2\nt,speed,steer\n0,0,0\n\n# 6\n0.1,  0.25,abc\n");
  EXPECT_LOCATED(e, path_, 7, 12, "steer");
  EXPECT_EQ(std::string(e.what()),
            path_ + ":7:12: field 'steer': value 'abc' is not a number; "
                    "expected a finite number");
}

TEST_F(CsvTableTest, NumberWithTrailingGarbageIsNotANumber) {
  const InputError e = Error("t,speed,steer\n0,1.5m,2\n");
  EXPECT_LOCATED(e, path_, 2, 3, "speed");
  EXPECT_EQ(e.problem(),
            "value '1.5m' is not a number; expected a finite number");
}

TEST_F(CsvTableTest, EmptyCellIsNotANumber) {
  //                                        1234
  const InputError e = Error("t,speed,steer\n0,,2\n");
  EXPECT_LOCATED(e, path_, 2, 3, "speed");
  EXPECT_EQ(e.problem(), "value '' is not a number; expected a finite number");
}

TEST_F(CsvTableTest, BlankCellIsLocatedAtItsStart) {
  //                                        123456
  const InputError e = Error("t,speed,steer\n0,1,   \n");
  EXPECT_LOCATED(e, path_, 2, 5, "steer");
  EXPECT_EQ(e.problem(), "value '' is not a number; expected a finite number");
}

TEST_F(CsvTableTest, InfAndNanAreNotFinite) {
  {
    const InputError e = Error("t,speed,steer\n0,inf,2\n");
    EXPECT_LOCATED(e, path_, 2, 3, "speed");
    EXPECT_EQ(e.problem(),
              "value 'inf' is not finite; expected a finite number");
  }
  {
    const InputError e = Error("t,speed,steer\n0,1,NaN\n");
    EXPECT_LOCATED(e, path_, 2, 5, "steer");
    EXPECT_EQ(e.problem(),
              "value 'NaN' is not finite; expected a finite number");
  }
}

TEST_F(CsvTableTest, OverflowIsOutOfRange) {
  const InputError e = Error("t,speed,steer\n0,1,-1e999\n");
  EXPECT_LOCATED(e, path_, 2, 5, "steer");
  EXPECT_EQ(e.problem(),
            "value '-1e999' is out of range; expected a finite number");
}

TEST_F(CsvTableTest, HexAndDoubleSignAreNotDecimalNumbers) {
  {
    const InputError e = Error("t,speed,steer\n0,0x10,2\n");
    EXPECT_LOCATED(e, path_, 2, 3, "speed");
    EXPECT_THAT(e.problem(), HasSubstr("'0x10' is not a number"));
  }
  {
    const InputError e = Error("t,speed,steer\n0,+-1,2\n");
    EXPECT_LOCATED(e, path_, 2, 3, "speed");
    EXPECT_THAT(e.problem(), HasSubstr("'+-1' is not a number"));
  }
}

TEST_F(CsvTableTest, TooFewCellsNamesTheFirstMissingColumn) {
  //                                                1234
  const InputError e = Error("t,speed,steer\n0,1,2\r\n0.1,1\r\n");
  EXPECT_LOCATED(e, path_, 3, 6, "steer");
  EXPECT_EQ(e.problem(), "row has 2 cells; expected 3 (t,speed,steer)");
}

TEST_F(CsvTableTest, TooManyCellsPointsAtTheFirstExtraCell) {
  //                                        12345678
  const InputError e = Error("t,speed,steer\n0,1,2, 7\n");
  EXPECT_LOCATED(e, path_, 2, 8, "");
  EXPECT_EQ(e.problem(), "row has 4 cells; expected 3 (t,speed,steer)");
}

TEST_F(CsvTableTest, TrailingCommaIsAnExtraCell) {
  const InputError e = Error("t,speed,steer\n0,1,2,\n");
  EXPECT_LOCATED(e, path_, 2, 7, "");
  EXPECT_EQ(e.problem(), "row has 4 cells; expected 3 (t,speed,steer)");
}

TEST_F(CsvTableTest, NegativeTimeIsAnError) {
  const InputError e = Error("t,speed,steer\n -0.1,1,2\n");
  EXPECT_LOCATED(e, path_, 2, 2, "t");
  EXPECT_EQ(e.problem(), "value '-0.1' is negative; expected t >= 0");
}

TEST_F(CsvTableTest, RepeatedTimeIsAnError) {
  const InputError e =
      Error("t,speed,steer\n0,1,2\n0.5,1,2\n# c\n0.50,1,2\n");
  EXPECT_LOCATED(e, path_, 5, 1, "t");
  EXPECT_EQ(e.problem(),
            "value '0.50' is not greater than the previous t '0.5' (line 3); "
            "expected strictly increasing times");
}

TEST_F(CsvTableTest, DecreasingTimeIsAnError) {
  const InputError e = Error("t,speed,steer\n0,1,2\n1,1,2\n  0.9,1,2\n");
  EXPECT_LOCATED(e, path_, 4, 3, "t");
  EXPECT_THAT(e.problem(), HasSubstr("not greater than the previous t '1'"));
}

TEST_F(CsvTableTest, NonNumericTimeIsNotANumber) {
  const InputError e = Error("t,speed,steer\n0,1,2\nt1,1,2\n");
  EXPECT_LOCATED(e, path_, 3, 1, "t");
  EXPECT_EQ(e.problem(), "value 't1' is not a number; expected a finite number");
}

TEST_F(CsvTableTest, CommentMustStartTheLine) {
  // A '#' after data is not a trailing comment: the cell is not a number.
  const InputError e = Error("t,speed,steer\n0,1,2 # go\n");
  EXPECT_LOCATED(e, path_, 2, 5, "steer");
  EXPECT_THAT(e.problem(), HasSubstr("'2 # go' is not a number"));
}

// ---- ParseCsvRecords / FormatCsvRecord ----------------------------------

TEST(CsvRecords, FormattedRecordsParseBackToTheirCells) {
  const std::vector<std::vector<std::string>> rows = {
      {"run_id", "status", "message"},
      {"1", "failed", "a, b"},
      {"2", "ok", "say \"hi\""},
      {"3", "failed", "two\nlines"},
      {"4", "", " blanks kept "},
      {"", "", ""}};
  std::string text;
  for (const auto& r : rows) text += FormatCsvRecord(r);
  EXPECT_EQ(FormatCsvRecord(rows[1]), "1,failed,\"a, b\"\n");
  EXPECT_EQ(FormatCsvRecord(rows[2]), "2,ok,\"say \"\"hi\"\"\"\n");
  const CsvRecords parsed = ParseCsvRecords(text);
  EXPECT_EQ(parsed.rows, rows);
  // Each record's first line; the quoted line break moves the next ones.
  EXPECT_EQ(parsed.lines, (std::vector<int>{1, 2, 3, 4, 6, 7}));
  EXPECT_EQ(parsed.complete_bytes, text.size());
}

TEST(CsvRecords, LineBreaksOfEveryKindEndARecordAndEmptyLinesAreNone) {
  const std::string text = "a,b\r\n\r\nc,d\re,f\n\n";
  const CsvRecords r = ParseCsvRecords(text);
  EXPECT_EQ(r.rows, (std::vector<std::vector<std::string>>{
                        {"a", "b"}, {"c", "d"}, {"e", "f"}}));
  EXPECT_EQ(r.lines, (std::vector<int>{1, 3, 4}));
  EXPECT_EQ(r.complete_bytes, text.size());
}

TEST(CsvRecords, ATornLastRecordIsLeftOutAndMarked) {
  const std::string text = "run_id,x_m\n0,1.5\n1,2";
  const CsvRecords r = ParseCsvRecords(text);
  EXPECT_EQ(r.rows, (std::vector<std::vector<std::string>>{{"run_id", "x_m"}, {"0", "1.5"}}));
  EXPECT_EQ(r.complete_bytes, text.find("1,2"));
  // A line break inside an unclosed quote does not complete the record.
  const CsvRecords q = ParseCsvRecords("a\n\"b\nc");
  EXPECT_EQ(q.rows, (std::vector<std::vector<std::string>>{{"a"}}));
  EXPECT_EQ(q.complete_bytes, 2u);
  EXPECT_TRUE(ParseCsvRecords("").rows.empty());
  EXPECT_EQ(ParseCsvRecords("").complete_bytes, 0u);
}

}  // namespace
}  // namespace furrow
