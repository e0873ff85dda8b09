#pragma once
/// @file
/// CSV files: numeric tables with a header row, for open-loop playback
/// (command series) and model validation (recorded paths), where every
/// problem in the file throws InputError located at the offending cell; and
/// text records with RFC 4180 quoting, for files Furrow writes and reads
/// back (a study's runs.csv and paths.csv journal).

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include "furrow/core/error.h"

namespace furrow {

/// A numeric CSV table with a header row. Invariants after LoadCsvTable:
/// columns[0] == "t"; rows.size() == lines.size() >= 1; every row has
/// columns.size() finite values; rows[i][0] >= 0 and strictly increasing;
/// cell_columns has the shape of rows.
struct CsvTable {
  std::string path;                       ///< Path as given to LoadCsvTable.
  std::vector<std::string> columns;       ///< Column names, in file order.
  std::vector<std::vector<double>> rows;  ///< rows[i][j] = value of columns[j].
  std::vector<int> lines;                 ///< 1-based file line of each row.
  /// 1-based character position of each cell (as in the messages of
  /// LoadCsvTable): cell_columns[i][j] for rows[i][j].
  std::vector<std::vector<int>> cell_columns;

  /// Index of the column called `name` in `columns`, or -1 if absent.
  int Column(const std::string& name) const;
  /// Where rows[row][column] is in the file: path, line, character.
  SourceLocation CellLocation(std::size_t row, std::size_t column) const;
};

/// Reads a numeric CSV file.
///
/// Format (the same tokenizer as ParseCsvRecords, trimming blanks):
/// - Records end at '\n', "\r\n" or '\r' outside quotes; a UTF-8
///   byte-order mark at the start of the file is dropped (line 1's
///   positions do not count it).
/// - Blank lines (empty or only spaces/tabs) and comment lines (first
///   non-blank character '#') are skipped anywhere in the file.
/// - Cells are separated by ','; spaces and tabs around every cell are
///   ignored. A cell may be quoted (RFC 4180: '"' ... '"', with '""' for a
///   quote, ',' and line breaks allowed inside).
/// - The first other record is the header: column names. An empty first
///   header cell (pandas' to_csv() writes the row index so) makes column 1
///   an index: dropped, each of its cells an integer >= 0.
/// - Every following record is a data row with one cell per column, each a
///   finite decimal number (optional sign, digits, '.', exponent; no hex,
///   inf or nan).
///
/// Checks, each throwing InputError:
/// - the file can be opened and has a header (location: the file only);
/// - every quote is closed and followed by ',' or the end of the record
///   (location: the opening quote, or the text after the closing one);
/// - an index column holds integers (location: the cell);
/// - header names are non-empty and not repeated (field: the name);
/// - the first column is `t` (`t` is always required, listed or not);
/// - every column is in `required` or `optional` (or is `t`): the message
///   names the column and lists the allowed ones;
/// - every `required` column is present (location: the header line,
///   column 1);
/// - every row has as many cells as the header: "row has 2 cells; expected
///   3 (t,speed,steer)" (location: the first extra cell, or one past the end
///   of the line when cells are missing; field: the first missing column, or
///   none when there are extra cells);
/// - every cell is a finite number (field: its column, with the value and
///   "expected a finite number");
/// - t >= 0 and strictly increasing from row to row;
/// - there is at least one data row (location: the header line, column 1).
///
/// Locations are "file:line:col" with 1-based line and 1-based character
/// position of the first non-blank character of the offending cell (of the
/// cell start if the cell is blank), e.g.
/// "cmd.csv:7:12: field 'steer': value 'abc' is not a number; expected a
/// finite number".
///
/// @param path      file to read; kept verbatim in messages and in the result
/// @param required  columns that must be present (besides `t`)
/// @param optional  columns that may be present
CsvTable LoadCsvTable(const std::string& path,
                      const std::vector<std::string>& required,
                      const std::vector<std::string>& optional = {});

/// CSV text split into records of text cells (see ParseCsvRecords).
struct CsvRecords {
  std::vector<std::vector<std::string>> rows;  ///< Cells of each record.
  std::vector<int> lines;  ///< 1-based line on which each record starts.
  /// Byte offset just after the last complete record (one ended by a line
  /// break outside quotes); text.size() when the text ends with one.
  std::size_t complete_bytes = 0;
};

/// Splits CSV text into records, as written by FormatCsvRecord.
///
/// Format (RFC 4180): cells are separated by ','; a record ends at "\n",
/// "\r\n" or "\r" outside quotes. A cell that starts with '"' is quoted:
/// it runs to the next lone '"', may hold ',', '"' (written "") and line
/// breaks, and text after its closing quote is appended to it. Blanks are
/// kept. Empty lines are no record. A last record without a line break
/// (a file torn while it was written) is not returned: complete_bytes is
/// where it starts. Never throws: every text is some records.
CsvRecords ParseCsvRecords(std::string_view text);

/// One CSV record: the cells joined by ',', each quoted (with '"' doubled)
/// when it holds ',', '"', '\r' or '\n', ended by '\n'.
/// ParseCsvRecords(FormatCsvRecord(cells)).rows == {cells} unless `cells`
/// is a single empty cell (an empty line, which is no record).
std::string FormatCsvRecord(const std::vector<std::string>& cells);

}  // namespace furrow
