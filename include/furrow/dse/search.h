#pragma once
/// @file
/// Searches for design-space exploration: a one-dimensional golden-section
/// search for unimodal costs (e.g. the thesis' tag spacing) and bounded
/// derivative-free minimisation in several dimensions through NLopt.
///
/// Both are free functions that evaluate a user cost f, record every
/// evaluation in order and return the best evaluated point. Both are
/// deterministic for given options (NLopt's stochastic CRS2 through `seed`).
/// NLopt stays behind src/; this header exposes no NLopt types.

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace furrow {

/// Options of GoldenSectionSearch.
struct GoldenSectionOptions {
  double lower = 0.0;  ///< Interval start, finite.
  double upper = 1.0;  ///< Interval end, finite, > lower.
  /// Stop when the bracket is this narrow (> 0), in x units.
  double tolerance = 1e-3;
  int max_evaluations = 100;  ///< Hard cap on evaluations of f (>= 3).
  /// Which way a tie f(c) == f(d) moves the bracket: true keeps [c, b]
  /// (the larger x wins among equals: a plateau of equally good costs is
  /// left to its right end), false keeps [a, d] (a plateau is treated as
  /// lying right of the minimum, as for a cost that is flat where
  /// everything fails). x_best's ties follow the same rule.
  bool ties_prefer_larger = true;

  /// True if the options are usable. Otherwise false and, if error is not
  /// null, *error names the field, its value and what was expected, e.g.
  /// "upper = 1, expected > lower = 2".
  bool IsValid(std::string* error) const;
};

/// Outcome of GoldenSectionSearch.
struct GoldenSectionResult {
  /// Evaluated point with the lowest f (ties: the larger x, or the smaller
  /// with ties_prefer_larger = false). NaN values of f
  /// are never best unless every value is NaN.
  double x_best = 0.0;
  double f_best = 0.0;     ///< f(x_best).
  int evaluations = 0;     ///< Calls of f; == evaluated.size().
  bool converged = false;  ///< Final bracket width <= tolerance.
  /// (x, f(x)) in evaluation order.
  std::vector<std::pair<double, double>> evaluated;
  std::string message;  ///< Why it stopped, with the bracket width.
};

/// Golden-section search for the minimum of a unimodal f on [lower, upper].
///
/// With r = (sqrt(5) - 1) / 2 and the bracket [a, b] = [lower, upper], the
/// interior points are c = b - r (b - a) and d = a + r (b - a). Each
/// iteration compares f(c) and f(d):
///   f(c) <  f(d): [a, b] <- [a, d], the old c becomes the new d;
///   f(c) >= f(d): [a, b] <- [c, b], the old d becomes the new c;
/// so each iteration costs one new evaluation and shrinks the bracket by r.
/// After n >= 2 evaluations the bracket has width (upper - lower) r^(n-1);
/// the search makes exactly GoldenSectionEvaluations(options) evaluations.
///
/// Ties f(c) == f(d) keep the right-hand bracket [c, b] by default, so
/// among equal costs the largest x wins (for the thesis' whole-row feeding
/// cost the largest spacing among equals is wanted); a plateau is then
/// treated as if the minimum lay to its right. With ties_prefer_larger =
/// false they keep [a, d] instead. NaN compares as not less (and, with
/// ties_prefer_larger = false, as not greater), so it moves the bracket
/// right (left).
///
/// Only interior points are evaluated, never lower or upper themselves: a
/// minimum at an end is approached to within the final bracket width.
/// x_best is the best of all evaluated points; for a unimodal f the true
/// minimiser lies within the final bracket width of it.
///
/// Throws ArgumentError (furrow/core/error.h) naming the field and value if
/// the options are invalid. Exceptions thrown by f propagate unchanged.
GoldenSectionResult GoldenSectionSearch(const std::function<double(double)>& f,
                                        const GoldenSectionOptions& options);

/// Number of evaluations GoldenSectionSearch makes for these options (for
/// progress estimates): the smallest n >= 2 with
/// (upper - lower) r^(n-1) <= tolerance, capped at max_evaluations.
/// Independent of f. Throws ArgumentError if the options are invalid.
int GoldenSectionEvaluations(const GoldenSectionOptions& options);

/// Derivative-free bounded NLopt algorithms. Local: BOBYQA (quadratic
/// models), Sbplx (subspace Nelder-Mead), Nelder-Mead, COBYLA (linear
/// approximations). Global: DIRECT, DIRECT-L (locally biased DIRECT) and
/// CRS2 with local mutation (stochastic).
enum class NloptAlgorithm {
  kBobyqa,      ///< NLOPT_LN_BOBYQA, local.
  kSbplx,       ///< NLOPT_LN_SBPLX, local.
  kNelderMead,  ///< NLOPT_LN_NELDERMEAD, local.
  kCobyla,      ///< NLOPT_LN_COBYLA, local.
  kDirect,      ///< NLOPT_GN_DIRECT, global.
  kDirectL,     ///< NLOPT_GN_DIRECT_L, global.
  kCrs2,        ///< NLOPT_GN_CRS2_LM, global, stochastic.
};

/// Parses "bobyqa", "sbplx", "neldermead", "cobyla", "direct", "direct_l",
/// "crs2" (exact, lower case); nullopt otherwise.
std::optional<NloptAlgorithm> ParseNloptAlgorithm(const std::string& name);

/// The name ParseNloptAlgorithm accepts for a, e.g. "direct_l".
const char* NloptAlgorithmName(NloptAlgorithm a);

/// True for the global methods DIRECT, DIRECT-L and CRS2.
bool IsGlobal(NloptAlgorithm a);

/// Options of NloptMinimize.
struct NloptOptions {
  NloptAlgorithm algorithm = NloptAlgorithm::kBobyqa;  ///< Method.
  std::vector<double> lower;  ///< Lower bounds, finite, size >= 1.
  std::vector<double> upper;  ///< Upper bounds, finite, same size, > lower.
  /// Start point, inside the bounds; empty = box centre. Global methods
  /// always start from the box centre (a non-empty initial is still checked).
  std::vector<double> initial;
  double xtol_rel = 1e-4;     ///< Relative x tolerance (>= 0; 0 = off).
  double ftol_abs = 0.0;      ///< Absolute f tolerance (>= 0; 0 = off).
  int max_evaluations = 200;  ///< Hard cap on calls of f (>= 1).
  /// Finite value handed to NLopt in place of NaN/inf returned by f (a
  /// failed run). A local method started where every run fails sees a flat
  /// plateau and stops there (typically "xtol reached").
  double nonfinite_value = 1e10;
  /// Seed of NLopt's random generator (nlopt::srand), set before every run;
  /// only CRS2 draws from it. The generator is NLopt-global state, so
  /// concurrent CRS2 runs in one process are not reproducible.
  std::uint64_t seed = 1;

  /// True if the options are usable. Otherwise false and, if error is not
  /// null, *error names the field (with its index for vectors), its value
  /// and what was expected, e.g. "upper[1] = 0, expected > lower[1] = 1".
  bool IsValid(std::string* error) const;
};

/// Outcome of NloptMinimize.
struct NloptResult {
  /// Evaluated point with the lowest (replaced) value; the first on ties.
  std::vector<double> x_best;
  double f_best = 0.0;  ///< Value at x_best (after nonfinite replacement).
  int evaluations = 0;  ///< Calls of f; == evaluated.size().
  int nonfinite = 0;    ///< Values of f that were NaN/inf and replaced.
  /// NLopt finished with a positive result code (stopval, ftol, xtol or
  /// max evaluations reached). False for roundoff-limited, forced stop or
  /// failure. Not a statement that a minimum was found.
  bool success = false;
  /// Why it stopped: "success", "stopval reached", "ftol reached",
  /// "xtol reached", "max evaluations", "max time", "roundoff limited",
  /// "forced stop" or "failure: <NLopt message>".
  std::string termination;
  /// (x, value handed to NLopt) in evaluation order.
  std::vector<std::pair<std::vector<double>, double>> evaluated;
};

/// Minimises f over the box [lower, upper] with the chosen NLopt algorithm.
///
/// Bounds are always set; local methods start from `initial` (or the box
/// centre) with initial step 0.1 (upper_i - lower_i) per coordinate. Stops on
/// xtol_rel, ftol_abs or max_evaluations; f is never called more than
/// max_evaluations times (CRS2's initial population is cut short if needed,
/// reported as "max evaluations"). A NaN/inf value of f is replaced by
/// nonfinite_value and counted. x_best/f_best are the best evaluated point,
/// not merely NLopt's returned point.
///
/// Throws ArgumentError if the options are invalid (message as IsValid) or
/// NLopt rejects them. If f throws, NLopt is stopped, f is not called
/// again and the original exception is rethrown.
NloptResult NloptMinimize(
    const std::function<double(const std::vector<double>&)>& f,
    const NloptOptions& options);

}  // namespace furrow
