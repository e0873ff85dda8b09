#pragma once
/// @file
/// Real-time pacing: holds a sequence of simulated instants to the wall
/// clock at a chosen real-time factor (software-in-the-loop runs, runs that
/// publish on LCM to a live viewer, the deployable controller process).
///
/// Contract (pinned by test/sim/realtime_pacer_test.cc):
///   - Deadlines are absolute. After Start(t0), instant t is due at
///       deadline(t) = wall_start + (t - t0) / realtime_factor
///     (rounded to the nanosecond). WaitUntil(t) sleeps until that wall time
///     (a sleep_until on the clock, never an accumulation of sleep
///     durations), then returns the lateness
///       lateness = max(0, now_after_wake - deadline(t)).
///   - A late instant is not caught up by skipping: it runs late, and the
///     instants after it keep their own deadlines, so the run
///     re-synchronises as soon as the work allows.
///   - An instant later than deadline_tolerance_s is a missed deadline.
///   - Statistics need no heap memory: the lateness histogram and the ring
///     of (wall, sim) samples are fixed-size members, so a pacer can be
///     built at set-up and used in an allocation-free loop.

#include <array>
#include <cstdint>
#include <string>

#include "furrow/core/time.h"

namespace furrow {

/// The monotonic wall clock a pacer reads and sleeps on. Injectable, so that
/// tests drive a pacer with a fake clock exactly (no timing dependence).
class PacerClock {
 public:
  virtual ~PacerClock() = default;
  /// Monotonic time in nanoseconds since an arbitrary, fixed epoch.
  virtual std::int64_t NowNs() = 0;
  /// Blocks until NowNs() >= wall_ns (returns at once if it already is).
  virtual void SleepUntilNs(std::int64_t wall_ns) = 0;
};

/// The production clock: std::chrono::steady_clock, sleeping with
/// std::this_thread::sleep_until on an absolute time point.
class SteadyPacerClock final : public PacerClock {
 public:
  std::int64_t NowNs() override;
  void SleepUntilNs(std::int64_t wall_ns) override;
  /// A process-wide instance (the clock is stateless).
  static SteadyPacerClock* Instance();
};

/// Options of a RealtimePacer.
struct PacerOptions {
  /// Simulated seconds per wall-clock second: 1 real time, 2 twice as fast,
  /// 0.5 half speed. Finite, > 0.
  double realtime_factor = 1.0;
  /// Lateness above this is a missed deadline, seconds. Finite, > 0.
  double deadline_tolerance_s = 1e-3;
  /// Wall-clock length of the sliding window of the achieved real-time
  /// factor, seconds. Finite, > 0.
  double window_s = 5.0;

  /// False, with the field, its value and what was expected in `error`,
  /// when an option is out of range.
  bool IsValid(std::string* error) const;
};

/// Lateness distribution in a fixed log-spaced histogram (no heap memory).
/// Bins: [0, 1 us); then kBinsPerDecade bins per decade from 1 us to 100 s,
/// bin i covering [1 us * 10^((i-1)/50), 1 us * 10^(i/50)); then
/// [100 s, max]. A quantile is interpolated linearly within the bin holding
/// the nearest-rank sample (rank ceil(p n)), and clamped to the maximum.
/// Resolution: one bin, that is within a factor 10^(1/50) (4.7 %) of the
/// exact nearest-rank quantile in [1 us, 100 s); within 1 us below 1 us;
/// between 100 s and the maximum above 100 s. The maximum is exact.
class LatenessHistogram {
 public:
  static constexpr int kBinsPerDecade = 50;
  static constexpr int kDecades = 8;  ///< 1 us to 100 s.
  static constexpr int kLogBins = kBinsPerDecade * kDecades;
  static constexpr int kNumBins = kLogBins + 2;  ///< With under-, overflow.
  static constexpr std::int64_t kLowestEdgeNs = 1000;  ///< 1 us.

  /// Adds one lateness (negative values count as 0).
  void Add(std::int64_t lateness_ns);
  /// Empties the histogram.
  void Clear();
  long count() const { return count_; }
  std::int64_t max_ns() const { return max_ns_; }
  /// Mean lateness, seconds (exact; 0 when empty).
  double mean_s() const;
  /// The p-quantile (p in [0, 1], clamped), seconds, with the resolution
  /// above; 0 when empty.
  double QuantileS(double p) const;
  /// The bin a lateness falls in, 0 ... kNumBins - 1.
  static int BinOf(std::int64_t lateness_ns);
  /// Lower edge of bin i, nanoseconds (0 for bin 0).
  static double BinLowerNs(int i);

 private:
  std::array<long, kNumBins> counts_{};
  long count_ = 0;
  std::int64_t max_ns_ = 0;
  double sum_ns_ = 0.0;
};

/// What a pacer measured.
struct PacingStats {
  double target_factor = 0.0;         ///< PacerOptions::realtime_factor.
  double deadline_tolerance_s = 0.0;  ///< PacerOptions::deadline_tolerance_s.
  long instants = 0;                  ///< WaitUntil() calls.
  long missed_deadlines = 0;          ///< Instants later than the tolerance.
  double lateness_mean_s = 0.0;       ///< Exact.
  double lateness_p50_s = 0.0;        ///< Within 4.7 % (LatenessHistogram).
  double lateness_p99_s = 0.0;        ///< Within 4.7 % (LatenessHistogram).
  double lateness_max_s = 0.0;        ///< Exact.
  /// Length of the sliding window, seconds of wall time.
  double window_s = 0.0;
  /// Achieved factor over the last window: simulated over wall time
  /// between the last instant and the newest ring sample at least window_s
  /// older. A run shorter than one window has one window, the whole run.
  double window_factor = 0.0;
  /// Smallest window_factor over the run (windows evaluated every
  /// window_s / RealtimePacer::kWindowSlots of wall time, and at the end).
  double window_factor_min = 0.0;
  /// Achieved factor over the whole run: (t_last - t0) / (wall_last -
  /// wall_start), 0 before any wall time has passed.
  double achieved_factor = 0.0;
  double paced_wall_s = 0.0;  ///< Wall time from Start() to the last wake.

  /// One line: target, lateness percentiles, misses, achieved factors.
  std::string BriefReport() const;
};

/// Paces instants to the wall clock (see the file comment for the
/// contract). Usage: Start(t0) once, then WaitUntil(t) before the work of
/// each instant t, in non-decreasing t. Neither allocates.
class RealtimePacer {
 public:
  /// Samples of the sliding window per window length.
  static constexpr int kWindowSlots = 50;

  /// Throws ArgumentError for invalid options. `clock` is kept by pointer
  /// and must outlive the pacer; nullptr means SteadyPacerClock.
  explicit RealtimePacer(const PacerOptions& options,
                         PacerClock* clock = nullptr);

  /// Starts pacing: simulated time t0_ns corresponds to the wall clock now.
  /// Calling it again restarts (and clears the statistics).
  void Start(TimeNs t0_ns);
  /// Sleeps until deadline(t_ns), then records and returns the lateness in
  /// nanoseconds (>= 0). Throws ArgumentError before Start().
  std::int64_t WaitUntil(TimeNs t_ns);
  /// The wall-clock deadline of simulated time t_ns (in the clock's ns).
  std::int64_t DeadlineNs(TimeNs t_ns) const;
  /// The statistics so far.
  PacingStats Stats() const;

  bool started() const { return started_; }
  const PacerOptions& options() const { return options_; }
  const LatenessHistogram& histogram() const { return histogram_; }

 private:
  struct Sample {
    std::int64_t wall_ns;
    TimeNs sim_ns;
  };
  // Factor between the latest sample and the newest ring sample at least a
  // window older; false if there is none.
  bool WindowFactor(const Sample& latest, double* factor) const;
  void Record(std::int64_t wall_ns, TimeNs sim_ns);

  PacerOptions options_;
  PacerClock* clock_;
  std::int64_t tolerance_ns_ = 0;
  std::int64_t window_ns_ = 0;
  std::int64_t slot_ns_ = 0;
  bool started_ = false;
  std::int64_t wall_start_ns_ = 0;
  TimeNs t0_ns_ = 0;
  long missed_ = 0;
  LatenessHistogram histogram_;
  // Ring of (wall, sim) samples at least slot_ns_ apart: full, it spans at
  // least one window.
  std::array<Sample, kWindowSlots + 1> ring_{};
  int ring_head_ = 0;  // index of the oldest sample
  int ring_size_ = 0;
  Sample latest_{0, 0};
  double window_min_ = 0.0;
  bool have_window_ = false;
};

}  // namespace furrow
