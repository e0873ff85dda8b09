#pragma once
// Strict YAML reading with located errors (private to furrow_config and the
// libraries above it, furrow_io: yaml-cpp stays out of the public headers).
//
// Every mapping is read through a MapReader constructed with the keys it
// allows; any other key is rejected at once (with the nearest allowed key
// as a suggestion), before a missing required key is reported, so that a
// misspelt key is named as such. Numbers are range-checked on read, and a
// quoted scalar is a string, never a number. Errors throw InputError naming file:line:column, the dotted field
// path, the value and what was expected.
//
// Overrides (ApplyOverride) replace nodes of a parsed tree before it is
// read. The nodes they put into the tree are recorded in the load's
// OverrideSet, which every Value of that tree shares; an error on such a
// node (or below it) names the override and its origin instead of a line
// of the override's own one-line document. An OverrideSet belongs to one
// load on one thread; nothing here has static mutable state.

#include <yaml-cpp/yaml.h>

#include <cstddef>
#include <deque>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <utility>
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

/// One override as applied: its dotted path, its YAML text and its origin.
struct OverrideNote {
  std::string path;
  std::string yaml;
  std::string origin;
  /// "override controller.cruise_speed_mps = 0.3 from <origin>".
  std::string Describe() const;
};

/// The overrides of one load and the nodes they put into its trees (their
/// values, and the keys and mappings created on the way to them).
class OverrideSet {
 public:
  /// Stores a note; the pointer stays valid as long as the set.
  const OverrideNote* Add(OverrideNote note);
  /// Records that node n came from the override `note`.
  void Record(const YAML::Node& n, const OverrideNote* note);
  /// The override node n came from, or nullptr (identity, not equality).
  const OverrideNote* Find(const YAML::Node& n) const;
  bool empty() const { return notes_.empty(); }
  /// "a.b = 1 from X; c = 2 from Y".
  std::string Summary() const;
  /// Whether an error was already attributed to an override.
  bool blamed() const { return blamed_; }
  void set_blamed() { blamed_ = true; }

 private:
  std::deque<OverrideNote> notes_;
  std::vector<std::pair<YAML::Node, const OverrideNote*>> nodes_;
  bool blamed_ = false;
};

/// A YAML node with the file it came from and its dotted path.
class Value {
 public:
  /// `overrides` (may be null) is the load's set of override nodes; if
  /// `node` is one of them the value is marked as coming from it.
  Value(YAML::Node node, std::string file, std::string path,
        std::shared_ptr<OverrideSet> overrides = nullptr);

  const YAML::Node& node() const { return node_; }
  const std::string& file() const { return file_; }
  const std::string& path() const { return path_; }
  /// A node below this one (a key or value of this mapping, an entry of
  /// this sequence) at dotted path `path`: same file and override set. It
  /// comes from an override if it was recorded as one, or if this does.
  Value Child(const YAML::Node& n, std::string path) const;
  /// The override this value came from, or nullptr.
  const OverrideNote* override_note() const { return note_; }
  const std::shared_ptr<OverrideSet>& overrides() const { return overrides_; }
  /// file:line:column; only the file for a value from an override (its
  /// line would be one of the override's own text).
  SourceLocation location() const;
  /// Throws InputError at this node with the given problem; for a value
  /// from an override the problem ends with "(set by override ...)".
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
  std::shared_ptr<OverrideSet> overrides_;
  const OverrideNote* note_ = nullptr;
};

/// Reads the keys of one mapping, rejecting unknown and duplicate keys.
class MapReader {
 public:
  /// Throws InputError if v is not a mapping, has a duplicate key or a key
  /// not in `allowed`.
  MapReader(const Value& v, std::vector<std::string> allowed);
  /// Tag for a reader that accepts any key (still no duplicates): for a
  /// section another reader owns and checks, read here only for the few
  /// values this reader needs.
  struct AnyKeys {};
  /// Throws InputError if v is not a mapping or has a duplicate key.
  MapReader(const Value& v, AnyKeys);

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
  void CheckKeys();
  Value v_;
  std::vector<std::string> allowed_;
  bool any_keys_ = false;
};

/// Parses a YAML file; throws InputError naming the file (and the line and
/// column of a syntax error). Every call parses the file afresh, so the
/// tree is the caller's own to override.
Value LoadYamlFile(const std::string& path);

/// Splits a dotted override path into its keys; throws InputError (naming
/// where's file, the path and the origin) for an empty path or an empty key.
std::vector<std::string> SplitOverridePath(const Value& where,
                                           const OverrideNote& note);

/// Applies one override to the tree under `root` (which must carry an
/// OverrideSet): walks keys[skip..] from root, creating missing mapping
/// keys (as mappings on the way, a null on the way becomes a mapping), an
/// integer key indexing a sequence; then replaces the node there by the
/// parsed `note.yaml`, or, if that is null (`~`, `null`), removes the key
/// (a no-op if it is absent). The new nodes are recorded in root's set.
/// Throws InputError naming the file, the path, the origin and what is
/// wrong for: a key through a scalar, a non-integer or out-of-range index
/// into a sequence, removing a sequence entry, empty or unparsable YAML.
void ApplyOverride(const Value& root, const std::vector<std::string>& keys,
                   std::size_t skip, const OverrideNote* note);

}  // namespace furrow::io
