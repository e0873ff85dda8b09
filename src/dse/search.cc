#include "furrow/dse/search.h"

#include <charconv>
#include <cmath>
#include <exception>
#include <stdexcept>

#include <nlopt.hpp>

#include "furrow/core/error.h"
#include "furrow/core/validity.h"

namespace furrow {
namespace {

/// r = (sqrt(5) - 1) / 2, the golden-section reduction ratio (r^2 = 1 - r).
constexpr double kGoldenRatio = 0.61803398874989484820;

/// Shortest text that reads back as v ("0.1", "1e-06", "nan").
std::string Num(double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof(buf), v);
  return std::string(buf, r.ptr);
}

/// "name[i]", built by appending (GCC 12 warns falsely on "[" + string).
std::string Indexed(const char* name, std::size_t i) {
  std::string s(name);
  s += '[';
  s += std::to_string(i);
  s += ']';
  return s;
}

/// Evaluations and final bracket width of a golden-section search: after
/// n >= 2 evaluations (and the comparison that follows the last one) the
/// bracket is (upper - lower) r^(n-1) wide.
struct GoldenPlan {
  int evaluations = 2;
  double width = 0.0;
};

GoldenPlan PlanGolden(const GoldenSectionOptions& o, const char* caller) {
  std::string why;
  if (!o.IsValid(&why)) throw ArgumentError(std::string(caller) + ": " + why);
  GoldenPlan plan;
  plan.width = (o.upper - o.lower) * kGoldenRatio;
  while (plan.width > o.tolerance && plan.evaluations < o.max_evaluations) {
    plan.width *= kGoldenRatio;
    ++plan.evaluations;
  }
  return plan;
}

/// True if (x1, f1) beats (x2, f2): lower f, ties to the larger x (or the
/// smaller with !larger), NaN last.
bool GoldenBetter(double x1, double f1, double x2, double f2, bool larger) {
  if (std::isnan(f1)) return false;
  if (std::isnan(f2)) return true;
  return f1 < f2 || (f1 == f2 && (larger ? x1 > x2 : x1 < x2));
}

std::optional<nlopt::algorithm> ToNlopt(NloptAlgorithm a) {
  switch (a) {
    case NloptAlgorithm::kBobyqa:
      return nlopt::LN_BOBYQA;
    case NloptAlgorithm::kSbplx:
      return nlopt::LN_SBPLX;
    case NloptAlgorithm::kNelderMead:
      return nlopt::LN_NELDERMEAD;
    case NloptAlgorithm::kCobyla:
      return nlopt::LN_COBYLA;
    case NloptAlgorithm::kDirect:
      return nlopt::GN_DIRECT;
    case NloptAlgorithm::kDirectL:
      return nlopt::GN_DIRECT_L;
    case NloptAlgorithm::kCrs2:
      return nlopt::GN_CRS2_LM;
  }
  return std::nullopt;
}

const char* TerminationText(nlopt::result r) {
  switch (r) {
    case nlopt::SUCCESS:
      return "success";
    case nlopt::STOPVAL_REACHED:
      return "stopval reached";
    case nlopt::FTOL_REACHED:
      return "ftol reached";
    case nlopt::XTOL_REACHED:
      return "xtol reached";
    case nlopt::MAXEVAL_REACHED:
      return "max evaluations";
    case nlopt::MAXTIME_REACHED:
      return "max time";
    case nlopt::ROUNDOFF_LIMITED:
      return "roundoff limited";
    case nlopt::FORCED_STOP:
      return "forced stop";
    default:
      return "failure";
  }
}

/// What the NLopt objective trampoline needs; lives on NloptMinimize's stack.
struct NloptState {
  const std::function<double(const std::vector<double>&)>* f = nullptr;
  const NloptOptions* options = nullptr;
  nlopt::opt* opt = nullptr;
  NloptResult* result = nullptr;
  std::vector<double> x;     ///< Scratch copy of NLopt's point.
  std::exception_ptr error;  ///< What f threw, rethrown after NLopt returns.
  bool cap_reached = false;  ///< Stopped by our max_evaluations guard.
};

/// NLopt objective: enforces the evaluation cap, calls f, replaces non-finite
/// values and records the evaluation. Never lets an exception cross NLopt's
/// C code: it stores it and forces a stop instead.
double NloptObjective(unsigned n, const double* x, double* /*grad*/,
                      void* data) {
  auto* s = static_cast<NloptState*>(data);
  NloptResult& r = *s->result;
  // Some algorithms (CRS2 while building its initial population) keep
  // calling after a forced stop, so the stop is enforced here as well.
  if (s->error || s->cap_reached ||
      r.evaluations >= s->options->max_evaluations) {
    if (!s->error) s->cap_reached = true;
    s->opt->force_stop();
    return HUGE_VAL;
  }
  s->x.assign(x, x + n);
  double v = 0.0;
  try {
    v = (*s->f)(s->x);
  } catch (...) {
    s->error = std::current_exception();
    s->opt->force_stop();
    return HUGE_VAL;
  }
  if (!std::isfinite(v)) {
    v = s->options->nonfinite_value;
    ++r.nonfinite;
  }
  r.evaluated.emplace_back(s->x, v);
  ++r.evaluations;
  return v;
}

}  // namespace

bool GoldenSectionOptions::IsValid(std::string* error) const {
  if (!std::isfinite(lower)) {
    return Invalid(error, "lower = " + Num(lower) + ", expected finite");
  }
  if (!std::isfinite(upper)) {
    return Invalid(error, "upper = " + Num(upper) + ", expected finite");
  }
  if (!(upper > lower)) {
    return Invalid(error, "upper = " + Num(upper) + ", expected > lower = " +
                           Num(lower));
  }
  if (!(tolerance > 0.0) || !std::isfinite(tolerance)) {
    return Invalid(error,
                "tolerance = " + Num(tolerance) + ", expected finite and > 0");
  }
  if (max_evaluations < 3) {
    return Invalid(error, "max_evaluations = " + std::to_string(max_evaluations) +
                           ", expected >= 3");
  }
  return true;
}

int GoldenSectionEvaluations(const GoldenSectionOptions& options) {
  return PlanGolden(options, "GoldenSectionEvaluations").evaluations;
}

GoldenSectionResult GoldenSectionSearch(const std::function<double(double)>& f,
                                        const GoldenSectionOptions& options) {
  const GoldenPlan plan = PlanGolden(options, "GoldenSectionSearch");
  GoldenSectionResult result;
  result.evaluated.reserve(static_cast<std::size_t>(plan.evaluations));
  auto eval = [&](double x) {
    const double v = f(x);
    result.evaluated.emplace_back(x, v);
    return v;
  };

  double a = options.lower;
  double b = options.upper;
  double c = b - kGoldenRatio * (b - a);
  double d = a + kGoldenRatio * (b - a);
  double fc = eval(c);
  double fd = eval(d);
  for (int n = 2;; ++n) {
    // Ties go right ([c, b] keeps the larger x), or left if asked.
    const bool go_left = options.ties_prefer_larger ? fc < fd : !(fc > fd);
    if (go_left) {
      b = d;
    } else {
      a = c;
    }
    if (n == plan.evaluations) break;
    if (go_left) {
      d = c;
      fd = fc;
      c = b - kGoldenRatio * (b - a);
      fc = eval(c);
    } else {
      c = d;
      fc = fd;
      d = a + kGoldenRatio * (b - a);
      fd = eval(d);
    }
  }

  result.evaluations = static_cast<int>(result.evaluated.size());
  result.x_best = result.evaluated.front().first;
  result.f_best = result.evaluated.front().second;
  for (const auto& [x, v] : result.evaluated) {
    if (GoldenBetter(x, v, result.x_best, result.f_best, options.ties_prefer_larger)) {
      result.x_best = x;
      result.f_best = v;
    }
  }
  result.converged = plan.width <= options.tolerance;
  const std::string width = "bracket [" + Num(a) + ", " + Num(b) +
                            "] of width " + Num(plan.width);
  if (result.converged) {
    result.message = width + " <= tolerance " + Num(options.tolerance) +
                     " after " + std::to_string(result.evaluations) +
                     " evaluations";
  } else {
    result.message = "max_evaluations = " +
                     std::to_string(options.max_evaluations) + " reached, " +
                     width + " > tolerance " + Num(options.tolerance);
  }
  return result;
}

std::optional<NloptAlgorithm> ParseNloptAlgorithm(const std::string& name) {
  for (NloptAlgorithm a :
       {NloptAlgorithm::kBobyqa, NloptAlgorithm::kSbplx,
        NloptAlgorithm::kNelderMead, NloptAlgorithm::kCobyla,
        NloptAlgorithm::kDirect, NloptAlgorithm::kDirectL,
        NloptAlgorithm::kCrs2}) {
    if (name == NloptAlgorithmName(a)) return a;
  }
  return std::nullopt;
}

const char* NloptAlgorithmName(NloptAlgorithm a) {
  switch (a) {
    case NloptAlgorithm::kBobyqa:
      return "bobyqa";
    case NloptAlgorithm::kSbplx:
      return "sbplx";
    case NloptAlgorithm::kNelderMead:
      return "neldermead";
    case NloptAlgorithm::kCobyla:
      return "cobyla";
    case NloptAlgorithm::kDirect:
      return "direct";
    case NloptAlgorithm::kDirectL:
      return "direct_l";
    case NloptAlgorithm::kCrs2:
      return "crs2";
  }
  return "unknown";
}

bool IsGlobal(NloptAlgorithm a) {
  return a == NloptAlgorithm::kDirect || a == NloptAlgorithm::kDirectL ||
         a == NloptAlgorithm::kCrs2;
}

bool NloptOptions::IsValid(std::string* error) const {
  if (!ToNlopt(algorithm)) {
    return Invalid(error, "algorithm = " +
                           std::to_string(static_cast<int>(algorithm)) +
                           ", expected an NloptAlgorithm enumerator");
  }
  if (lower.empty()) {
    return Invalid(error, "lower has size 0, expected >= 1");
  }
  if (upper.size() != lower.size()) {
    return Invalid(error, "upper has size " + std::to_string(upper.size()) +
                           ", expected the size of lower (" +
                           std::to_string(lower.size()) + ")");
  }
  if (!initial.empty() && initial.size() != lower.size()) {
    return Invalid(error, "initial has size " + std::to_string(initial.size()) +
                           ", expected 0 or the size of lower (" +
                           std::to_string(lower.size()) + ")");
  }
  for (std::size_t i = 0; i < lower.size(); ++i) {
    const std::string lo = Indexed("lower", i);
    const std::string up = Indexed("upper", i);
    if (!std::isfinite(lower[i])) {
      return Invalid(error, lo + " = " + Num(lower[i]) + ", expected finite");
    }
    if (!std::isfinite(upper[i])) {
      return Invalid(error, up + " = " + Num(upper[i]) + ", expected finite");
    }
    if (!(upper[i] > lower[i])) {
      return Invalid(error, up + " = " + Num(upper[i]) + ", expected > " + lo +
                             " = " + Num(lower[i]));
    }
    if (!initial.empty() &&
        !(initial[i] >= lower[i] && initial[i] <= upper[i])) {
      return Invalid(error, Indexed("initial", i) + " = " + Num(initial[i]) +
                             ", expected in [" + lo + ", " + up + "] = [" +
                             Num(lower[i]) + ", " + Num(upper[i]) + "]");
    }
  }
  if (!(xtol_rel >= 0.0) || !std::isfinite(xtol_rel)) {
    return Invalid(error,
                "xtol_rel = " + Num(xtol_rel) + ", expected finite and >= 0");
  }
  if (!(ftol_abs >= 0.0) || !std::isfinite(ftol_abs)) {
    return Invalid(error,
                "ftol_abs = " + Num(ftol_abs) + ", expected finite and >= 0");
  }
  if (max_evaluations < 1) {
    return Invalid(error, "max_evaluations = " + std::to_string(max_evaluations) +
                           ", expected >= 1");
  }
  if (!std::isfinite(nonfinite_value)) {
    return Invalid(error, "nonfinite_value = " + Num(nonfinite_value) +
                           ", expected finite");
  }
  return true;
}

NloptResult NloptMinimize(
    const std::function<double(const std::vector<double>&)>& f,
    const NloptOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) throw ArgumentError("NloptMinimize: " + why);
  const std::size_t n = options.lower.size();
  const bool global = IsGlobal(options.algorithm);

  std::vector<double> x(n);
  if (options.initial.empty() || global) {
    for (std::size_t i = 0; i < n; ++i) {
      x[i] = 0.5 * (options.lower[i] + options.upper[i]);
    }
  } else {
    x = options.initial;
  }

  NloptResult result;
  result.evaluated.reserve(static_cast<std::size_t>(options.max_evaluations));
  nlopt::opt opt(*ToNlopt(options.algorithm), static_cast<unsigned>(n));
  NloptState state;
  state.f = &f;
  state.options = &options;
  state.opt = &opt;
  state.result = &result;
  state.x.reserve(n);

  double f_nlopt = HUGE_VAL;
  try {
    opt.set_lower_bounds(options.lower);
    opt.set_upper_bounds(options.upper);
    if (!global) {
      std::vector<double> step(n);
      for (std::size_t i = 0; i < n; ++i) {
        step[i] = 0.1 * (options.upper[i] - options.lower[i]);
      }
      opt.set_initial_step(step);
    }
    opt.set_xtol_rel(options.xtol_rel);
    opt.set_ftol_abs(options.ftol_abs);
    opt.set_maxeval(options.max_evaluations);
    opt.set_min_objective(NloptObjective, &state);
    nlopt::srand(static_cast<unsigned long>(options.seed));
    const nlopt::result r = opt.optimize(x, f_nlopt);
    result.success = true;
    result.termination = TerminationText(r);
  } catch (const nlopt::roundoff_limited&) {
    result.termination = "roundoff limited";
  } catch (const nlopt::forced_stop&) {
    if (state.cap_reached) {
      result.success = true;
      result.termination = "max evaluations";
    } else {
      result.termination = "forced stop";
    }
  } catch (const std::invalid_argument& e) {
    if (state.error) std::rethrow_exception(state.error);
    throw ArgumentError(std::string("NloptMinimize: NLopt rejected the "
                                    "options: ") +
                        e.what());
  } catch (const std::runtime_error& e) {
    result.termination = std::string("failure: ") + e.what();
  }
  if (state.error) std::rethrow_exception(state.error);

  if (result.evaluated.empty()) {
    result.x_best = x;
    result.f_best = f_nlopt;
    return result;
  }
  std::size_t best = 0;
  for (std::size_t i = 1; i < result.evaluated.size(); ++i) {
    if (result.evaluated[i].second < result.evaluated[best].second) best = i;
  }
  result.x_best = result.evaluated[best].first;
  result.f_best = result.evaluated[best].second;
  return result;
}

}  // namespace furrow
