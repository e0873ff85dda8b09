#include "furrow/dse/design_space.h"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <set>

#include "furrow/core/error.h"

namespace furrow {

std::string FormatExact(double x) {
  if (std::isnan(x)) return "nan";
  if (std::isinf(x)) return x > 0 ? "inf" : "-inf";
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof(buf), x);
  return std::string(buf, r.ptr);
}

namespace {

// A YAML scalar that reads as a finite number (plain decimal or exponent).
bool ParseNumber(const std::string& s, double* out) {
  if (s.empty()) return false;
  const char* b = s.data();
  const char* e = b + s.size();
  if (*b == '+') ++b;
  const auto r = std::from_chars(b, e, *out);
  return r.ec == std::errc() && r.ptr == e && std::isfinite(*out);
}

}  // namespace

ParameterValue DesignParameter::Numeric(double x) const {
  // Grid arithmetic leaves 0.30000000000000004 for 3 * 0.1: snap to the
  // nearest 12-significant-digit decimal (a relative change below 1e-12).
  if (std::isfinite(x)) {
    char buf[32];
    std::snprintf(buf, sizeof(buf), "%.12g", x);
    x = std::strtod(buf, nullptr);
  }
  ParameterValue v;
  v.label = FormatExact(x);
  v.number = x;
  v.numeric = true;
  for (const auto& p : paths) {
    v.settings.push_back({p, v.label, origin + " design parameter '" + name + "'"});
  }
  return v;
}

std::size_t DesignParameter::GridSize() const {
  return kind == ParameterKind::kRange ? range.size() : values.size();
}

ParameterValue DesignParameter::GridValue(std::size_t i) const {
  if (kind == ParameterKind::kRange) return Numeric(range.Value(i));
  if (i >= values.size()) {
    throw ArgumentError("design parameter '" + name + "': value index " + std::to_string(i) +
                        " beyond its " + std::to_string(values.size()) + " values");
  }
  return values[i];
}

bool DesignParameter::IsNumeric() const {
  if (kind == ParameterKind::kRange) return true;
  if (kind == ParameterKind::kAlternatives || values.empty()) return false;
  for (const auto& v : values) {
    if (!v.numeric) return false;
  }
  return true;
}

DesignParameter MakeRangeParameter(std::string name,
                                   std::vector<std::string> paths,
                                   const ParameterRange& range,
                                   std::string origin) {
  std::string why;
  if (!range.IsValid(&why)) {
    throw ArgumentError("design parameter '" + name + "': " + why);
  }
  DesignParameter p;
  p.name = std::move(name);
  p.kind = ParameterKind::kRange;
  p.paths = std::move(paths);
  p.range = range;
  p.origin = std::move(origin);
  return p;
}

DesignParameter MakeValuesParameter(std::string name,
                                    std::vector<std::string> paths,
                                    const std::vector<std::string>& yaml_values,
                                    std::string origin) {
  if (yaml_values.empty()) {
    throw ArgumentError("design parameter '" + name + "' has no values");
  }
  DesignParameter p;
  p.name = std::move(name);
  p.kind = ParameterKind::kValues;
  p.paths = std::move(paths);
  p.origin = std::move(origin);
  std::set<std::string> seen;
  for (const auto& text : yaml_values) {
    ParameterValue v;
    double x = 0.0;
    if (ParseNumber(text, &x)) {
      v.label = FormatExact(x);
      v.number = x;
      v.numeric = true;
    } else {
      v.label = text;
      v.number = std::nan("");
    }
    if (!seen.insert(v.label).second) {
      throw ArgumentError("design parameter '" + p.name + "' lists value '" +
                          v.label + "' twice");
    }
    for (const auto& path : p.paths) {
      v.settings.push_back({path, text, p.origin + " design parameter '" + p.name + "'"});
    }
    p.values.push_back(std::move(v));
  }
  return p;
}

std::uint64_t TestSet::ProductSize(const std::vector<TestParameter>& parameters) {
  std::uint64_t n = 1;
  for (const auto& p : parameters) {
    const std::uint64_t k = p.values.size();
    if (k != 0 && n > std::numeric_limits<std::uint64_t>::max() / k) {
      return std::numeric_limits<std::uint64_t>::max();
    }
    n *= k;
  }
  return n;
}

TestSet TestSet::Product(std::vector<TestParameter> parameters) {
  TestSet t;
  t.parameters = std::move(parameters);
  t.instances.assign(1, {});
  for (const auto& p : t.parameters) {
    if (p.values.empty()) {
      throw ArgumentError("test parameter '" + p.name + "' has no values");
    }
    std::vector<std::vector<std::size_t>> next;
    next.reserve(t.instances.size() * p.values.size());
    for (const auto& inst : t.instances) {
      for (std::size_t k = 0; k < p.values.size(); ++k) {
        auto n = inst;
        n.push_back(k);
        next.push_back(std::move(n));
      }
    }
    t.instances = std::move(next);
  }
  return t;
}

std::vector<ParameterSetting> TestSet::Settings(std::size_t i) const {
  std::vector<ParameterSetting> out;
  const auto& inst = instances.at(i);
  for (std::size_t k = 0; k < parameters.size(); ++k) {
    const auto& v = parameters[k].values.at(inst.at(k));
    out.insert(out.end(), v.settings.begin(), v.settings.end());
  }
  return out;
}

bool TestSet::Sets(const std::string& path) const {
  for (const auto& p : parameters) {
    for (const auto& q : p.paths) {
      if (q == path) return true;
    }
    for (const auto& v : p.values) {
      for (const auto& s : v.settings) {
        if (s.path == path) return true;
      }
    }
  }
  return false;
}

}  // namespace furrow
