#include "furrow/sim/realtime_pacer.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <thread>

#include "furrow/core/error.h"
#include "furrow/core/validity.h"

namespace furrow {
namespace {

// Lower edges of the histogram's bins in ns: 0, then 1 us * 10^(k / 50) for
// k = 0 ... kLogBins (the last one, 100 s, starts the overflow bin). Built
// once, in static storage.
const std::array<double, LatenessHistogram::kNumBins>& BinEdges() {
  static const std::array<double, LatenessHistogram::kNumBins> edges = [] {
    std::array<double, LatenessHistogram::kNumBins> e{};
    e[0] = 0.0;
    for (int k = 0; k <= LatenessHistogram::kLogBins; ++k) {
      const int decade = k / LatenessHistogram::kBinsPerDecade;
      const int rest = k % LatenessHistogram::kBinsPerDecade;
      // Whole decades exactly; the rest by pow.
      double v = static_cast<double>(LatenessHistogram::kLowestEdgeNs);
      for (int d = 0; d < decade; ++d) v *= 10.0;
      if (rest != 0) {
        v *= std::pow(10.0, static_cast<double>(rest) /
                                LatenessHistogram::kBinsPerDecade);
      }
      e[static_cast<std::size_t>(k) + 1] = v;
    }
    return e;
  }();
  return edges;
}

std::string Fmt(const char* format, double v) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), format, v);
  return buf;
}

bool CheckPositive(const char* field, double v, double max,
                   std::string* error) {
  if (std::isfinite(v) && v > 0.0 && v <= max) return true;
  return Invalid(error, std::string(field) + " = " + Fmt("%g", v) +
                            ", expected a finite number in (0, " + Fmt("%g", max) +
                            "]");
}

}  // namespace

// ---- clock ------------------------------------------------------------------

std::int64_t SteadyPacerClock::NowNs() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

void SteadyPacerClock::SleepUntilNs(std::int64_t wall_ns) {
  const std::chrono::steady_clock::time_point deadline(
      std::chrono::duration_cast<std::chrono::steady_clock::duration>(
          std::chrono::nanoseconds(wall_ns)));
  std::this_thread::sleep_until(deadline);
}

SteadyPacerClock* SteadyPacerClock::Instance() {
  static SteadyPacerClock clock;
  return &clock;
}

// ---- options ----------------------------------------------------------------

bool PacerOptions::IsValid(std::string* error) const {
  if (!CheckPositive("realtime_factor", realtime_factor, 1e9, error) ||
      !CheckPositive("deadline_tolerance_s", deadline_tolerance_s, 1e6,
                     error) ||
      !CheckPositive("window_s", window_s, 1e6, error)) {
    return false;
  }
  if (window_s < 1e-3) {
    return Invalid(error, "window_s = " + Fmt("%g", window_s) +
                              ", expected at least 0.001 s");
  }
  return true;
}

// ---- histogram --------------------------------------------------------------

int LatenessHistogram::BinOf(std::int64_t lateness_ns) {
  if (lateness_ns < kLowestEdgeNs) return 0;
  const auto& e = BinEdges();
  const double v = static_cast<double>(lateness_ns);
  int i =
      1 +
      static_cast<int>(std::floor(
          std::log10(v / static_cast<double>(kLowestEdgeNs)) * kBinsPerDecade));
  i = std::clamp(i, 1, kNumBins - 1);
  // Settle rounding at the edges against the table itself.
  while (i < kNumBins - 1 && v >= e[static_cast<std::size_t>(i) + 1]) ++i;
  while (i > 1 && v < e[static_cast<std::size_t>(i)]) --i;
  return i;
}

double LatenessHistogram::BinLowerNs(int i) {
  return BinEdges()[static_cast<std::size_t>(std::clamp(i, 0, kNumBins - 1))];
}

void LatenessHistogram::Add(std::int64_t lateness_ns) {
  if (lateness_ns < 0) lateness_ns = 0;
  ++counts_[static_cast<std::size_t>(BinOf(lateness_ns))];
  ++count_;
  sum_ns_ += static_cast<double>(lateness_ns);
  max_ns_ = std::max(max_ns_, lateness_ns);
}

void LatenessHistogram::Clear() {
  counts_.fill(0);
  count_ = 0;
  max_ns_ = 0;
  sum_ns_ = 0.0;
}

double LatenessHistogram::mean_s() const {
  return count_ > 0 ? sum_ns_ / static_cast<double>(count_) * 1e-9 : 0.0;
}

double LatenessHistogram::QuantileS(double p) const {
  if (count_ == 0) return 0.0;
  p = std::clamp(std::isnan(p) ? 0.0 : p, 0.0, 1.0);
  // Nearest rank, 1-based (the small allowance keeps 0.99 * 100 at 99).
  long k = static_cast<long>(std::ceil(p * static_cast<double>(count_) - 1e-9));
  k = std::clamp(k, 1L, count_);
  const double max_ns = static_cast<double>(max_ns_);
  long before = 0;
  for (int b = 0; b < kNumBins; ++b) {
    const long c = counts_[static_cast<std::size_t>(b)];
    if (c == 0) continue;
    if (before + c >= k) {
      const double lo = BinLowerNs(b);
      const double hi =
          b + 1 < kNumBins ? BinLowerNs(b + 1) : std::max(lo, max_ns);
      const double v = lo + (hi - lo) * static_cast<double>(k - before) /
                                static_cast<double>(c);
      return std::min(v, max_ns) * 1e-9;
    }
    before += c;
  }
  return max_ns * 1e-9;  // not reached: the counts add up to count_
}

// ---- stats ------------------------------------------------------------------

std::string PacingStats::BriefReport() const {
  char buf[512];
  std::snprintf(buf, sizeof(buf),
                "target x%g: %ld instants, %ld missed deadlines (> %g ms); "
                "lateness p50 %.3f ms, p99 %.3f ms, max %.3f ms; achieved "
                "x%.3f overall, x%.3f over the last %g s (min x%.3f)",
                target_factor, instants, missed_deadlines,
                deadline_tolerance_s * 1e3, lateness_p50_s * 1e3,
                lateness_p99_s * 1e3, lateness_max_s * 1e3, achieved_factor,
                window_factor, window_s, window_factor_min);
  return buf;
}

// ---- pacer ------------------------------------------------------------------

RealtimePacer::RealtimePacer(const PacerOptions& options, PacerClock* clock)
    : options_(options),
      clock_(clock != nullptr ? clock : SteadyPacerClock::Instance()) {
  std::string why;
  if (!options_.IsValid(&why)) throw ArgumentError("realtime pacer: " + why);
  tolerance_ns_ = FromSeconds(options_.deadline_tolerance_s);
  window_ns_ = std::max<std::int64_t>(1, FromSeconds(options_.window_s));
  slot_ns_ = std::max<std::int64_t>(1, window_ns_ / kWindowSlots);
}

void RealtimePacer::Start(TimeNs t0_ns) {
  wall_start_ns_ = clock_->NowNs();
  t0_ns_ = t0_ns;
  histogram_.Clear();
  missed_ = 0;
  latest_ = {wall_start_ns_, t0_ns};
  ring_[0] = latest_;
  ring_head_ = 0;
  ring_size_ = 1;
  window_min_ = 0.0;
  have_window_ = false;
  started_ = true;
}

std::int64_t RealtimePacer::DeadlineNs(TimeNs t_ns) const {
  // Absolute: from the start, never from the previous instant.
  double d = static_cast<double>(t_ns - t0_ns_) / options_.realtime_factor;
  d = std::clamp(d, -4e18, 4e18);
  return wall_start_ns_ + static_cast<std::int64_t>(std::llround(d));
}

std::int64_t RealtimePacer::WaitUntil(TimeNs t_ns) {
  if (!started_)
    throw ArgumentError("realtime pacer: WaitUntil() before Start()");
  const std::int64_t deadline = DeadlineNs(t_ns);
  std::int64_t now = clock_->NowNs();
  if (now < deadline) {
    clock_->SleepUntilNs(deadline);
    now = clock_->NowNs();
  }
  const std::int64_t late = std::max<std::int64_t>(0, now - deadline);
  histogram_.Add(late);
  if (late > tolerance_ns_) ++missed_;
  Record(now, t_ns);
  return late;
}

void RealtimePacer::Record(std::int64_t wall_ns, TimeNs sim_ns) {
  latest_ = {wall_ns, sim_ns};
  constexpr int kCap = kWindowSlots + 1;
  const Sample& newest =
      ring_[static_cast<std::size_t>((ring_head_ + ring_size_ - 1) % kCap)];
  if (wall_ns - newest.wall_ns < slot_ns_) return;
  if (ring_size_ < kCap) {
    ring_[static_cast<std::size_t>((ring_head_ + ring_size_) % kCap)] = latest_;
    ++ring_size_;
  } else {
    ring_[static_cast<std::size_t>(ring_head_)] = latest_;
    ring_head_ = (ring_head_ + 1) % kCap;
  }
  double f = 0.0;
  if (WindowFactor(latest_, &f)) {
    window_min_ = have_window_ ? std::min(window_min_, f) : f;
    have_window_ = true;
  }
}

bool RealtimePacer::WindowFactor(const Sample& latest, double* factor) const {
  constexpr int kCap = kWindowSlots + 1;
  for (int j = ring_size_ - 1; j >= 0; --j) {
    const Sample& s = ring_[static_cast<std::size_t>((ring_head_ + j) % kCap)];
    const std::int64_t dwall = latest.wall_ns - s.wall_ns;
    if (dwall >= window_ns_) {
      *factor = static_cast<double>(latest.sim_ns - s.sim_ns) /
                static_cast<double>(dwall);
      return true;
    }
  }
  return false;
}

PacingStats RealtimePacer::Stats() const {
  PacingStats s;
  s.target_factor = options_.realtime_factor;
  s.deadline_tolerance_s = options_.deadline_tolerance_s;
  s.instants = histogram_.count();
  s.missed_deadlines = missed_;
  s.lateness_mean_s = histogram_.mean_s();
  s.lateness_p50_s = histogram_.QuantileS(0.50);
  s.lateness_p99_s = histogram_.QuantileS(0.99);
  s.lateness_max_s = ToSeconds(histogram_.max_ns());
  s.window_s = options_.window_s;
  if (!started_) return s;
  const std::int64_t dwall = latest_.wall_ns - wall_start_ns_;
  s.paced_wall_s = ToSeconds(dwall);
  s.achieved_factor = dwall > 0 ? static_cast<double>(latest_.sim_ns - t0_ns_) /
                                      static_cast<double>(dwall)
                                : 0.0;
  double f = 0.0;
  if (WindowFactor(latest_, &f)) {
    s.window_factor = f;
    s.window_factor_min = have_window_ ? std::min(window_min_, f) : f;
  } else {
    // Shorter than one window: one window, the whole run.
    s.window_factor = s.achieved_factor;
    s.window_factor_min = s.achieved_factor;
  }
  return s;
}

}  // namespace furrow
