#include "furrow/io/csv_table.h"

#include <charconv>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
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
  int line = 0;         ///< 1-based line the cell starts on.
  bool quoted = false;  ///< Written between '"'.
};

bool IsBlank(char c) { return c == ' ' || c == '\t'; }

/// One record (row) of CSV text: its cells, the 1-based line it starts
/// on, and one past the last character of the line it ends on.
struct Record {
  std::vector<Cell> cells;
  int line = 0;
  int end_column = 1;
};

/// How Tokenize reads. Both readers of the project use it: LoadCsvTable
/// (trimmed, '#' comments, errors located) and ParseCsvRecords (cells
/// verbatim, never throws).
struct TokenizeOptions {
  bool trim = false;      ///< Drop blanks around cells (quoted ones too).
  bool comments = false;  ///< Skip lines whose first non-blank is '#'.
  bool strict = false;    ///< Record the first quoting error (see Tokens).
  /// Return a last record that no line break ends (a file without a final
  /// newline); else it is torn and left out.
  bool keep_unended = false;
};

struct Tokens {
  std::vector<Record> records;
  std::size_t complete_bytes = 0;  ///< Just after the last ended record.
  /// strict: the first quoting error, where it is, or empty.
  std::string error;
  int error_line = 0, error_column = 0;
};

/// Splits CSV text into records (RFC 4180): cells separated by ','; a
/// record ends at "\n", "\r\n" or "\r" outside quotes; a cell whose first
/// character (after blanks, when trimming) is '"' is quoted: it runs to the
/// next lone '"', may hold ',', '""' (a '"') and line breaks. Empty lines
/// are no record. Text after a closing quote is appended to the cell (an
/// error when strict); an unclosed quote ends the text (an error when
/// strict; else the record is torn).
Tokens Tokenize(std::string_view text, const TokenizeOptions& opt) {
  Tokens out;
  const std::size_t n = text.size();
  std::size_t i = 0;
  int line = 1;
  std::size_t line_start = 0;
  auto col = [&line_start](std::size_t at) { return static_cast<int>(at - line_start + 1); };
  auto fail = [&out, &opt](int l, int c, const std::string& why) {
    if (opt.strict && out.error.empty()) {
      out.error = why;
      out.error_line = l;
      out.error_column = c;
    }
  };
  auto break_at = [&text](std::size_t at) {
    return text[at] == '\n' || text[at] == '\r';
  };
  // Consumes the line break at i; returns false at the end of the text.
  auto consume_break = [&]() {
    if (text[i] == '\r' && i + 1 < n && text[i + 1] == '\n') ++i;
    ++i;
    ++line;
    line_start = i;
  };
  while (i < n) {
    if (opt.comments) {
      std::size_t b = i;
      while (b < n && IsBlank(text[b])) ++b;
      if (b < n && text[b] == '#') {
        while (b < n && !break_at(b)) ++b;
        i = b;
        if (i < n) consume_break();
        out.complete_bytes = i;
        continue;
      }
    }
    if (break_at(i)) {  // an empty line: no record
      consume_break();
      out.complete_bytes = i;
      continue;
    }
    Record rec;
    rec.line = line;
    bool ended = false;
    bool torn = false;
    for (;;) {  // one cell per pass
      Cell cell;
      const std::size_t cell_start = i;
      int cell_line = line;
      std::size_t b = i;
      if (opt.trim) {
        while (b < n && IsBlank(text[b])) ++b;
      }
      if (b < n && text[b] == '"') {
        cell.column = col(b);
        cell.line = line;
        cell.quoted = true;
        i = b + 1;
        bool closed = false;
        while (i < n) {
          const char c = text[i];
          if (c == '"') {
            if (i + 1 < n && text[i + 1] == '"') {
              cell.text += '"';
              i += 2;
              continue;
            }
            ++i;
            closed = true;
            break;
          }
          if (c == '\n' || (c == '\r' && !(i + 1 < n && text[i + 1] == '\n'))) {
            cell.text += c;
            ++i;
            ++line;
            line_start = i;
            continue;
          }
          cell.text += c;
          ++i;
        }
        if (!closed) {
          fail(cell_line, cell.column, "the quoted cell that starts here is not closed; "
                                       "expected a closing '\"'");
          torn = true;
          i = n;
        } else {
          // After the closing quote: blanks (when trimming), then ',' or the
          // end of the record.
          std::size_t a = i;
          if (opt.trim) {
            while (a < n && IsBlank(text[a])) ++a;
          }
          if (a < n && text[a] != ',' && !break_at(a)) {
            fail(line, col(a), "text after the closing quote of a quoted cell; expected ',' "
                               "or the end of the line");
            while (a < n && text[a] != ',' && !break_at(a)) cell.text += text[a++];
          }
          i = a;
        }
      } else {
        std::size_t e = b;
        while (e < n && text[e] != ',' && !break_at(e)) ++e;
        std::size_t te = e;
        if (opt.trim) {
          while (te > b && IsBlank(text[te - 1])) --te;
        }
        cell.text = std::string(text.substr(opt.trim ? b : cell_start,
                                            te - (opt.trim ? b : cell_start)));
        cell.column = col(opt.trim && b < e ? b : cell_start);
        cell.line = line;
        i = e;
      }
      rec.cells.push_back(std::move(cell));
      if (torn) break;
      if (i < n && text[i] == ',') {
        ++i;
        continue;
      }
      rec.end_column = col(i);
      if (i < n) {  // a line break ends the record
        consume_break();
        ended = true;
      }
      break;
    }
    if (ended) out.complete_bytes = i;
    if (ended || (opt.keep_unended && !torn)) out.records.push_back(std::move(rec));
    if (torn) break;
  }
  return out;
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
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) Fail(path, 0, 0, "", "read error");

  // Every line must be UTF-8 (the message names the first bad byte).
  {
    std::size_t at = 0;
    int line_no = 0;
    while (at <= text.size()) {
      const std::size_t nl = text.find('\n', at);
      std::string raw = text.substr(at, nl == std::string::npos ? std::string::npos : nl - at);
      ++line_no;
      if (!raw.empty() && raw.back() == '\r') raw.pop_back();
      if (const std::size_t bad = FirstInvalidUtf8(raw); bad != std::string::npos) {
        Fail(path, line_no, PositionOfByte(raw, bad).column, "",
             InvalidUtf8Problem(static_cast<unsigned char>(raw[bad])));
      }
      if (nl == std::string::npos) break;
      at = nl + 1;
    }
  }
  // A UTF-8 byte-order mark (spreadsheets write one) is not part of the
  // first cell, and positions on line 1 do not count it: an editor does not
  // show it.
  const std::size_t bom = text.rfind("\xEF\xBB\xBF", 0) == 0 ? 3 : 0;
  TokenizeOptions topt;
  topt.trim = true;
  topt.comments = true;
  topt.strict = true;
  topt.keep_unended = true;
  const Tokens tokens = Tokenize(std::string_view(text).substr(bom), topt);
  if (!tokens.error.empty()) {
    Fail(path, tokens.error_line, tokens.error_column, "", tokens.error);
  }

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
  // pandas' to_csv() writes the row index first, under an empty header
  // cell: such a first column is read as an index and dropped.
  bool index_column = false;
  std::string previous_t_text;
  int previous_t_line = 0;

  for (Record rec : tokens.records) {
    const int line_no = rec.line;
    // A line of blanks only.
    if (rec.cells.size() == 1 && rec.cells[0].text.empty() && !rec.cells[0].quoted) continue;
    std::vector<Cell> cells = std::move(rec.cells);

    if (header_line == 0) {
      header_line = line_no;
      if (cells.size() > 1 && cells[0].text.empty()) {
        index_column = true;
        cells.erase(cells.begin());
      }
      for (std::size_t j = 0; j < cells.size(); ++j) {
        const Cell& c = cells[j];
        if (c.text.empty()) {
          Fail(path, line_no, c.column,
               "",
               "header cell " + std::to_string(j + 1 + (index_column ? 1 : 0)) +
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
             "first column is '" + cells[0].text + "'; expected 't' (time, s)" +
                 (index_column ? " (the empty first header cell is read as the row "
                                 "index pandas writes)"
                               : ""));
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

    if (index_column) {
      const Cell& ix = cells[0];
      const bool integer = !ix.text.empty() &&
                           ix.text.find_first_not_of("0123456789") == std::string::npos;
      if (!integer) {
        Fail(path, line_no, ix.column, "",
             "index value '" + ix.text +
                 "' is not a row number; the header's empty first cell makes column 1 the "
                 "row index (as pandas' to_csv writes it): expected an integer >= 0");
      }
      cells.erase(cells.begin());
    }
    const std::size_t n = table.columns.size();
    if (cells.size() != n) {
      const std::string problem =
          "row has " + std::to_string(cells.size()) + " cells; expected " +
          std::to_string(n) + " (" + Join(table.columns, ",") + ")";
      if (cells.size() > n) {
        Fail(path, line_no, cells[n].column, "", problem);
      }
      Fail(path, line_no, rec.end_column, table.columns[cells.size()], problem);
    }
    std::vector<double> row(n);
    for (std::size_t j = 0; j < n; ++j) {
      std::string problem;
      if (!ParseFinite(cells[j].text, &row[j], &problem)) {
        Fail(path, cells[j].line, cells[j].column, table.columns[j], problem);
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
  // Cells verbatim, never an error: what Furrow wrote reads back exactly,
  // and a torn last record (no line break yet) is left out.
  const Tokens tokens = Tokenize(text, TokenizeOptions{});
  CsvRecords out;
  out.complete_bytes = tokens.complete_bytes;
  for (const Record& r : tokens.records) {
    std::vector<std::string> row;
    row.reserve(r.cells.size());
    for (const Cell& c : r.cells) row.push_back(c.text);
    out.rows.push_back(std::move(row));
    out.lines.push_back(r.line);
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
