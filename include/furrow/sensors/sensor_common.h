#pragma once
/// @file
/// What every sensor model shares: its sampling period, its latency (a
/// sample taken at t reaches the controllers at the first poll at or after
/// t + latency) and its dropout probability (a sample lost with that
/// probability), and a delay line that holds samples in flight without
/// allocating after construction.

#include <cmath>
#include <string>
#include <vector>

#include "furrow/core/error.h"
#include "furrow/core/time.h"
#include "furrow/core/validity.h"

namespace furrow {

/// Timing of a periodic sensor.
struct SensorTiming {
  TimeNs period_ns = 50 * kNsPerMs;  ///< > 0.
  TimeNs latency_ns = 0;             ///< >= 0.
  double dropout_probability = 0.0;  ///< In [0, 1).

  bool IsValid(std::string* error) const {
    if (!(period_ns > 0))
      return InvalidField(error, "period_s", DurationSeconds(period_ns), "> 0");
    if (!(latency_ns >= 0))
      return InvalidField(error, "latency_s", DurationSeconds(latency_ns),
                          ">= 0");
    if (!(dropout_probability >= 0.0 && dropout_probability < 1.0))
      return InvalidField(error, "dropout_probability", dropout_probability,
                          "in [0, 1)");
    return true;
  }
};

/// A fixed-capacity FIFO of timestamped samples for a sensor's latency.
template <typename Sample>
class DelayLine {
 public:
  /// Room for the samples taken within one latency, plus slack.
  DelayLine(TimeNs latency_ns, TimeNs period_ns)
      : buf_(static_cast<std::size_t>(
                 std::ceil(DurationSeconds(latency_ns) / DurationSeconds(period_ns))) + 4) {}

  void Push(TimeNs stamp, const Sample& s) {
    if (size_ == buf_.size()) Pop();  // cannot happen with the sizing above
    buf_[(head_ + size_) % buf_.size()] = {stamp, s};
    ++size_;
  }
  /// Pops and returns true for the newest sample with stamp <= t, dropping
  /// older ones; false if none is due.
  bool PopDue(TimeNs t, TimeNs* stamp, Sample* out) {
    bool got = false;
    while (size_ > 0 && buf_[head_].first <= t) {
      *stamp = buf_[head_].first;
      *out = buf_[head_].second;
      got = true;
      Pop();
    }
    return got;
  }

 private:
  void Pop() {
    head_ = (head_ + 1) % buf_.size();
    --size_;
  }
  std::vector<std::pair<TimeNs, Sample>> buf_;
  std::size_t head_ = 0, size_ = 0;
};

}  // namespace furrow
