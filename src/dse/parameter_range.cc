#include "furrow/dse/parameter_range.h"

#include <cmath>

#include "furrow/core/error.h"
#include "furrow/core/validity.h"

namespace furrow {

bool ParameterRange::IsValid(std::string* error) const {
  if (!std::isfinite(min) || !std::isfinite(max)) {
    return Invalid(error, "min and max must be finite");
  }
  if (!(step > 0.0) || !std::isfinite(step)) {
    return InvalidField(error, "step", step, "> 0");
  }
  if (max < min) {
    return InvalidField(error, "max", max, ">= min = " + std::to_string(min));
  }
  if (!((max - min) / step < kMaxGridValues)) {
    return InvalidField(error, "(max - min) / step", (max - min) / step,
                        "below 1e15 grid values");
  }
  return true;
}

std::size_t ParameterRange::size() const {
  std::string why;
  if (!IsValid(&why)) throw ArgumentError("parameter range: " + why);
  return static_cast<std::size_t>(std::floor((max - min) / step + 1e-9)) + 1;
}

double ParameterRange::Value(std::size_t i) const {
  const std::size_t n = size();
  if (i >= n) {
    throw ArgumentError("parameter range: grid index " + std::to_string(i) +
                        " beyond its " + std::to_string(n) + " values");
  }
  const double v = min + static_cast<double>(i) * step;
  return i + 1 == n && std::fabs(v - max) <= 1e-9 * step ? max : v;
}

std::vector<double> ParameterRange::Values() const {
  const std::size_t n = size();
  std::vector<double> v(n);
  for (std::size_t i = 0; i < n; ++i) {
    v[i] = min + static_cast<double>(i) * step;
  }
  if (std::fabs(v.back() - max) <= 1e-9 * step) v.back() = max;
  return v;
}

std::vector<std::vector<double>> CartesianProduct(
    const std::vector<std::vector<double>>& lists) {
  std::vector<std::vector<double>> out(1);
  for (const auto& list : lists) {
    std::vector<std::vector<double>> next;
    next.reserve(out.size() * list.size());
    for (const auto& prefix : out) {
      for (double v : list) {
        next.push_back(prefix);
        next.back().push_back(v);
      }
    }
    out = std::move(next);
  }
  return out;
}

}  // namespace furrow
