#include "furrow/io/csv_table.h"

#include <charconv>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string_view>
#include <system_error>
#include <utility>

#include "furrow/core/error.h"
#include "furrow/core/utf8.h"

namespace furrow {
namespace {

/// One cell of a line: its text with surrounding blanks removed and the
/// 1-based character position of its first non-blank character (of the cell
/// start if the cell is blank).
struct Cell {
  std::string text;
  int column = 0;
};

bool IsBlank(char c) { return c == ' ' || c == '\t'; }

/// True if the line is empty or only blanks, or its first non-blank
/// character is '#'.
bool IsSkipped(std::string_view line) {
  for (char c : line) {
    if (IsBlank(c)) continue;
    return c == '#';
  }
  return true;
}

/// Splits on ',' (no quoting) and trims blanks around each cell.
std::vector<Cell> SplitCells(std::string_view line) {
  std::vector<Cell> cells;
  std::size_t start = 0;
  while (true) {
    std::size_t end = line.find(',', start);
    if (end == std::string_view::npos) end = line.size();
    std::size_t b = start;
    while (b < end && IsBlank(line[b])) ++b;
    std::size_t e = end;
    while (e > b && IsBlank(line[e - 1])) --e;
    Cell cell;
    cell.text = std::string(line.substr(b, e - b));
    cell.column = static_cast<int>((b < end ? b : start) + 1);
    cells.push_back(std::move(cell));
    if (end == line.size()) break;
    start = end + 1;
  }
  return cells;
}

std::string Join(const std::vector<std::string>& words,
                 std::string_view separator) {
  std::string s;
  for (std::size_t i = 0; i < words.size(); ++i) {
    if (i > 0) s.append(separator);
    s += words[i];
  }
  return s;
}

[[noreturn]] void Fail(const std::string& path, int line, int column,
                       const std::string& field, const std::string& problem) {
  SourceLocation where;
  where.file = path;
  where.line = line;
  where.column = column;
  throw InputError(std::move(where), field, problem);
}

/// Parses a finite decimal number (optional leading '+' or '-'); returns
/// false with `problem` set otherwise.
bool ParseFinite(const std::string& s, double* value, std::string* problem) {
  const std::string expected = "; expected a finite number";
  std::string_view digits = s;
  if (digits.size() > 1 && digits[0] == '+' && digits[1] != '-' &&
      digits[1] != '+') {
    digits.remove_prefix(1);
  }
  double v = 0.0;
  const char* first = digits.data();
  const char* last = digits.data() + digits.size();
  const auto [ptr, ec] =
      std::from_chars(first, last, v, std::chars_format::general);
  if (digits.empty() || ptr != last ||
      (ec != std::errc() && ec != std::errc::result_out_of_range)) {
    *problem = "value '" + s + "' is not a number" + expected;
    return false;
  }
  if (ec == std::errc::result_out_of_range) {
    // Overflow is an error; underflow rounds to (sub)normal or zero as strtod
    // does.
    const std::string copy(digits);
    v = std::strtod(copy.c_str(), nullptr);
    if (!std::isfinite(v)) {
      *problem = "value '" + s + "' is out of range" + expected;
      return false;
    }
  }
  if (!std::isfinite(v)) {
    *problem = "value '" + s + "' is not finite" + expected;
    return false;
  }
  *value = v;
  return true;
}

}  // namespace

int CsvTable::Column(const std::string& name) const {
  for (std::size_t j = 0; j < columns.size(); ++j) {
    if (columns[j] == name) return static_cast<int>(j);
  }
  return -1;
}

SourceLocation CsvTable::CellLocation(std::size_t row, std::size_t column) const {
  return SourceLocation{path, lines.at(row), cell_columns.at(row).at(column)};
}

CsvTable LoadCsvTable(const std::string& path,
                      const std::vector<std::string>& required,
                      const std::vector<std::string>& optional) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    Fail(path, 0, 0, "", "is a directory; expected a CSV file");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) Fail(path, 0, 0, "", "cannot open file for reading");

  // Allowed columns: t, then required, then optional, without repeats.
  std::vector<std::string> allowed{"t"};
  auto allow = [&allowed](const std::string& name) {
    for (const auto& a : allowed) {
      if (a == name) return;
    }
    allowed.push_back(name);
  };
  for (const auto& r : required) allow(r);
  const std::vector<std::string> required_all = allowed;  // t + required
  for (const auto& o : optional) allow(o);

  CsvTable table;
  table.path = path;
  int header_line = 0;
  std::string previous_t_text;
  int previous_t_line = 0;

  std::string raw;
  int line_no = 0;
  while (std::getline(in, raw)) {
    ++line_no;
    if (!raw.empty() && raw.back() == '\r') raw.pop_back();
    if (const std::size_t bad = FirstInvalidUtf8(raw); bad != std::string::npos) {
      Fail(path, line_no, PositionOfByte(raw, bad).column, "",
           InvalidUtf8Problem(static_cast<unsigned char>(raw[bad])));
    }
    std::string_view line = raw;
    if (line_no == 1 && line.substr(0, 3) == "\xEF\xBB\xBF") {
      line.remove_prefix(3);
    }
    if (IsSkipped(line)) continue;
    const std::vector<Cell> cells = SplitCells(line);

    if (header_line == 0) {
      header_line = line_no;
      for (std::size_t j = 0; j < cells.size(); ++j) {
        const Cell& c = cells[j];
        if (c.text.empty()) {
          Fail(path, line_no, c.column, "",
               "header cell " + std::to_string(j + 1) +
                   " is empty; expected a column name");
        }
        for (std::size_t k = 0; k < j; ++k) {
          if (cells[k].text == c.text) {
            Fail(path, line_no, c.column, c.text,
                 "duplicate column '" + c.text + "' (first at character " +
                     std::to_string(cells[k].column) +
                     "); expected each column once");
          }
        }
      }
      if (cells[0].text != "t") {
        Fail(path, line_no, cells[0].column, cells[0].text,
             "first column is '" + cells[0].text + "'; expected 't' (time, s)");
      }
      for (const Cell& c : cells) {
        bool known = false;
        for (const auto& a : allowed) known = known || a == c.text;
        if (!known) {
          Fail(path, line_no, c.column, c.text,
               "unknown column '" + c.text + "'; expected one of: " +
                   Join(allowed, ", "));
        }
        table.columns.push_back(c.text);
      }
      for (const auto& r : required) {
        if (table.Column(r) < 0) {
          Fail(path, line_no, 1, r,
               "required column '" + r + "' is missing; the header has " +
                   Join(table.columns, ",") + "; required: " +
                   Join(required_all, ","));
        }
      }
      continue;
    }

    const std::size_t n = table.columns.size();
    if (cells.size() != n) {
      const std::string problem =
          "row has " + std::to_string(cells.size()) + " cells; expected " +
          std::to_string(n) + " (" + Join(table.columns, ",") + ")";
      if (cells.size() > n) {
        Fail(path, line_no, cells[n].column, "", problem);
      }
      Fail(path, line_no, static_cast<int>(line.size() + 1),
           table.columns[cells.size()], problem);
    }
    std::vector<double> row(n);
    for (std::size_t j = 0; j < n; ++j) {
      std::string problem;
      if (!ParseFinite(cells[j].text, &row[j], &problem)) {
        Fail(path, line_no, cells[j].column, table.columns[j], problem);
      }
    }
    const std::string& t_text = cells[0].text;
    if (row[0] < 0.0) {
      Fail(path, line_no, cells[0].column, "t",
           "value '" + t_text + "' is negative; expected t >= 0");
    }
    if (!table.rows.empty() && !(row[0] > table.rows.back()[0])) {
      Fail(path, line_no, cells[0].column, "t",
           "value '" + t_text + "' is not greater than the previous t '" +
               previous_t_text + "' (line " + std::to_string(previous_t_line) +
               "); expected strictly increasing times");
    }
    previous_t_text = t_text;
    previous_t_line = line_no;
    table.rows.push_back(std::move(row));
    table.lines.push_back(line_no);
    std::vector<int> at(n);
    for (std::size_t j = 0; j < n; ++j) at[j] = cells[j].column;
    table.cell_columns.push_back(std::move(at));
  }
  if (in.bad()) Fail(path, 0, 0, "", "read error");

  if (header_line == 0) {
    Fail(path, 0, 0, "",
         "file has no header row; expected a header starting with 't'");
  }
  if (table.rows.empty()) {
    Fail(path, header_line, 1, "",
         "no data rows after the header; expected at least one row");
  }
  return table;
}

CsvRecords ParseCsvRecords(std::string_view text) {
  CsvRecords out;
  std::vector<std::string> row;
  std::string cell;
  bool quoted = false, in_quotes = false, any = false;
  int line = 1, row_line = 1;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (in_quotes) {
      if (c == '\n') ++line;
      if (c == '"') {
        if (i + 1 < text.size() && text[i + 1] == '"') {
          cell += '"';
          ++i;
        } else {
          in_quotes = false;
        }
      } else {
        cell += c;
      }
      continue;
    }
    if (c == '"' && cell.empty() && !quoted) {
      in_quotes = quoted = any = true;
    } else if (c == ',') {
      row.push_back(cell);
      cell.clear();
      quoted = false;
      any = true;
    } else if (c == '\n' || c == '\r') {
      if (c == '\r' && i + 1 < text.size() && text[i + 1] == '\n') ++i;
      if (any || !cell.empty()) {
        row.push_back(cell);
        out.rows.push_back(row);
        out.lines.push_back(row_line);
      }
      row.clear();
      cell.clear();
      quoted = any = false;
      out.complete_bytes = i + 1;
      row_line = ++line;
    } else {
      cell += c;
      any = true;
    }
  }
  return out;
}

std::string FormatCsvRecord(const std::vector<std::string>& cells) {
  std::string s;
  for (std::size_t i = 0; i < cells.size(); ++i) {
    if (i > 0) s += ',';
    const std::string& c = cells[i];
    if (c.find_first_of(",\"\r\n") == std::string::npos) {
      s += c;
      continue;
    }
    s += '"';
    for (char ch : c) {
      if (ch == '"') s += '"';
      s += ch;
    }
    s += '"';
  }
  return s + '\n';
}

}  // namespace furrow
