#include "yaml_reader.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <iterator>
#include <filesystem>
#include <stdexcept>
#include <fstream>
#include <sstream>
#include <vector>
#include <yaml-cpp/eventhandler.h>

#include "furrow/core/utf8.h"

namespace furrow::io {
namespace {

std::string FormatNumber(double v) {
  std::ostringstream os;
  os.precision(10);
  os << v;
  return os.str();
}

std::string Join(const std::vector<std::string>& words) {
  std::string s;
  for (std::size_t i = 0; i < words.size(); ++i) {
    if (i > 0) s += ", ";
    s += words[i];
  }
  return s;
}

}  // namespace

bool Range::Contains(double v) const {
  if (!std::isfinite(v)) return false;
  if (lo && (lo_open ? !(v > *lo) : !(v >= *lo))) return false;
  if (hi && (hi_open ? !(v < *hi) : !(v <= *hi))) return false;
  return true;
}

std::string Range::Describe() const {
  if (!lo && !hi) return "a finite number";
  if (lo && !hi) return (lo_open ? "> " : ">= ") + FormatNumber(*lo);
  if (!lo && hi) return (hi_open ? "< " : "<= ") + FormatNumber(*hi);
  return std::string("in ") + (lo_open ? "(" : "[") + FormatNumber(*lo) +
         ", " + FormatNumber(*hi) + (hi_open ? ")" : "]");
}

std::string OverrideNote::Describe() const {
  std::string s = "override " + path + " = " + yaml;
  if (!origin.empty()) s += " from " + origin;
  return s;
}

const OverrideNote* OverrideSet::Add(OverrideNote note) {
  notes_.push_back(std::move(note));
  return &notes_.back();
}

void OverrideSet::Record(const YAML::Node& n, const OverrideNote* note) {
  nodes_.emplace_back(n, note);
}

const OverrideNote* OverrideSet::Find(const YAML::Node& n) const {
  if (!n.IsDefined()) return nullptr;
  // Latest first: a later override of the same place wins.
  for (auto it = nodes_.rbegin(); it != nodes_.rend(); ++it) {
    if (it->first.is(n)) return it->second;
  }
  return nullptr;
}

std::string OverrideSet::Summary() const {
  std::string s;
  for (const OverrideNote& n : notes_) {
    if (!s.empty()) s += "; ";
    s += n.path + " = " + n.yaml;
    if (!n.origin.empty()) s += " from " + n.origin;
  }
  return s;
}

Value::Value(YAML::Node node, std::string file, std::string path,
             std::shared_ptr<OverrideSet> overrides)
    : node_(std::move(node)),
      file_(std::move(file)),
      path_(std::move(path)),
      overrides_(std::move(overrides)) {
  if (overrides_) note_ = overrides_->Find(node_);
}

Value Value::Child(const YAML::Node& n, std::string path) const {
  Value c(n, file_, std::move(path), overrides_);
  if (c.note_ == nullptr) c.note_ = note_;
  return c;
}

SourceLocation Value::location() const {
  SourceLocation loc;
  loc.file = file_;
  if (note_ != nullptr) return loc;
  const YAML::Mark m = node_.Mark();
  if (m.line >= 0) {
    loc.line = m.line + 1;
    loc.column = m.column + 1;
  }
  return loc;
}

void Value::Fail(const std::string& problem) const {
  if (note_ != nullptr) {
    overrides_->set_blamed();
    throw InputError(location(), path_,
                     problem + " (set by " + note_->Describe() + ")");
  }
  throw InputError(location(), path_, problem);
}

std::string Value::Render() const {
  if (!node_.IsDefined() || node_.IsNull()) return "null";
  if (node_.IsScalar()) return "'" + node_.Scalar() + "'";
  if (node_.IsSequence()) return "a sequence";
  if (node_.IsMap()) return "a mapping";
  return "a value";
}

double Value::AsDouble(const Range& range) const {
  if (!node_.IsScalar()) {
    Fail("value " + Render() + " is not a number; expected " +
         range.Describe());
  }
  const std::string& s = node_.Scalar();
  if (node_.Tag() == "!") {
    Fail("value \"" + s + "\" is a quoted string; expected a number " +
         range.Describe() + " (write it without quotes)");
  }
  double v = 0.0;
  std::size_t used = 0;
  try {
    v = std::stod(s, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != s.size()) {
    Fail("value '" + s + "' is not a number; expected " + range.Describe());
  }
  if (!range.Contains(v)) {
    Fail("value " + s + " is out of range; expected " + range.Describe());
  }
  return v;
}

long long Value::AsInt(long long lo, long long hi) const {
  if (!node_.IsScalar()) {
    Fail("value " + Render() + " is not an integer");
  }
  const std::string& s = node_.Scalar();
  if (node_.Tag() == "!") {
    Fail("value \"" + s + "\" is a quoted string; expected an integer "
         "(write it without quotes)");
  }
  long long v = 0;
  std::size_t used = 0;
  try {
    v = std::stoll(s, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != s.size()) {
    Fail("value '" + s + "' is not an integer; expected an integer in [" +
         std::to_string(lo) + ", " + std::to_string(hi) + "]");
  }
  if (v < lo || v > hi) {
    Fail("value " + s + " is out of range; expected an integer in [" +
         std::to_string(lo) + ", " + std::to_string(hi) + "]");
  }
  return v;
}

bool Value::AsBool() const {
  if (node_.IsScalar()) {
    const std::string& s = node_.Scalar();
    if (s == "true" || s == "True" || s == "yes") return true;
    if (s == "false" || s == "False" || s == "no") return false;
  }
  Fail("value " + Render() + " is not a boolean; expected true or false");
}

std::string Value::AsString() const {
  if (!node_.IsScalar()) {
    Fail("value " + Render() + " is not a string");
  }
  return node_.Scalar();
}

std::string Value::AsEnum(const std::vector<std::string>& allowed) const {
  const std::string s = AsString();
  for (const auto& a : allowed) {
    if (s == a) return s;
  }
  Fail("value '" + s + "' is not one of: " + Join(allowed));
}

std::vector<Value> Value::AsSequence(std::size_t min_len,
                                     std::size_t max_len) const {
  if (!node_.IsSequence()) {
    Fail("value " + Render() + " is not a sequence");
  }
  if (node_.size() < min_len || node_.size() > max_len) {
    std::string want = max_len == SIZE_MAX
                           ? "at least " + std::to_string(min_len)
                           : (min_len == max_len
                                  ? "exactly " + std::to_string(min_len)
                                  : "between " + std::to_string(min_len) +
                                        " and " + std::to_string(max_len));
    Fail("sequence has " + std::to_string(node_.size()) +
         " entries; expected " + want);
  }
  std::vector<Value> out;
  out.reserve(node_.size());
  for (std::size_t i = 0; i < node_.size(); ++i) {
    out.push_back(Child(node_[i], path_ + "[" + std::to_string(i) + "]"));
  }
  return out;
}

namespace {
// Levenshtein distance, for "did you mean" suggestions.
std::size_t EditDistance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> prev(b.size() + 1), cur(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) prev[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    cur[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t sub = prev[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1);
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, sub});
    }
    std::swap(prev, cur);
  }
  return prev[b.size()];
}
}  // namespace

MapReader::MapReader(const Value& v, std::vector<std::string> allowed)
    : v_(v), allowed_(std::move(allowed)) {
  CheckKeys();
}

MapReader::MapReader(const Value& v, AnyKeys) : v_(v), any_keys_(true) {
  CheckKeys();
}

void MapReader::CheckKeys() {
  const Value& v = v_;
  if (!v.node().IsMap()) {
    v.Fail("value " + v.Render() + " is not a mapping of keys to values");
  }
  std::set<std::string> seen;
  for (const auto& kv : v.node()) {
    const Value key = v.Child(kv.first, v.path());
    if (!kv.first.IsScalar()) key.Fail("a key is not a plain word");
    const std::string& k = kv.first.Scalar();
    const std::string path = v.path().empty() ? k : v.path() + "." + k;
    if (!seen.insert(k).second) {
      v.Child(kv.first, path).Fail("duplicate key '" + k + "'");
    }
    if (!any_keys_ &&
        std::find(allowed_.begin(), allowed_.end(), k) == allowed_.end()) {
      std::string best;
      std::size_t best_d = SIZE_MAX;
      for (const auto& a : allowed_) {
        const std::size_t d = EditDistance(k, a);
        if (d < best_d) {
          best_d = d;
          best = a;
        }
      }
      std::string hint;
      if (!best.empty() && best_d <= std::max<std::size_t>(2, k.size() / 3)) {
        hint = "did you mean '" + best + "'? ";
      }
      v.Child(kv.first, path)
          .Fail("unknown key '" + k + "'; " + hint + "allowed keys here: " +
                Join(allowed_));
    }
  }
}

void MapReader::CheckAllowed(const std::string& key) const {
  if (!any_keys_ && std::find(allowed_.begin(), allowed_.end(), key) == allowed_.end()) {
    throw std::logic_error("MapReader: key '" + key +
                           "' read but not declared as allowed");
  }
}

Value MapReader::Child(const std::string& key, const YAML::Node& n) const {
  return v_.Child(n, v_.path().empty() ? key : v_.path() + "." + key);
}

std::optional<Value> MapReader::Optional(const std::string& key) {
  CheckAllowed(key);
  for (const auto& kv : v_.node()) {
    if (kv.first.Scalar() == key) return Child(key, kv.second);
  }
  return std::nullopt;
}

Value MapReader::Required(const std::string& key) {
  auto v = Optional(key);
  if (!v) {
    v_.Fail("missing required key '" + key + "'");
  }
  return *v;
}

double MapReader::Double(const std::string& key, const Range& r) {
  return Required(key).AsDouble(r);
}

double MapReader::Double(const std::string& key, const Range& r,
                         double fallback) {
  auto v = Optional(key);
  return v ? v->AsDouble(r) : fallback;
}

std::string MapReader::String(const std::string& key) {
  return Required(key).AsString();
}

std::string MapReader::String(const std::string& key,
                              const std::string& fallback) {
  auto v = Optional(key);
  return v ? v->AsString() : fallback;
}

bool MapReader::Bool(const std::string& key, bool fallback) {
  auto v = Optional(key);
  return v ? v->AsBool() : fallback;
}

namespace {

// yaml-cpp reads a quoted scalar that is never closed as one running to the
// end of the file, which then shows as some other, misleading error (a
// missing key at 1:1). This finds such a quote: a " or ' that starts a
// scalar (at a line's start or after ':', '-', '[', '{', ',' or '?') and
// has no closing quote before the end of the text. Comments and block
// scalars (| and >) are skipped. Throws InputError at the quote.
void CheckQuotesClosed(const std::string& text, const std::string& path) {
  int line = 1, column = 0;
  char last = '\n';               // last non-blank character on the line
  int block_indent = -1;          // inside a block scalar deeper than this
  bool at_line_start = true;
  int indent = 0;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (c == '\n') {
      ++line;
      column = 0;
      last = '\n';
      at_line_start = true;
      indent = 0;
      continue;
    }
    ++column;
    if (at_line_start) {
      if (c == ' ') {
        ++indent;
        continue;
      }
      at_line_start = false;
      if (block_indent >= 0) {
        if (indent > block_indent) {
          // Block scalar content: skip the rest of the line.
          while (i + 1 < text.size() && text[i + 1] != '\n') ++i;
          continue;
        }
        block_indent = -1;
      }
    }
    if (c == '#' && (last == '\n' || i == 0 || text[i - 1] == ' ' || text[i - 1] == '\t')) {
      while (i + 1 < text.size() && text[i + 1] != '\n') ++i;
      continue;
    }
    if ((c == '|' || c == '>') && (last == ':' || last == '-')) {
      // A block scalar: the lines below, more indented than this one.
      block_indent = indent;
      while (i + 1 < text.size() && text[i + 1] != '\n') ++i;
      continue;
    }
    const bool starts_scalar = last == '\n' || last == ':' || last == '-' ||
                               last == '[' || last == '{' || last == ',' ||
                               last == '?';
    if ((c == '"' || c == '\'') && starts_scalar) {
      const int qline = line, qcolumn = column;
      bool closed = false;
      for (std::size_t j = i + 1; j < text.size(); ++j) {
        const char d = text[j];
        if (d == '\n') {
          ++line;
          column = 0;
        } else {
          ++column;
        }
        if (c == '"' && d == '\\') {
          ++j;
          ++column;
          continue;
        }
        if (d == c) {
          if (c == '\'' && j + 1 < text.size() && text[j + 1] == '\'') {
            ++j;
            ++column;
            continue;
          }
          closed = true;
          i = j;
          break;
        }
      }
      if (!closed) {
        throw InputError(SourceLocation{path, qline, qcolumn}, "",
                         std::string("unterminated quoted string: the ") +
                             (c == '"' ? "double" : "single") +
                             " quote here has no closing quote before the "
                             "end of the file");
      }
      last = 'q';
      continue;
    }
    if (c != ' ' && c != '\t' && c != '\r') last = c;
  }
}

// Where each document of a YAML text starts and where its first node is,
// as yaml-cpp's parser reports them (no nodes are built).
class DocumentMarks : public YAML::EventHandler {
 public:
  struct Document {
    YAML::Mark start;  ///< The document's first token.
    YAML::Mark node;   ///< Its first node (null, scalar, sequence, map...).
    bool has_node = false;
  };
  std::vector<Document> documents;

  void OnDocumentStart(const YAML::Mark& mark) override {
    documents.push_back(Document{mark, mark, false});
  }
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark& mark, YAML::anchor_t) override { Node(mark); }
  void OnAlias(const YAML::Mark& mark, YAML::anchor_t) override { Node(mark); }
  void OnScalar(const YAML::Mark& mark, const std::string&, YAML::anchor_t,
                const std::string&) override {
    Node(mark);
  }
  void OnSequenceStart(const YAML::Mark& mark, const std::string&,
                       YAML::anchor_t, YAML::EmitterStyle::value) override {
    Node(mark);
  }
  void OnSequenceEnd() override {}
  void OnMapStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t,
                  YAML::EmitterStyle::value) override {
    Node(mark);
  }
  void OnMapEnd() override {}

 private:
  void Node(const YAML::Mark& mark) {
    if (!documents.empty() && !documents.back().has_node) {
      documents.back().node = mark;
      documents.back().has_node = true;
    }
  }
};

SourceLocation At(const std::string& path, const YAML::Mark& m) {
  return SourceLocation{path, m.line >= 0 ? m.line + 1 : 0,
                        m.column >= 0 ? m.column + 1 : 0};
}

// Refuses a text of more than one document, reading at most three.
// yaml-cpp's LoadAll cannot be used: on a token that cannot start a node
// outside a flow collection (a ',' at the top level, for one) its parser
// returns without consuming it, so every further call is one more empty
// document at the same place, and LoadAll collects them until memory runs
// out. A document that starts where the previous one started is that
// stuck token: a syntax error there.
void CheckOneDocument(const std::string& text, const std::string& path) {
  std::istringstream in(text);
  YAML::Parser parser(in);
  DocumentMarks marks;
  while (marks.documents.size() < 3 && parser.HandleNextDocument(marks)) {
    const auto& docs = marks.documents;
    if (docs.size() >= 2 && docs[docs.size() - 1].start.pos ==
                                docs[docs.size() - 2].start.pos) {
      const YAML::Mark m = docs.back().start;
      const std::size_t pos = m.pos >= 0 ? static_cast<std::size_t>(m.pos) : 0;
      const std::string token =
          pos < text.size() ? std::string(1, text[pos]) : std::string();
      throw InputError(At(path, m), "",
                       "YAML syntax error: unexpected '" + token +
                           "' (not inside a [...] sequence or {...} mapping)");
    }
  }
  if (marks.documents.size() > 1) {
    const auto& second = marks.documents[1];
    throw InputError(At(path, second.has_node ? second.node : second.start), "",
                     "a second YAML document (after '---'); expected one "
                     "document per file");
  }
}

}  // namespace

Value LoadYamlFile(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    throw InputError(SourceLocation{path, 0, 0}, "",
                     "is a directory; expected a YAML file");
  }
  std::ifstream in(path);
  if (!in) {
    throw InputError(SourceLocation{path, 0, 0}, "",
                     "cannot open the file for reading");
  }
  std::stringstream buf;
  buf << in.rdbuf();
  std::string text = buf.str();
  RequireUtf8(text, path);
  // A UTF-8 byte-order mark (Windows editors write one) is not content,
  // and the columns of line 1 are counted as an editor shows them.
  if (text.compare(0, 3, "\xEF\xBB\xBF") == 0) text.erase(0, 3);
  try {
    CheckOneDocument(text, path);
    CheckQuotesClosed(text, path);
    YAML::Node root = YAML::Load(text);
    if (!root.IsDefined() || root.IsNull()) {
      throw InputError(SourceLocation{path, 0, 0}, "",
                       "the file is empty; expected a YAML mapping");
    }
    return Value(root, path, "");
  } catch (const YAML::Exception& e) {
    SourceLocation loc{path, e.mark.line >= 0 ? e.mark.line + 1 : 0,
                       e.mark.column >= 0 ? e.mark.column + 1 : 0};
    throw InputError(loc, "", "YAML syntax error: " + e.msg);
  }
}

namespace {

// An error in an override itself (its path or its text), at `file` (with
// the line of `at`, a node of the file the path runs into, if known).
[[noreturn]] void OverrideFail(const Value& root, const YAML::Node* at,
                               const OverrideNote& note,
                               const std::string& problem) {
  SourceLocation loc{root.file(), 0, 0};
  if (at != nullptr && root.overrides() && root.overrides()->Find(*at) == nullptr) {
    const YAML::Mark m = at->Mark();
    if (m.line >= 0) {
      loc.line = m.line + 1;
      loc.column = m.column + 1;
    }
  }
  if (root.overrides()) root.overrides()->set_blamed();
  std::string s = "cannot apply override";
  if (!note.origin.empty()) s += " from " + note.origin;
  throw InputError(loc, note.path, s + " (value '" + note.yaml + "'): " + problem);
}

std::string Shown(const YAML::Node& n) {
  if (n.IsScalar()) return "'" + n.Scalar() + "'";
  if (n.IsSequence()) return "a sequence";
  if (n.IsMap()) return "a mapping";
  return "null";
}

bool ParseIndex(const std::string& s, std::size_t* out) {
  if (s.empty() || s.size() > 9) return false;
  for (char c : s) {
    if (c < '0' || c > '9') return false;
  }
  *out = static_cast<std::size_t>(std::stoul(s));
  return true;
}

}  // namespace

std::vector<std::string> SplitOverridePath(const Value& where,
                                           const OverrideNote& note) {
  if (note.path.empty()) {
    OverrideFail(where, nullptr, note,
                 "the path is empty; expected dotted keys from the scenario "
                 "root, e.g. controller.cruise_speed_mps");
  }
  std::vector<std::string> keys;
  std::size_t start = 0;
  while (true) {
    const std::size_t dot = note.path.find('.', start);
    const std::string key = note.path.substr(
        start, dot == std::string::npos ? std::string::npos : dot - start);
    if (key.empty()) {
      OverrideFail(where, nullptr, note,
                   "the path has an empty key (at character " +
                       std::to_string(start + 1) +
                       "); expected dotted keys such as a.b.0.c");
    }
    keys.push_back(key);
    if (dot == std::string::npos) break;
    start = dot + 1;
  }
  return keys;
}

void ApplyOverride(const Value& root, const std::vector<std::string>& keys,
                   std::size_t skip, const OverrideNote* note) {
  OverrideSet* set = root.overrides().get();
  if (set == nullptr) {
    throw std::logic_error("ApplyOverride: the root carries no OverrideSet");
  }
  const bool blank = std::all_of(note->yaml.begin(), note->yaml.end(), [](char c) {
    return std::isspace(static_cast<unsigned char>(c)) != 0;
  });
  if (blank) {
    OverrideFail(root, nullptr, *note,
                 "the YAML text is empty; expected a value (write null to "
                 "remove the key)");
  }
  YAML::Node value;
  try {
    value = YAML::Load(note->yaml);
  } catch (const YAML::Exception& e) {
    OverrideFail(root, nullptr, *note, "the YAML text is not valid YAML: " + e.msg);
  }
  const bool remove = value.IsNull();

  YAML::Node cur = root.node();
  std::string walked;
  for (std::size_t i = 0; i < skip && i < keys.size(); ++i) {
    walked += (walked.empty() ? "" : ".") + keys[i];
  }
  auto name = [&]() { return walked.empty() ? std::string("the root") : "'" + walked + "'"; };
  for (std::size_t i = skip; i < keys.size(); ++i) {
    const std::string& key = keys[i];
    const bool last = i + 1 == keys.size();
    if (cur.IsSequence()) {
      std::size_t idx = 0;
      const std::string indices =
          cur.size() == 0 ? std::string("it is empty")
                          : "indices 0 to " + std::to_string(cur.size() - 1);
      if (!ParseIndex(key, &idx)) {
        OverrideFail(root, &cur, *note,
                     name() + " is a sequence; key '" + key +
                         "' is not an index (" + indices + ")");
      }
      if (idx >= cur.size()) {
        OverrideFail(root, &cur, *note,
                     "index " + key + " is out of range: " + name() +
                         " has " + std::to_string(cur.size()) + " entries (" +
                         indices + ")");
      }
      auto it = cur.begin();
      std::advance(it, static_cast<std::ptrdiff_t>(idx));
      YAML::Node child = *it;
      if (last) {
        if (remove) {
          OverrideFail(root, &cur, *note,
                       "null removes a mapping key, but " + name() +
                           " is a sequence; an entry cannot be removed");
        }
        child = value;  // replaces the entry in place (the sequence's node)
        set->Record(value, note);
        return;
      }
      cur.reset(child);
    } else if (cur.IsMap() || cur.IsNull()) {
      YAML::Node found_key, found;
      bool has = false;
      if (cur.IsMap()) {
        for (auto kv : cur) {
          if (kv.first.IsScalar() && kv.first.Scalar() == key) {
            found_key.reset(kv.first);
            found.reset(kv.second);
            has = true;
            break;
          }
        }
      }
      if (has) {
        if (last) {
          if (remove) {
            cur.remove(found_key);
          } else {
            found = value;  // replaces the value in place (the map's node)
            set->Record(value, note);
          }
          return;
        }
        cur.reset(found);
      } else {
        if (remove) return;  // nothing to remove
        const bool was_null = cur.IsNull();
        YAML::Node k(key);
        YAML::Node child = last ? value : YAML::Node(YAML::NodeType::Map);
        cur.force_insert(k, child);
        set->Record(k, note);
        set->Record(child, note);
        if (was_null) set->Record(cur, note);
        if (last) return;
        cur.reset(child);
      }
    } else {
      OverrideFail(root, &cur, *note,
                   name() + " is " + Shown(cur) + ", not a mapping or a sequence, "
                   "so it has no key '" + key + "'");
    }
    walked += (walked.empty() ? "" : ".") + key;
  }
}

}  // namespace furrow::io
