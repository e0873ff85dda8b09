#pragma once
/// @file
/// What makes a candidate good: constraints (viability) and a cost over
/// run metrics, and the min-mean-max summary over a test set.
///
/// A run yields named metrics (MetricMap: "xte_max_m", "b_suc", ...). A run
/// is viable when every constraint holds on its metrics; a candidate is
/// viable when all its test-set runs succeeded and are viable, so a
/// constraint "xte_max_m <= 0.3" means "at most 0.3 m in every condition"
/// (the thesis' ASuBot criterion). The cost of a run is a CostFunction of
/// its metrics (lower is better); a candidate's cost is the mean, max, min
/// or sum of its runs' costs. Costs are extensible: derive from
/// CostFunction and hand it to the study.

#include <map>
#include <memory>
#include <string>
#include <vector>

namespace furrow {

/// Run metrics by name (SI units in the names). A missing metric or NaN
/// means "not measured in this run".
using MetricMap = std::map<std::string, double>;

/// A bound on one metric of a run.
struct Constraint {
  enum class Op { kLe, kLt, kGe, kGt };
  std::string metric;
  Op op = Op::kLe;
  double bound = 0.0;

  /// True when the metric is present, finite and within the bound.
  bool Holds(const MetricMap& m) const;
  /// e.g. "xte_max_m <= 0.3".
  std::string Describe() const;
};

/// A run's cost (lower is better). Implementations must be thread-safe
/// (const, no shared mutable state) and deterministic.
class CostFunction {
 public:
  virtual ~CostFunction() = default;
  /// The cost of one run; NaN when the metrics it needs are missing.
  virtual double Evaluate(const MetricMap& metrics) const = 0;
  /// A one-line formula, e.g. "-b_suc^2 / b_tot".
  virtual std::string Describe() const = 0;
};

/// cost = sum_i w_i * metric_i (one term: a plain metric, maybe negated).
class WeightedSumCost : public CostFunction {
 public:
  struct Term {
    std::string metric;
    double weight = 1.0;
  };
  explicit WeightedSumCost(std::vector<Term> terms);
  double Evaluate(const MetricMap& metrics) const override;
  std::string Describe() const override;

 private:
  std::vector<Term> terms_;
};

/// The thesis' feeding cost f = -b_suc^2 / b_tot (Eq. costfunc), with
/// b_tot the placement positions and b_suc the successful placements.
/// With `per_tag_interval`, both count the positions between two tags:
/// b_tot_i = b_tot * d / L and b_suc_i = b_suc * d / L, d = min(d_t, L), for a tag
/// spacing d_t ("tag_spacing_m") over a row of length L
/// ("row_length_m"), so f = -(b_suc^2 / b_tot) * d / L: lower for a
/// larger spacing while every portion lands, higher as placements fail.
/// This is the form that makes the thesis' search favour the largest d_t.
class FeedingSuccessCost : public CostFunction {
 public:
  explicit FeedingSuccessCost(bool per_tag_interval)
      : per_tag_interval_(per_tag_interval) {}
  double Evaluate(const MetricMap& metrics) const override;
  std::string Describe() const override;

 private:
  bool per_tag_interval_;
};

/// How a candidate's runs combine into one value.
enum class Aggregate { kMean, kMax, kMin, kSum };
/// Parses "mean", "max", "min", "sum"; false otherwise.
bool ParseAggregate(const std::string& s, Aggregate* out);
const char* AggregateName(Aggregate a);

/// Statistics of a list of values, NaN-free: min, mean, max, quartiles
/// (linear interpolation between order statistics), count.
struct Stats {
  int count = 0;
  double min = 0.0, mean = 0.0, max = 0.0;
  double q1 = 0.0, median = 0.0, q3 = 0.0;
};
/// Stats over the finite values (count 0 if none). Deterministic: the
/// mean sums in the given order.
Stats ComputeStats(const std::vector<double>& values);
/// The aggregate of the values; NaN if any value is NaN or the list is empty.
double AggregateValues(const std::vector<double>& values, Aggregate a);

/// Constraints plus a cost.
struct Criterion {
  std::vector<Constraint> constraints;
  std::shared_ptr<const CostFunction> cost;  ///< Required.
  Aggregate over_test_set = Aggregate::kMean;

  /// All constraints hold on the run's metrics.
  bool Viable(const MetricMap& m) const;
  /// Cost of one run (NaN if it cannot be computed).
  double RunCost(const MetricMap& m) const;
};

}  // namespace furrow
