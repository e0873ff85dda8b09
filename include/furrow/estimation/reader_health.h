#pragma once
/// @file
/// Tag-reader health, judged on the vehicle's own estimate and map:
/// - a reader that misses N consecutive tags that another reader read;
/// - a tag whose observed position disagrees with the map by more than a
///   threshold (misplaced): the tag lies at the reader's zone centre midway
///   between its in and out edges, so its world position is the estimated
///   pose then composed with the reader's offset;
/// - a tag that no reader read over K consecutive passes (needs replacing).
/// A reader has passed a mapped tag when the tag, in the body frame of the
/// estimate, lies behind its zone (x < offset - half length - margin) within
/// its zone's width.

#include <string>
#include <vector>

#include "furrow/core/contract.h"
#include "furrow/core/geometry.h"
#include "furrow/core/health_warning.h"

namespace furrow {

struct HealthParams {
  int reader_miss_streak = 3;     ///< N.
  double misplaced_threshold_m = 0.25;
  int unread_passes = 1;          ///< K.
  double pass_margin_m = 0.15;

  friend bool operator==(const HealthParams&, const HealthParams&) = default;
};

/// A reader as the monitor knows it.
struct HealthReader {
  Vec2 offset_m;
  double half_length_m = 0.05, half_width_m = 0.1;
};

class ReaderHealth {
 public:
  ReaderHealth(const HealthParams& p, std::vector<HealthReader> readers,
               std::vector<std::pair<int, Vec2>> tags);
  /// Feeds one reported edge (in report order) with the estimate at the
  /// time it is processed and the current speed estimate.
  void OnEdge(const TagEdge& e, TimeNs now, const Pose2& estimate, double speed_mps);
  /// Checks which tags the readers have now passed.
  void Update(TimeNs now, const Pose2& estimate);
  const std::vector<HealthWarning>& warnings() const { return warnings_; }

 private:
  struct Cell {  // (reader, tag)
    bool read = false;
    bool passed = false;
    double in_s = -1.0;
  };
  HealthParams p_;
  std::vector<HealthReader> readers_;
  std::vector<std::pair<int, Vec2>> tags_;
  std::vector<Cell> cells_;
  std::vector<int> streak_;       // per reader
  std::vector<char> streak_warned_;
  std::vector<int> unread_;       // per tag
  std::vector<char> misplaced_warned_;
  std::vector<char> judged_;      // per tag: this pass has been judged
  std::vector<HealthWarning> warnings_;
};

}  // namespace furrow
