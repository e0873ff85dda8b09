#pragma once
/// @file
/// The controller contract over LCM: converters between the contract structs
/// (core/contract.h, and the controller's MissionReport and HealthWarning)
/// and the messages of lcmtypes/*.lcm (package furrow_lcm), each derived
/// from the message's one field list (message_fields.h), and the two halves that stream a Monitored part by part: a
/// MonitoredPublisher on the sender (sends only what changed) and a
/// MonitoredAssembler on the receiver (rebuilds the Monitored).
///
/// Exactness contract (what makes a remote controller's decisions
/// bit-identical to the simulated one's):
/// - Every field of a contract struct is carried exactly: `TimeNs` times as
///   int64 nanoseconds (stamp_ns, edge_ns, report_ns, t_ns), `long` and
///   int64 counters as int64, `int` as int32, `bool` as boolean, and doubles
///   as IEEE doubles, bit for bit (negative zero, infinities, subnormals and
///   NaN payloads included). So FromMessage(ToMessage(x)) == x for every part.
/// - `utime` (microseconds, floor of now_ns / 1000) only says when a message
///   was published; it is not part of any contract struct.
/// - Vision: only landmarks[0, count) travel; the receiver's slots from
///   count on are LandmarkObservation{}. A sender fills a frame from a
///   default VisionMeasurement (as sensors::VisionSensor does), so its unused
///   slots are default too. A frame with count outside [0, kCapacity] is
///   rejected by FromMessage.
/// - Tag edges travel one by one (tag_edge_t) with their running number
///   `index` (edge k, from 0, is the one appended when TagEdges::total was
///   k). The ring is append-only within a run.
/// - Streaming: start both sides from Monitored{} (Reset()). For every
///   snapshot s_i the publisher sends the parts that differ from s_(i-1)
///   (any field: seq, valid, stamp or value, doubles by bit pattern) and
///   the edges new since s_(i-1); after the receiver has applied exactly
///   those messages, in order, its Monitored equals s_i bit for bit
///   (SameBits, hence also operator==). Edges a sender's ring overwrote before
///   they were published (more than kCapacity new edges between two snapshots)
///   are lost to both sides alike, so the rings still agree. A lost message
///   breaks the guarantee until that part is sent again (for tag edges, the
///   ring slots of the missed edges stay stale; missed_edges() counts them).
/// - event_t strings are C strings on the wire: no embedded NUL characters.

#include <cstdint>
#include <furrow_lcm/arm_t.hpp>
#include <furrow_lcm/command_t.hpp>
#include <furrow_lcm/control_tick_t.hpp>
#include <furrow_lcm/encoders_t.hpp>
#include <furrow_lcm/estimator_state_t.hpp>
#include <furrow_lcm/event_t.hpp>
#include <furrow_lcm/gnss_t.hpp>
#include <furrow_lcm/imu_t.hpp>
#include <furrow_lcm/landmark_t.hpp>
#include <furrow_lcm/pose_t.hpp>
#include <furrow_lcm/radius_t.hpp>
#include <furrow_lcm/tag_edge_t.hpp>
#include <furrow_lcm/vehicle_state_t.hpp>
#include <furrow_lcm/vision_t.hpp>
#include <string>
#include <utility>

#include "furrow/core/contract.h"
#include "furrow/core/health_warning.h"
#include "furrow/core/mission_report.h"
#include "furrow/core/time.h"
#include "furrow/lcm/message_fields.h"

namespace furrow {

/// The channel of each message type. The defaults are Furrow's standard
/// names; WithPrefix() separates several robots on one network.
struct ContractChannels {
  std::string pose = "FURROW_POSE";          ///< pose_t
  std::string gnss = "FURROW_GNSS";          ///< gnss_t
  std::string imu = "FURROW_IMU";            ///< imu_t
  std::string encoders = "FURROW_ENCODERS";  ///< encoders_t
  std::string tag_edge = "FURROW_TAG_EDGE";  ///< tag_edge_t
  std::string vision = "FURROW_VISION";      ///< vision_t
  std::string radius = "FURROW_RADIUS";      ///< radius_t
  std::string arm = "FURROW_ARM";            ///< arm_t
  std::string command = "FURROW_COMMAND";    ///< command_t
  std::string state = "FURROW_STATE";        ///< vehicle_state_t (sim only)
  std::string estimate = "FURROW_ESTIMATE";  ///< estimator_state_t
  std::string event = "FURROW_EVENT";        ///< event_t
  std::string tick = "FURROW_TICK";          ///< control_tick_t

  /// The default names with `prefix` in front of each ("R1_" gives
  /// "R1_FURROW_POSE", ...).
  static ContractChannels WithPrefix(const std::string& prefix);
};

/// Calls f(channel, Msg{}) for each monitored part: its channel in
/// `channels` and a default message of its type (pose_t, gnss_t, imu_t,
/// encoders_t, tag_edge_t, vision_t, radius_t, arm_t, in publishing
/// order). The one
/// list of the monitored channels and their types, for subscribers and log
/// readers.
template <class F>
void ForEachMonitoredChannel(const ContractChannels& channels, F&& f) {
  f(channels.pose, furrow_lcm::pose_t{});
  f(channels.gnss, furrow_lcm::gnss_t{});
  f(channels.imu, furrow_lcm::imu_t{});
  f(channels.encoders, furrow_lcm::encoders_t{});
  f(channels.tag_edge, furrow_lcm::tag_edge_t{});
  f(channels.vision, furrow_lcm::vision_t{});
  f(channels.radius, furrow_lcm::radius_t{});
  f(channels.arm, furrow_lcm::arm_t{});
}

/// Microseconds for a message's utime: floor(t_ns / 1000).
constexpr std::int64_t UtimeFromNs(TimeNs t_ns) {
  return t_ns >= 0 ? t_ns / 1000 : -((-(t_ns + 1)) / 1000) - 1;
}

// ---- monitored parts (utime = UtimeFromNs(now_ns)) --------------------------

/// PoseMeasurement <-> pose_t.
furrow_lcm::pose_t ToMessage(const PoseMeasurement& m, TimeNs now_ns);
/// Overwrites *out with the message's fields; always true.
bool FromMessage(const furrow_lcm::pose_t& msg, PoseMeasurement* out);

/// GnssMeasurement <-> gnss_t.
furrow_lcm::gnss_t ToMessage(const GnssMeasurement& m, TimeNs now_ns);
bool FromMessage(const furrow_lcm::gnss_t& msg, GnssMeasurement* out);

/// ImuMeasurement <-> imu_t.
furrow_lcm::imu_t ToMessage(const ImuMeasurement& m, TimeNs now_ns);
bool FromMessage(const furrow_lcm::imu_t& msg, ImuMeasurement* out);

/// EncoderMeasurement <-> encoders_t.
furrow_lcm::encoders_t ToMessage(const EncoderMeasurement& m, TimeNs now_ns);
bool FromMessage(const furrow_lcm::encoders_t& msg, EncoderMeasurement* out);

/// One tag edge with its running number `index` <-> tag_edge_t (the index
/// is the message's, not the TagEdge's; see MonitoredAssembler).
furrow_lcm::tag_edge_t ToMessage(const TagEdge& e, long index, TimeNs now_ns);
bool FromMessage(const furrow_lcm::tag_edge_t& msg, TagEdge* out);

/// VisionMeasurement <-> vision_t: landmarks[0, count) as a variable-length
/// array. The out-parameter form reuses the message's capacity (no heap
/// allocation once it has held kCapacity landmarks).
furrow_lcm::vision_t ToMessage(const VisionMeasurement& m, TimeNs now_ns);
void ToMessage(const VisionMeasurement& m, TimeNs now_ns,
               furrow_lcm::vision_t* out);
/// False (and *out untouched) when count is outside [0, kCapacity] or does
/// not match the array's length; slots from count on become default.
bool FromMessage(const furrow_lcm::vision_t& msg, VisionMeasurement* out);

/// RadiusMeasurement <-> radius_t.
furrow_lcm::radius_t ToMessage(const RadiusMeasurement& m, TimeNs now_ns);
bool FromMessage(const furrow_lcm::radius_t& msg, RadiusMeasurement* out);

/// ArmMeasurement <-> arm_t.
furrow_lcm::arm_t ToMessage(const ArmMeasurement& m, TimeNs now_ns);
bool FromMessage(const furrow_lcm::arm_t& msg, ArmMeasurement* out);

// ---- commands and lockstep ticks --------------------------------------------

/// Controlled <-> command_t: the commands a controller wrote at control
/// tick `tick`, instant t_ns (utime = UtimeFromNs(t_ns)); `done` says the
/// controller's mission is over.
furrow_lcm::command_t ToMessage(const Controlled& c, long tick, TimeNs t_ns,
                                bool done = false);
/// Overwrites *out with the commands; always true. The tick and instant are
/// msg.tick and msg.t_ns.
bool FromMessage(const furrow_lcm::command_t& msg, Controlled* out);

/// The end of control instant number `tick` at t_ns (lockstep simulation).
furrow_lcm::control_tick_t MakeControlTick(long tick, TimeNs t_ns);

// ---- estimator state and events ---------------------------------------------

/// MissionReport <-> estimator_state_t: the report's estimate at instant
/// t_ns (the message's t_ns; a report has no time of its own), utime =
/// UtimeFromNs(now_ns). radius_mode takes estimator_state_t::RADIUS_* and
/// feeding_phase FEEDING_* (the orders of furrow::RadiusMode and
/// furrow::FeedingPhase); both narrow to int8 (values outside [-128, 127]
/// become -1). Without has_feeding, feeding_phase and next_target are -1.
furrow_lcm::estimator_state_t ToMessage(const MissionReport& r, TimeNs t_ns,
                                        TimeNs now_ns);
/// Sets the estimate's fields of *out from the message, and has_estimate.
/// A feeding_phase >= 0 sets has_feeding, the phase and next_target (a
/// negative one as 0); a negative one clears has_feeding and keeps the
/// phase and next_target. *t_ns, unless null, gets the estimate's instant.
/// Always true.
bool FromMessage(const furrow_lcm::estimator_state_t& msg, MissionReport* out,
                 TimeNs* t_ns = nullptr);

/// HealthWarning <-> event_t: kind "reader_missing", "tag_misplaced" or
/// "tag_unread" (HealthWarningKindName), text the warning's message, with
/// its instant, reader, tag and value.
furrow_lcm::event_t ToMessage(const HealthWarning& w, TimeNs now_ns);
/// False, and *out untouched, when msg.kind is no reader-health kind (a
/// watchdog event: see MakeEvent).
bool FromMessage(const furrow_lcm::event_t& msg, HealthWarning* out);

/// An event that is no reader-health warning (the watchdog's
/// "watchdog_stop" and "watchdog_resume"): raised at t_ns with its kind,
/// text and value, reader and tag -1, utime = UtimeFromNs(now_ns).
furrow_lcm::event_t MakeEvent(TimeNs t_ns, const std::string& kind,
                              const std::string& text, double value,
                              TimeNs now_ns);

// ---- streaming a Monitored
// ---------------------------------------------------

/// Which parts of a Monitored changed between two snapshots.
struct MonitoredChanges {
  bool pose = false, gnss = false, imu = false, encoders = false;
  bool vision = false, radius = false, arm = false;
  long first_edge = 0;  ///< New tag edges are numbers [first_edge, end_edge).
  long end_edge = 0;
  /// Messages these changes take (one per part, one per edge).
  int messages() const;
  bool any() const { return messages() > 0; }
};

/// operator== with every double compared by its bit pattern (so -0.0 and
/// 0.0 differ, and a NaN equals itself): the equality that the exactness
/// contract promises.
bool SameBits(const Monitored& a, const Monitored& b);

/// The parts of `cur` that differ from `prev` in any field, doubles by bit
/// pattern (so a changed seq, valid flag, stamp, value or the sign of a
/// zero all count), and the tag edges numbered
/// from prev.tags.total (or cur.tags.total - kCapacity, if later: older ones
/// are no longer in the ring) to cur.tags.total. No edges when the total did
/// not grow.
MonitoredChanges ChangedParts(const Monitored& prev, const Monitored& cur);

/// Sender side: remembers the last Monitored it published and, for each new
/// snapshot, hands the messages of what changed to a sink.
class MonitoredPublisher {
 public:
  explicit MonitoredPublisher(ContractChannels channels = {})
      : channels_(std::move(channels)) {}

  /// Calls sink(const std::string& channel, const Msg& msg) for each
  /// changed part of `cur` since the last call (or since Reset()), in the
  /// order pose, gnss, imu, encoders, tag edges (by index), vision, radius,
  /// arm, all with utime = UtimeFromNs(now_ns); then remembers `cur`.
  /// Returns the number of messages. A lockstep simulator sends
  /// MakeControlTick() after.
  template <class Sink>
  int Publish(const Monitored& cur, TimeNs now_ns, Sink&& sink);

  /// Forgets what was published: the next Publish() sends every part that
  /// differs from Monitored{} (pair it with MonitoredAssembler::Reset()).
  void Reset() { last_ = Monitored{}; }
  const Monitored& last() const { return last_; }
  const ContractChannels& channels() const { return channels_; }

 private:
  ContractChannels channels_;
  Monitored last_;
  furrow_lcm::vision_t vision_msg_{};  // reused: no allocation per frame
};

/// Receiver side: applies decoded messages to a Monitored (see the file
/// comment for the guarantee). A scalar part is overwritten by each message
/// (last message wins); tag edges are appended by index: an index below the
/// next expected one (duplicate or out of order) is ignored and counted, an
/// index above it (lost edges) is accepted and the gap counted.
class MonitoredAssembler {
 public:
  /// Each returns true if the message was applied.
  bool Apply(const furrow_lcm::pose_t& msg);
  bool Apply(const furrow_lcm::gnss_t& msg);
  bool Apply(const furrow_lcm::imu_t& msg);
  bool Apply(const furrow_lcm::encoders_t& msg);
  bool Apply(const furrow_lcm::tag_edge_t& msg);
  bool Apply(const furrow_lcm::vision_t& msg);
  bool Apply(const furrow_lcm::radius_t& msg);
  bool Apply(const furrow_lcm::arm_t& msg);

  /// The assembled values.
  const Monitored& monitored() const { return m_; }
  /// Back to Monitored{} with the counters zeroed.
  void Reset() { *this = MonitoredAssembler{}; }

  long applied() const { return applied_; }
  /// Tag edges ignored: index below the next expected (duplicate, late), or
  /// negative.
  long ignored_edges() const { return ignored_edges_; }
  /// Tag edges skipped over by a jump in the index (never received).
  long missed_edges() const { return missed_edges_; }
  /// Messages rejected as invalid (a vision frame with a bad count).
  long rejected() const { return rejected_; }

 private:
  Monitored m_;
  long applied_ = 0, ignored_edges_ = 0, missed_edges_ = 0, rejected_ = 0;
};

// ---- implementation ---------------------------------------------------------

template <class Sink>
int MonitoredPublisher::Publish(const Monitored& cur, TimeNs now_ns,
                                Sink&& sink) {
  const MonitoredChanges ch = ChangedParts(last_, cur);
  int n = 0;
  if (ch.pose) {
    sink(channels_.pose, ToMessage(cur.pose, now_ns));
    ++n;
  }
  if (ch.gnss) {
    sink(channels_.gnss, ToMessage(cur.gnss, now_ns));
    ++n;
  }
  if (ch.imu) {
    sink(channels_.imu, ToMessage(cur.imu, now_ns));
    ++n;
  }
  if (ch.encoders) {
    sink(channels_.encoders, ToMessage(cur.encoders, now_ns));
    ++n;
  }
  for (long k = ch.first_edge; k < ch.end_edge; ++k) {
    sink(channels_.tag_edge, ToMessage(cur.tags.at(k), k, now_ns));
    ++n;
  }
  if (ch.vision) {
    ToMessage(cur.vision, now_ns, &vision_msg_);
    sink(channels_.vision,
         static_cast<const furrow_lcm::vision_t&>(vision_msg_));
    ++n;
  }
  if (ch.radius) {
    sink(channels_.radius, ToMessage(cur.radius, now_ns));
    ++n;
  }
  if (ch.arm) {
    sink(channels_.arm, ToMessage(cur.arm, now_ns));
    ++n;
  }
  last_ = cur;
  return n;
}

}  // namespace furrow
