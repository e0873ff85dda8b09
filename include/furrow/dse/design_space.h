#pragma once
/// @file
/// The design space and the test set of a study.
///
/// A study varies a base scenario. Every variation is a list of
/// ParameterSetting: a scenario field named by its dotted path and the new
/// value as YAML text. A design parameter is one knob of the design space:
///   - a continuous range (min, max, step), which a grid samples at
///     min + i * step and a search may set to any value in [min, max];
///   - a discrete set of values (numbers or words);
///   - mode alternatives, each a named bundle of settings (a radius mode
///     with its table, a tracker method with its gains).
/// Range and value parameters write their value to every path they name.
/// The test set is the list of conditions (load, friction, initial pose,
/// seed) that every candidate faces; each instance assigns one value to
/// each test parameter.

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "furrow/dse/parameter_range.h"

namespace furrow {

/// One scenario field and its value as YAML text ("0.3", "static").
struct ParameterSetting {
  std::string path;  ///< Dotted path from the scenario root.
  std::string yaml;  ///< The value, as YAML text.
  std::string origin;  ///< Where it was defined, for error messages.
};

/// One value of a parameter: its label (as written to CSV files and used
/// as the resume key), its number (NaN for words and alternatives) and the
/// settings it makes.
struct ParameterValue {
  std::string label;
  double number = 0.0;
  bool numeric = false;
  std::vector<ParameterSetting> settings;
};

/// The shortest decimal text that reads back to exactly `x` ("1.3", not
/// "1.3000000000000000444"); "nan"/"inf" for non-finite values.
std::string FormatExact(double x);

/// The kind of a design parameter.
enum class ParameterKind {
  kRange,         ///< Continuous [min, max] with a grid step.
  kValues,        ///< A discrete set of values.
  kAlternatives,  ///< Named bundles of settings.
};

/// A design parameter (one axis of the design space).
struct DesignParameter {
  std::string name;                ///< Column name, e.g. "speed_mps".
  ParameterKind kind = ParameterKind::kValues;
  std::vector<std::string> paths;  ///< Fields set by range/values kinds.
  ParameterRange range;            ///< For kRange.
  /// The values of kValues and kAlternatives. Empty for kRange, whose grid
  /// values are made one at a time by GridValue (a range may have up to
  /// 1e15 of them).
  std::vector<ParameterValue> values;
  std::string origin;              ///< "file:line" of its definition.

  /// Number of grid values: range.size() for kRange, else values.size().
  std::size_t GridSize() const;
  /// The i-th grid value (i < GridSize()): Numeric(range.Value(i)) for
  /// kRange, else values[i]. Throws ArgumentError for i >= GridSize().
  ParameterValue GridValue(std::size_t i) const;

  /// The value x of a range or numeric parameter (any x, not only grid
  /// points), snapped to its nearest 12-significant-digit decimal (so that
  /// 0 + 3 * 0.1 is 0.3): label FormatExact(x), one setting per path.
  ParameterValue Numeric(double x) const;
  /// True when every value has a number (ranges, numeric value sets).
  bool IsNumeric() const;
};

/// Builds a range parameter (its grid values are not materialised; see
/// GridValue). Throws ArgumentError for an invalid range.
DesignParameter MakeRangeParameter(std::string name,
                                   std::vector<std::string> paths,
                                   const ParameterRange& range,
                                   std::string origin = "");

/// Builds a value-set parameter: each text is YAML ("0.3", "static");
/// numeric texts get numbers. Throws ArgumentError for an empty or
/// duplicated list.
DesignParameter MakeValuesParameter(std::string name,
                                    std::vector<std::string> paths,
                                    const std::vector<std::string>& yaml_values,
                                    std::string origin = "");

/// One test-set parameter: a name, the fields it sets, its values.
struct TestParameter {
  std::string name;
  std::vector<std::string> paths;
  std::vector<ParameterValue> values;
};

/// The test set: parameters and the instances over them. Each instance
/// holds one index into each parameter's values.
struct TestSet {
  std::vector<TestParameter> parameters;
  std::vector<std::vector<std::size_t>> instances;

  /// All combinations of the parameters' values (Cartesian product, the
  /// last parameter varying fastest). No parameters: one empty instance.
  /// Materialises every instance: check ProductSize first.
  static TestSet Product(std::vector<TestParameter> parameters);
  /// The number of instances Product would make: the product of the
  /// parameters' value counts, or UINT64_MAX when that overflows 64 bits.
  static std::uint64_t ProductSize(const std::vector<TestParameter>& parameters);
  /// Number of instances (>= 1 for a valid set).
  std::size_t size() const { return instances.size(); }
  /// The settings of instance i.
  std::vector<ParameterSetting> Settings(std::size_t i) const;
  /// True when some parameter sets `path`.
  bool Sets(const std::string& path) const;
};

}  // namespace furrow
