#pragma once
/// @file
/// Tag readers (RFID, bar-code or QR alike) mounted at body positions (from
/// the chassis point, Plant::ReferencePose, which is fixed in the body even
/// when the CG moves as the payload drains), each
/// with a detection zone (an ellipse or a rectangle, axes along the body)
/// and a polling period. For reader r and tag j the zone function of the
/// tag's position (dx, dy) in the reader's frame,
///   ellipse:    g = sqrt((dx / a)^2 + (dy / b)^2) - 1
///   rectangle:  g = max(|dx| / a, |dy| / b) - 1,
/// is negative inside the zone, continuous, and zero on its edge: it is a
/// root function, so the integrator locates the instants a zone edge crosses a tag
/// (falling: the tag enters; rising: it leaves). Edges are held and
/// reported with their located times at the reader's next poll, as a real
/// reader reports them. A pass is missed (both its edges) with the miss
/// probability, decided at the entering edge from the reader's seeded
/// stream.

#include <cstdint>
#include <vector>

#include "furrow/core/contract.h"
#include "furrow/core/geometry.h"
#include "furrow/core/random.h"
#include "furrow/plant/plant.h"
#include "furrow/world/world.h"

namespace furrow {

enum class ZoneShape { kEllipse, kRectangle };

struct TagReaderParams {
  Vec2 mount_offset_m{0.0, 0.0};  ///< Zone centre in the body frame.
  ZoneShape shape = ZoneShape::kEllipse;
  double half_length_m = 0.05;    ///< a, along the body x axis, > 0.
  double half_width_m = 0.10;     ///< b, along the body y axis, > 0.
  TimeNs poll_period_ns = 20 * kNsPerMs;  ///< > 0.
  double miss_probability = 0.0;  ///< Per pass, in [0, 1).
};

/// All tag readers of a vehicle, over the tags of a world.
class TagReaders {
 public:
  TagReaders(std::vector<TagReaderParams> readers, std::vector<Tag> tags,
             std::uint64_t seed);

  int num_readers() const { return static_cast<int>(readers_.size()); }
  int num_roots() const {
    return static_cast<int>(readers_.size() * tags_.size());
  }
  /// Zone function of tag j for reader r at the chassis pose
  /// (Plant::ReferencePose: the zone centre is pose + R(yaw) mount_offset_m).
  double Zone(int r, int j, const Pose2& pose) const;
  /// All root functions (reader-major).
  void Roots(const Pose2& pose, double* g) const;
  /// A located crossing of root `index` (direction -1 entering, +1 leaving),
  /// with the plant's outputs there: the rear encoder counts are latched
  /// from the wheels' rotation (G_o counts per revolution).
  void OnCrossing(TimeNs t, int index, int direction, const PlantOutputs& y);
  /// G_o of the latched encoder counts (default 1024).
  void set_counts_per_revolution(int g) { counts_per_rev_ = g; }
  /// Reader r's poll: moves its held edges into *out's ring, in order.
  void Poll(int r, TimeNs t, TagEdges* out);

  const std::vector<TagReaderParams>& readers() const { return readers_; }
  /// Passes missed so far, per reader.
  const std::vector<long>& missed() const { return missed_; }

 private:
  std::vector<TagReaderParams> readers_;
  std::vector<Tag> tags_;
  std::vector<Random> rng_;
  std::vector<char> missing_;    // (reader, tag): this pass is missed
  std::vector<TagEdge> pending_; // fixed capacity
  std::size_t pending_count_ = 0;
  std::vector<long> missed_;
  int counts_per_rev_ = 1024;
};

}  // namespace furrow
