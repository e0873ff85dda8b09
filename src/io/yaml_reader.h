#pragma once
// Strict YAML reading with located errors (private to furrow_io: yaml-cpp
// stays out of the public headers).
//
// Every mapping is read through a MapReader constructed with the keys it
// allows; any other key is rejected at once (with the nearest allowed key
// as a suggestion), before a missing required key is reported, so that a
// misspelt key is named as such. Numbers are range-checked on read, and a
// quoted scalar is a string, never a number. Errors throw InputError naming file:line:column, the dotted field
// path, the value and what was expected.

#include <yaml-cpp/yaml.h>

#include <optional>
#include <set>
#include <string>
#include <vector>

#include "furrow/core/error.h"

namespace furrow::io {

/// A numeric range for checks: lo/hi bounds, open or closed, or absent.
struct Range {
  std::optional<double> lo;
  std::optional<double> hi;
  bool lo_open = false;
  bool hi_open = false;

  static Range Positive() { return {0.0, std::nullopt, true, false}; }
  static Range NonNegative() { return {0.0, std::nullopt, false, false}; }
  static Range Any() { return {}; }
  static Range Closed(double a, double b) { return {a, b, false, false}; }
  static Range OpenClosed(double a, double b) { return {a, b, true, false}; }
  static Range Open(double a, double b) { return {a, b, true, true}; }

  bool Contains(double v) const;
  /// "> 0", "in [0, 1]", "a finite number", ...
  std::string Describe() const;
};

/// A YAML node with the file it came from and its dotted path.
class Value {
 public:
  Value(YAML::Node node, std::string file, std::string path)
      : node_(std::move(node)), file_(std::move(file)), path_(std::move(path)) {}

  const YAML::Node& node() const { return node_; }
  const std::string& file() const { return file_; }
  const std::string& path() const { return path_; }
  SourceLocation location() const;
  /// Throws InputError at this node with the given problem.
  [[noreturn]] void Fail(const std::string& problem) const;

  double AsDouble(const Range& range = Range::Any()) const;
  long long AsInt(long long lo, long long hi) const;
  bool AsBool() const;
  std::string AsString() const;
  /// One of the allowed words.
  std::string AsEnum(const std::vector<std::string>& allowed) const;
  /// A sequence (throws if not one, or if its length is outside [min, max]).
  std::vector<Value> AsSequence(std::size_t min_len = 0,
                                std::size_t max_len = SIZE_MAX) const;
  bool IsMap() const { return node_.IsMap(); }
  bool IsScalar() const { return node_.IsScalar(); }
  /// A short rendering of the value for messages.
  std::string Render() const;

 private:
  YAML::Node node_;
  std::string file_;
  std::string path_;
};

/// Reads the keys of one mapping, rejecting unknown and duplicate keys.
class MapReader {
 public:
  /// Throws InputError if v is not a mapping, has a duplicate key or a key
  /// not in `allowed`.
  MapReader(const Value& v, std::vector<std::string> allowed);

  /// The value of a required key.
  Value Required(const std::string& key);
  /// The value of an optional key, if present.
  std::optional<Value> Optional(const std::string& key);

  double Double(const std::string& key, const Range& r);
  double Double(const std::string& key, const Range& r, double fallback);
  std::string String(const std::string& key);
  std::string String(const std::string& key, const std::string& fallback);
  bool Bool(const std::string& key, bool fallback);

  const Value& value() const { return v_; }

 private:
  Value Child(const std::string& key, const YAML::Node& n) const;
  void CheckAllowed(const std::string& key) const;
  Value v_;
  std::vector<std::string> allowed_;
};

/// Parses a YAML file; throws InputError naming the file (and the line and
/// column of a syntax error).
Value LoadYamlFile(const std::string& path);

}  // namespace furrow::io
