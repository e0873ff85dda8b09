#include "yaml_reader.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <stdexcept>
#include <fstream>
#include <sstream>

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

SourceLocation Value::location() const {
  SourceLocation loc;
  loc.file = file_;
  const YAML::Mark m = node_.Mark();
  if (m.line >= 0) {
    loc.line = m.line + 1;
    loc.column = m.column + 1;
  }
  return loc;
}

void Value::Fail(const std::string& problem) const {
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
    out.emplace_back(node_[i], file_, path_ + "[" + std::to_string(i) + "]");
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
  if (!v.node().IsMap()) {
    v.Fail("value " + v.Render() + " is not a mapping of keys to values");
  }
  std::set<std::string> seen;
  for (const auto& kv : v.node()) {
    Value key(kv.first, v.file(), v.path());
    if (!kv.first.IsScalar()) key.Fail("a key is not a plain word");
    const std::string& k = kv.first.Scalar();
    const std::string path = v.path().empty() ? k : v.path() + "." + k;
    if (!seen.insert(k).second) {
      Value(kv.first, v.file(), path).Fail("duplicate key '" + k + "'");
    }
    if (std::find(allowed_.begin(), allowed_.end(), k) == allowed_.end()) {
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
      Value(kv.first, v.file(), path)
          .Fail("unknown key '" + k + "'; " + hint + "allowed keys here: " +
                Join(allowed_));
    }
  }
}

void MapReader::CheckAllowed(const std::string& key) const {
  if (std::find(allowed_.begin(), allowed_.end(), key) == allowed_.end()) {
    throw std::logic_error("MapReader: key '" + key +
                           "' read but not declared as allowed");
  }
}

Value MapReader::Child(const std::string& key, const YAML::Node& n) const {
  return Value(n, v_.file(), v_.path().empty() ? key : v_.path() + "." + key);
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
  try {
    YAML::Node root = YAML::Load(buf.str());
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

}  // namespace furrow::io
