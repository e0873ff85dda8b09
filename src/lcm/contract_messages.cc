#include "furrow/lcm/contract_messages.h"

#include <algorithm>
#include <cstddef>
#include <limits>
#include <type_traits>

namespace furrow {

// The contract's counters are `long`; the wire carries int64. Exactness
// needs the two to be the same width (LP64).
static_assert(sizeof(long) == sizeof(std::int64_t),
              "contract counters (long) must be 64-bit to travel exactly");
static_assert(std::is_same_v<TimeNs, std::int64_t>);
static_assert(sizeof(int) == sizeof(std::int32_t));

ContractChannels ContractChannels::WithPrefix(const std::string& prefix) {
  ContractChannels c;
  for (std::string* s :
       {&c.pose, &c.gnss, &c.imu, &c.encoders, &c.tag_edge, &c.vision,
        &c.radius, &c.arm, &c.command, &c.state, &c.estimate, &c.event,
        &c.tick}) {
    *s = prefix + *s;
  }
  return c;
}

// ---- monitored parts and commands -----------------------------------------
// Every converter is its message's field list (message_fields.h) applied by
// PartToMessage / PartFromMessage, with the fields that are no member of the
// part (utime, index, tick, t_ns, done) set from the arguments.

namespace {
template <class Msg>
Msg Stamped(const typename MessageFields<Msg>::Part& part, TimeNs now_ns) {
  Msg msg{};
  msg.utime = UtimeFromNs(now_ns);
  PartToMessage(part, &msg);
  return msg;
}
}  // namespace

furrow_lcm::pose_t ToMessage(const PoseMeasurement& m, TimeNs now_ns) {
  return Stamped<furrow_lcm::pose_t>(m, now_ns);
}

bool FromMessage(const furrow_lcm::pose_t& msg, PoseMeasurement* out) {
  PartFromMessage(msg, out);
  return true;
}

furrow_lcm::gnss_t ToMessage(const GnssMeasurement& m, TimeNs now_ns) {
  return Stamped<furrow_lcm::gnss_t>(m, now_ns);
}

bool FromMessage(const furrow_lcm::gnss_t& msg, GnssMeasurement* out) {
  PartFromMessage(msg, out);
  return true;
}

furrow_lcm::imu_t ToMessage(const ImuMeasurement& m, TimeNs now_ns) {
  return Stamped<furrow_lcm::imu_t>(m, now_ns);
}

bool FromMessage(const furrow_lcm::imu_t& msg, ImuMeasurement* out) {
  PartFromMessage(msg, out);
  return true;
}

furrow_lcm::encoders_t ToMessage(const EncoderMeasurement& m, TimeNs now_ns) {
  return Stamped<furrow_lcm::encoders_t>(m, now_ns);
}

bool FromMessage(const furrow_lcm::encoders_t& msg, EncoderMeasurement* out) {
  PartFromMessage(msg, out);
  return true;
}

furrow_lcm::tag_edge_t ToMessage(const TagEdge& e, long index, TimeNs now_ns) {
  furrow_lcm::tag_edge_t msg = Stamped<furrow_lcm::tag_edge_t>(e, now_ns);
  msg.index = index;
  return msg;
}

bool FromMessage(const furrow_lcm::tag_edge_t& msg, TagEdge* out) {
  PartFromMessage(msg, out);
  return true;
}

// A count outside the array cannot be sent as it is: the field list's
// Sequence clamps it, which keeps the message consistent (count ==
// landmarks.size()), and FromMessage of the result gives the clamped frame.
void ToMessage(const VisionMeasurement& m, TimeNs now_ns,
               furrow_lcm::vision_t* out) {
  out->utime = UtimeFromNs(now_ns);
  PartToMessage(m, out);
}

furrow_lcm::vision_t ToMessage(const VisionMeasurement& m, TimeNs now_ns) {
  furrow_lcm::vision_t msg{};
  ToMessage(m, now_ns, &msg);
  return msg;
}

bool FromMessage(const furrow_lcm::vision_t& msg, VisionMeasurement* out) {
  if (msg.count < 0 || msg.count > VisionMeasurement::kCapacity ||
      msg.landmarks.size() != static_cast<std::size_t>(msg.count)) {
    return false;
  }
  PartFromMessage(msg, out);
  return true;
}

furrow_lcm::radius_t ToMessage(const RadiusMeasurement& m, TimeNs now_ns) {
  return Stamped<furrow_lcm::radius_t>(m, now_ns);
}

bool FromMessage(const furrow_lcm::radius_t& msg, RadiusMeasurement* out) {
  PartFromMessage(msg, out);
  return true;
}

furrow_lcm::arm_t ToMessage(const ArmMeasurement& m, TimeNs now_ns) {
  return Stamped<furrow_lcm::arm_t>(m, now_ns);
}

bool FromMessage(const furrow_lcm::arm_t& msg, ArmMeasurement* out) {
  PartFromMessage(msg, out);
  return true;
}

furrow_lcm::command_t ToMessage(const Controlled& c, long tick, TimeNs t_ns,
                                bool done) {
  furrow_lcm::command_t msg = Stamped<furrow_lcm::command_t>(c, t_ns);
  msg.done = done;
  msg.tick = tick;
  msg.t_ns = t_ns;
  return msg;
}

bool FromMessage(const furrow_lcm::command_t& msg, Controlled* out) {
  PartFromMessage(msg, out);
  return true;
}

furrow_lcm::control_tick_t MakeControlTick(long tick, TimeNs t_ns) {
  furrow_lcm::control_tick_t msg{};
  msg.utime = UtimeFromNs(t_ns);
  msg.tick = tick;
  msg.t_ns = t_ns;
  return msg;
}

// ---- estimator state and events --------------------------------------------

furrow_lcm::estimator_state_t ToMessage(const MissionReport& r, TimeNs t_ns,
                                        TimeNs now_ns) {
  furrow_lcm::estimator_state_t msg =
      Stamped<furrow_lcm::estimator_state_t>(r, now_ns);
  msg.t_ns = t_ns;
  return msg;
}

bool FromMessage(const furrow_lcm::estimator_state_t& msg, MissionReport* out,
                 TimeNs* t_ns) {
  out->has_estimate = true;
  PartFromMessage(msg, out);
  if (t_ns != nullptr) *t_ns = msg.t_ns;
  return true;
}

furrow_lcm::event_t ToMessage(const HealthWarning& w, TimeNs now_ns) {
  return Stamped<furrow_lcm::event_t>(w, now_ns);
}

bool FromMessage(const furrow_lcm::event_t& msg, HealthWarning* out) {
  HealthWarning::Kind kind{};
  if (!ParseHealthWarningKind(msg.kind, &kind)) return false;
  PartFromMessage(msg, out);
  return true;
}

furrow_lcm::event_t MakeEvent(TimeNs t_ns, const std::string& kind,
                              const std::string& text, double value,
                              TimeNs now_ns) {
  furrow_lcm::event_t msg{};
  msg.utime = UtimeFromNs(now_ns);
  msg.t_ns = t_ns;
  msg.kind = kind;
  msg.text = text;
  msg.reader = -1;
  msg.tag_id = -1;
  msg.value = value;
  return msg;
}

// ---- streaming
// ---------------------------------------------------------------

int MonitoredChanges::messages() const {
  const long edges = end_edge > first_edge ? end_edge - first_edge : 0;
  return static_cast<int>(pose) + static_cast<int>(gnss) +
         static_cast<int>(imu) + static_cast<int>(encoders) +
         static_cast<int>(vision) + static_cast<int>(radius) +
         static_cast<int>(arm) +
         static_cast<int>(edges);
}

namespace {
// The ring in every slot, whether in use or not.
bool SameTags(const TagEdges& a, const TagEdges& b) {
  if (a.total != b.total) return false;
  for (std::size_t i = 0; i < a.ring.size(); ++i) {
    if (!SameFields<furrow_lcm::tag_edge_t>(a.ring[i], b.ring[i])) return false;
  }
  return true;
}
}  // namespace

bool SameBits(const Monitored& a, const Monitored& b) {
  return SameFields<furrow_lcm::pose_t>(a.pose, b.pose) &&
         SameFields<furrow_lcm::gnss_t>(a.gnss, b.gnss) &&
         SameFields<furrow_lcm::imu_t>(a.imu, b.imu) &&
         SameFields<furrow_lcm::encoders_t>(a.encoders, b.encoders) &&
         SameTags(a.tags, b.tags) &&
         SameFields<furrow_lcm::vision_t>(a.vision, b.vision) &&
         SameFields<furrow_lcm::radius_t>(a.radius, b.radius) &&
         SameFields<furrow_lcm::arm_t>(a.arm, b.arm);
}

MonitoredChanges ChangedParts(const Monitored& prev, const Monitored& cur) {
  MonitoredChanges c;
  c.pose = !SameFields<furrow_lcm::pose_t>(prev.pose, cur.pose);
  c.gnss = !SameFields<furrow_lcm::gnss_t>(prev.gnss, cur.gnss);
  c.imu = !SameFields<furrow_lcm::imu_t>(prev.imu, cur.imu);
  c.encoders = !SameFields<furrow_lcm::encoders_t>(prev.encoders, cur.encoders);
  c.vision = !SameFields<furrow_lcm::vision_t>(prev.vision, cur.vision);
  c.radius = !SameFields<furrow_lcm::radius_t>(prev.radius, cur.radius);
  c.arm = !SameFields<furrow_lcm::arm_t>(prev.arm, cur.arm);
  c.end_edge = cur.tags.total;
  c.first_edge =
      std::max(prev.tags.total, cur.tags.total - TagEdges::kCapacity);
  if (c.first_edge > c.end_edge) c.first_edge = c.end_edge;
  return c;
}

bool MonitoredAssembler::Apply(const furrow_lcm::pose_t& msg) {
  FromMessage(msg, &m_.pose);
  ++applied_;
  return true;
}

bool MonitoredAssembler::Apply(const furrow_lcm::gnss_t& msg) {
  FromMessage(msg, &m_.gnss);
  ++applied_;
  return true;
}

bool MonitoredAssembler::Apply(const furrow_lcm::imu_t& msg) {
  FromMessage(msg, &m_.imu);
  ++applied_;
  return true;
}

bool MonitoredAssembler::Apply(const furrow_lcm::encoders_t& msg) {
  FromMessage(msg, &m_.encoders);
  ++applied_;
  return true;
}

bool MonitoredAssembler::Apply(const furrow_lcm::tag_edge_t& msg) {
  const long next = m_.tags.total;
  if (msg.index < next || msg.index < 0 ||
      msg.index == std::numeric_limits<std::int64_t>::max()) {
    ++ignored_edges_;
    return false;
  }
  missed_edges_ += msg.index - next;
  TagEdge e;
  FromMessage(msg, &e);
  m_.tags.ring[static_cast<std::size_t>(msg.index % TagEdges::kCapacity)] = e;
  m_.tags.total = msg.index + 1;
  ++applied_;
  return true;
}

bool MonitoredAssembler::Apply(const furrow_lcm::vision_t& msg) {
  if (!FromMessage(msg, &m_.vision)) {
    ++rejected_;
    return false;
  }
  ++applied_;
  return true;
}

bool MonitoredAssembler::Apply(const furrow_lcm::radius_t& msg) {
  FromMessage(msg, &m_.radius);
  ++applied_;
  return true;
}

bool MonitoredAssembler::Apply(const furrow_lcm::arm_t& msg) {
  FromMessage(msg, &m_.arm);
  ++applied_;
  return true;
}

}  // namespace furrow
