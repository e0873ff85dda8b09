#include "furrow/dse/criterion.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "furrow/core/error.h"
#include "furrow/dse/design_space.h"

namespace furrow {
namespace {

double Get(const MetricMap& m, const std::string& k) {
  const auto it = m.find(k);
  return it == m.end() ? std::numeric_limits<double>::quiet_NaN() : it->second;
}

}  // namespace

bool Constraint::Holds(const MetricMap& m) const {
  const double v = Get(m, metric);
  if (!std::isfinite(v)) return false;
  switch (op) {
    case Op::kLe: return v <= bound;
    case Op::kLt: return v < bound;
    case Op::kGe: return v >= bound;
    case Op::kGt: return v > bound;
  }
  return false;
}

std::string Constraint::Describe() const {
  const char* o = op == Op::kLe   ? " <= "
                  : op == Op::kLt ? " < "
                  : op == Op::kGe ? " >= "
                                  : " > ";
  return metric + o + FormatExact(bound);
}

WeightedSumCost::WeightedSumCost(std::vector<Term> terms) : terms_(std::move(terms)) {
  if (terms_.empty()) throw ArgumentError("a weighted-sum cost needs at least one term");
  for (const auto& t : terms_) {
    if (!std::isfinite(t.weight)) {
      throw ArgumentError("cost weight of '" + t.metric + "' is " +
                          FormatExact(t.weight) + "; expected a finite number");
    }
  }
}

double WeightedSumCost::Evaluate(const MetricMap& metrics) const {
  double s = 0.0;
  for (const auto& t : terms_) s += t.weight * Get(metrics, t.metric);
  return s;
}

std::string WeightedSumCost::Describe() const {
  std::string s;
  for (const auto& t : terms_) {
    if (!s.empty()) s += " + ";
    if (t.weight == 1.0) {
      s += t.metric;
    } else if (t.weight == -1.0) {
      s += "-" + t.metric;
    } else {
      s += FormatExact(t.weight) + " * " + t.metric;
    }
  }
  return s;
}

double FeedingSuccessCost::Evaluate(const MetricMap& m) const {
  const double b_tot = Get(m, "b_tot");
  const double b_suc = Get(m, "b_suc");
  if (!(b_tot > 0.0) || !std::isfinite(b_suc)) {
    return std::numeric_limits<double>::quiet_NaN();
  }
  double f = -b_suc * b_suc / b_tot;
  if (per_tag_interval_) {
    const double dt = Get(m, "tag_spacing_m");
    const double len = Get(m, "row_length_m");
    if (!(dt > 0.0) || !(len > 0.0)) return std::numeric_limits<double>::quiet_NaN();
    f *= std::min(dt, len) / len;
  }
  return f;
}

std::string FeedingSuccessCost::Describe() const {
  return per_tag_interval_
             ? "-b_suc_i^2 / b_tot_i per tag interval = -(b_suc^2 / b_tot) * "
               "min(tag_spacing_m, row_length_m) / row_length_m"
             : "-b_suc^2 / b_tot";
}

bool ParseAggregate(const std::string& s, Aggregate* out) {
  if (s == "mean") *out = Aggregate::kMean;
  else if (s == "max") *out = Aggregate::kMax;
  else if (s == "min") *out = Aggregate::kMin;
  else if (s == "sum") *out = Aggregate::kSum;
  else return false;
  return true;
}

const char* AggregateName(Aggregate a) {
  switch (a) {
    case Aggregate::kMean: return "mean";
    case Aggregate::kMax: return "max";
    case Aggregate::kMin: return "min";
    case Aggregate::kSum: return "sum";
  }
  return "?";
}

Stats ComputeStats(const std::vector<double>& values) {
  Stats s;
  std::vector<double> v;
  v.reserve(values.size());
  double sum = 0.0;
  for (double x : values) {
    if (std::isfinite(x)) {
      v.push_back(x);
      sum += x;
    }
  }
  s.count = static_cast<int>(v.size());
  if (v.empty()) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    s.min = s.mean = s.max = s.q1 = s.median = s.q3 = nan;
    return s;
  }
  s.mean = sum / static_cast<double>(v.size());
  std::sort(v.begin(), v.end());
  s.min = v.front();
  s.max = v.back();
  auto quantile = [&v](double q) {
    const double pos = q * static_cast<double>(v.size() - 1);
    const std::size_t i = static_cast<std::size_t>(std::floor(pos));
    const double frac = pos - static_cast<double>(i);
    if (i + 1 >= v.size()) return v.back();
    return v[i] + frac * (v[i + 1] - v[i]);
  };
  s.q1 = quantile(0.25);
  s.median = quantile(0.5);
  s.q3 = quantile(0.75);
  return s;
}

double AggregateValues(const std::vector<double>& values, Aggregate a) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  if (values.empty()) return nan;
  double acc = a == Aggregate::kMax   ? -std::numeric_limits<double>::infinity()
               : a == Aggregate::kMin ? std::numeric_limits<double>::infinity()
                                      : 0.0;
  for (double x : values) {
    if (std::isnan(x)) return nan;
    switch (a) {
      case Aggregate::kMax: acc = std::max(acc, x); break;
      case Aggregate::kMin: acc = std::min(acc, x); break;
      default: acc += x;
    }
  }
  if (a == Aggregate::kMean) acc /= static_cast<double>(values.size());
  return acc;
}

bool Criterion::Viable(const MetricMap& m) const {
  for (const auto& c : constraints) {
    if (!c.Holds(m)) return false;
  }
  return true;
}

double Criterion::RunCost(const MetricMap& m) const {
  if (!cost) throw ArgumentError("the study's criterion has no cost");
  return cost->Evaluate(m);
}

}  // namespace furrow
