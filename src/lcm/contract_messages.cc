#include "furrow/lcm/contract_messages.h"

#include <algorithm>
#include <bit>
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
        &c.radius, &c.command, &c.state, &c.estimate, &c.event, &c.tick}) {
    *s = prefix + *s;
  }
  return c;
}

// ---- monitored parts
// ---------------------------------------------------------

furrow_lcm::pose_t ToMessage(const PoseMeasurement& m, TimeNs now_ns) {
  furrow_lcm::pose_t msg{};
  msg.utime = UtimeFromNs(now_ns);
  msg.stamp_ns = m.stamp_ns;
  msg.valid = m.valid;
  msg.x_m = m.x_m;
  msg.y_m = m.y_m;
  msg.yaw_rad = m.yaw_rad;
  return msg;
}

bool FromMessage(const furrow_lcm::pose_t& msg, PoseMeasurement* out) {
  out->stamp_ns = msg.stamp_ns;
  out->valid = msg.valid != 0;
  out->x_m = msg.x_m;
  out->y_m = msg.y_m;
  out->yaw_rad = msg.yaw_rad;
  return true;
}

furrow_lcm::gnss_t ToMessage(const GnssMeasurement& m, TimeNs now_ns) {
  furrow_lcm::gnss_t msg{};
  msg.utime = UtimeFromNs(now_ns);
  msg.stamp_ns = m.stamp_ns;
  msg.valid = m.valid;
  msg.seq = m.seq;
  msg.x_m = m.x_m;
  msg.y_m = m.y_m;
  return msg;
}

bool FromMessage(const furrow_lcm::gnss_t& msg, GnssMeasurement* out) {
  out->stamp_ns = msg.stamp_ns;
  out->valid = msg.valid != 0;
  out->seq = msg.seq;
  out->x_m = msg.x_m;
  out->y_m = msg.y_m;
  return true;
}

furrow_lcm::imu_t ToMessage(const ImuMeasurement& m, TimeNs now_ns) {
  furrow_lcm::imu_t msg{};
  msg.utime = UtimeFromNs(now_ns);
  msg.stamp_ns = m.stamp_ns;
  msg.valid = m.valid;
  msg.seq = m.seq;
  msg.yaw_rate_radps = m.yaw_rate_radps;
  msg.roll_rate_radps = m.roll_rate_radps;
  return msg;
}

bool FromMessage(const furrow_lcm::imu_t& msg, ImuMeasurement* out) {
  out->stamp_ns = msg.stamp_ns;
  out->valid = msg.valid != 0;
  out->seq = msg.seq;
  out->yaw_rate_radps = msg.yaw_rate_radps;
  out->roll_rate_radps = msg.roll_rate_radps;
  return true;
}

furrow_lcm::encoders_t ToMessage(const EncoderMeasurement& m, TimeNs now_ns) {
  furrow_lcm::encoders_t msg{};
  msg.utime = UtimeFromNs(now_ns);
  msg.stamp_ns = m.stamp_ns;
  msg.valid = m.valid;
  msg.seq = m.seq;
  msg.rear_left_count = m.rear_left_count;
  msg.rear_right_count = m.rear_right_count;
  msg.steer_left_rad = m.steer_left_rad;
  msg.steer_right_rad = m.steer_right_rad;
  return msg;
}

bool FromMessage(const furrow_lcm::encoders_t& msg, EncoderMeasurement* out) {
  out->stamp_ns = msg.stamp_ns;
  out->valid = msg.valid != 0;
  out->seq = msg.seq;
  out->rear_left_count = msg.rear_left_count;
  out->rear_right_count = msg.rear_right_count;
  out->steer_left_rad = msg.steer_left_rad;
  out->steer_right_rad = msg.steer_right_rad;
  return true;
}

furrow_lcm::tag_edge_t ToMessage(const TagEdge& e, long index, TimeNs now_ns) {
  furrow_lcm::tag_edge_t msg{};
  msg.utime = UtimeFromNs(now_ns);
  msg.index = index;
  msg.edge_ns = e.edge_ns;
  msg.report_ns = e.report_ns;
  msg.reader = e.reader;
  msg.tag_id = e.tag_id;
  msg.entering = e.entering;
  msg.rear_left_count = e.rear_left_count;
  msg.rear_right_count = e.rear_right_count;
  return msg;
}

bool FromMessage(const furrow_lcm::tag_edge_t& msg, TagEdge* out) {
  out->edge_ns = msg.edge_ns;
  out->report_ns = msg.report_ns;
  out->reader = msg.reader;
  out->tag_id = msg.tag_id;
  out->entering = msg.entering != 0;
  out->rear_left_count = msg.rear_left_count;
  out->rear_right_count = msg.rear_right_count;
  return true;
}

void ToMessage(const VisionMeasurement& m, TimeNs now_ns,
               furrow_lcm::vision_t* out) {
  out->utime = UtimeFromNs(now_ns);
  out->stamp_ns = m.stamp_ns;
  out->valid = m.valid;
  out->seq = m.seq;
  // A count outside the array cannot be sent as it is; clamping keeps the
  // message consistent (count == landmarks.size()) and FromMessage of the
  // result gives the clamped frame.
  const int n = std::clamp(m.count, 0, VisionMeasurement::kCapacity);
  out->count = n;
  out->landmarks.resize(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    const LandmarkObservation& l = m.landmarks[static_cast<std::size_t>(i)];
    furrow_lcm::landmark_t& o = out->landmarks[static_cast<std::size_t>(i)];
    o.id = l.id;
    o.range_m = l.range_m;
    o.bearing_rad = l.bearing_rad;
  }
  out->wall_valid = m.wall_valid;
  out->wall_index = m.wall_index;
  out->wall_distance_m = m.wall_distance_m;
  out->wall_angle_rad = m.wall_angle_rad;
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
  out->stamp_ns = msg.stamp_ns;
  out->valid = msg.valid != 0;
  out->seq = msg.seq;
  out->count = msg.count;
  for (std::size_t i = 0; i < out->landmarks.size(); ++i) {
    if (i < msg.landmarks.size()) {
      const furrow_lcm::landmark_t& l = msg.landmarks[i];
      out->landmarks[i] = LandmarkObservation{l.id, l.range_m, l.bearing_rad};
    } else {
      out->landmarks[i] = LandmarkObservation{};
    }
  }
  out->wall_valid = msg.wall_valid != 0;
  out->wall_index = msg.wall_index;
  out->wall_distance_m = msg.wall_distance_m;
  out->wall_angle_rad = msg.wall_angle_rad;
  return true;
}

furrow_lcm::radius_t ToMessage(const RadiusMeasurement& m, TimeNs now_ns) {
  furrow_lcm::radius_t msg{};
  msg.utime = UtimeFromNs(now_ns);
  msg.stamp_ns = m.stamp_ns;
  msg.valid = m.valid;
  msg.seq = m.seq;
  msg.radius_m = m.radius_m;
  return msg;
}

bool FromMessage(const furrow_lcm::radius_t& msg, RadiusMeasurement* out) {
  out->stamp_ns = msg.stamp_ns;
  out->valid = msg.valid != 0;
  out->seq = msg.seq;
  out->radius_m = msg.radius_m;
  return true;
}

// ---- commands and ticks
// --------------------------------------------------------

furrow_lcm::command_t ToMessage(const Controlled& c, long tick, TimeNs t_ns,
                                bool done) {
  furrow_lcm::command_t msg{};
  msg.done = done;
  msg.utime = UtimeFromNs(t_ns);
  msg.tick = tick;
  msg.t_ns = t_ns;
  msg.speed_cmd_mps = c.speed_cmd_mps;
  msg.steer_cmd_rad = c.steer_cmd_rad;
  msg.left_speed_cmd_mps = c.left_speed_cmd_mps;
  msg.right_speed_cmd_mps = c.right_speed_cmd_mps;
  msg.dispense_rate_kgps = c.dispense_rate_kgps;
  msg.drive_torque_cmd_nm = c.drive_torque_cmd_nm;
  return msg;
}

bool FromMessage(const furrow_lcm::command_t& msg, Controlled* out) {
  out->speed_cmd_mps = msg.speed_cmd_mps;
  out->steer_cmd_rad = msg.steer_cmd_rad;
  out->left_speed_cmd_mps = msg.left_speed_cmd_mps;
  out->right_speed_cmd_mps = msg.right_speed_cmd_mps;
  out->dispense_rate_kgps = msg.dispense_rate_kgps;
  out->drive_torque_cmd_nm = msg.drive_torque_cmd_nm;
  return true;
}

furrow_lcm::control_tick_t MakeControlTick(long tick, TimeNs t_ns) {
  furrow_lcm::control_tick_t msg{};
  msg.utime = UtimeFromNs(t_ns);
  msg.tick = tick;
  msg.t_ns = t_ns;
  return msg;
}

// ---- estimator state and events
// ------------------------------------------------

namespace {
// -1 for values outside int8's range.
std::int8_t NarrowToInt8(int v) {
  return (v >= std::numeric_limits<std::int8_t>::min() &&
          v <= std::numeric_limits<std::int8_t>::max())
             ? static_cast<std::int8_t>(v)
             : std::int8_t{-1};
}
}  // namespace

furrow_lcm::estimator_state_t ToMessage(const EstimatorState& s,
                                        TimeNs now_ns) {
  furrow_lcm::estimator_state_t msg{};
  msg.utime = UtimeFromNs(now_ns);
  msg.t_ns = s.t_ns;
  msg.x_m = s.x_m;
  msg.y_m = s.y_m;
  msg.yaw_rad = s.yaw_rad;
  msg.var_x_m2 = s.var_x_m2;
  msg.var_y_m2 = s.var_y_m2;
  msg.var_yaw_rad2 = s.var_yaw_rad2;
  msg.cov_xy_m2 = s.cov_xy_m2;
  msg.wheel_radius_m = s.wheel_radius_m;
  msg.wheel_radius_sigma_m = s.wheel_radius_sigma_m;
  msg.radius_mode = NarrowToInt8(s.radius_mode);
  msg.radius_passes = s.radius_passes;
  msg.predictions = s.predictions;
  msg.landmark_updates = s.landmark_updates;
  msg.wall_updates = s.wall_updates;
  msg.tag_updates = s.tag_updates;
  msg.gnss_updates = s.gnss_updates;
  msg.rejected = s.rejected;
  msg.feeding_phase = NarrowToInt8(s.feeding_phase);
  msg.next_target = s.next_target;
  return msg;
}

bool FromMessage(const furrow_lcm::estimator_state_t& msg,
                 EstimatorState* out) {
  out->t_ns = msg.t_ns;
  out->x_m = msg.x_m;
  out->y_m = msg.y_m;
  out->yaw_rad = msg.yaw_rad;
  out->var_x_m2 = msg.var_x_m2;
  out->var_y_m2 = msg.var_y_m2;
  out->var_yaw_rad2 = msg.var_yaw_rad2;
  out->cov_xy_m2 = msg.cov_xy_m2;
  out->wheel_radius_m = msg.wheel_radius_m;
  out->wheel_radius_sigma_m = msg.wheel_radius_sigma_m;
  out->radius_mode = msg.radius_mode;
  out->radius_passes = msg.radius_passes;
  out->predictions = msg.predictions;
  out->landmark_updates = msg.landmark_updates;
  out->wall_updates = msg.wall_updates;
  out->tag_updates = msg.tag_updates;
  out->gnss_updates = msg.gnss_updates;
  out->rejected = msg.rejected;
  out->feeding_phase = msg.feeding_phase;
  out->next_target = msg.next_target;
  return true;
}

furrow_lcm::event_t ToMessage(const EventReport& e, TimeNs now_ns) {
  furrow_lcm::event_t msg{};
  msg.utime = UtimeFromNs(now_ns);
  msg.t_ns = e.t_ns;
  msg.kind = e.kind;
  msg.text = e.text;
  msg.reader = e.reader;
  msg.tag_id = e.tag_id;
  msg.value = e.value;
  return msg;
}

bool FromMessage(const furrow_lcm::event_t& msg, EventReport* out) {
  out->t_ns = msg.t_ns;
  out->kind = msg.kind;
  out->text = msg.text;
  out->reader = msg.reader;
  out->tag_id = msg.tag_id;
  out->value = msg.value;
  return true;
}

// ---- streaming
// ---------------------------------------------------------------

int MonitoredChanges::messages() const {
  const long edges = end_edge > first_edge ? end_edge - first_edge : 0;
  return static_cast<int>(pose) + static_cast<int>(gnss) +
         static_cast<int>(imu) + static_cast<int>(encoders) +
         static_cast<int>(vision) + static_cast<int>(radius) +
         static_cast<int>(edges);
}

namespace {
// Field-by-field equality with doubles compared by bit pattern.
bool Same(double a, double b) {
  return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b);
}
bool Same(const PoseMeasurement& a, const PoseMeasurement& b) {
  return a.stamp_ns == b.stamp_ns && a.valid == b.valid && Same(a.x_m, b.x_m) &&
         Same(a.y_m, b.y_m) && Same(a.yaw_rad, b.yaw_rad);
}
bool Same(const GnssMeasurement& a, const GnssMeasurement& b) {
  return a.stamp_ns == b.stamp_ns && a.valid == b.valid && a.seq == b.seq &&
         Same(a.x_m, b.x_m) && Same(a.y_m, b.y_m);
}
bool Same(const ImuMeasurement& a, const ImuMeasurement& b) {
  return a.stamp_ns == b.stamp_ns && a.valid == b.valid && a.seq == b.seq &&
         Same(a.yaw_rate_radps, b.yaw_rate_radps) &&
         Same(a.roll_rate_radps, b.roll_rate_radps);
}
bool Same(const EncoderMeasurement& a, const EncoderMeasurement& b) {
  return a.stamp_ns == b.stamp_ns && a.valid == b.valid && a.seq == b.seq &&
         a.rear_left_count == b.rear_left_count &&
         a.rear_right_count == b.rear_right_count &&
         Same(a.steer_left_rad, b.steer_left_rad) &&
         Same(a.steer_right_rad, b.steer_right_rad);
}
bool Same(const TagEdge& a, const TagEdge& b) {
  return a.edge_ns == b.edge_ns && a.report_ns == b.report_ns &&
         a.reader == b.reader && a.tag_id == b.tag_id &&
         a.entering == b.entering && a.rear_left_count == b.rear_left_count &&
         a.rear_right_count == b.rear_right_count;
}
bool Same(const LandmarkObservation& a, const LandmarkObservation& b) {
  return a.id == b.id && Same(a.range_m, b.range_m) &&
         Same(a.bearing_rad, b.bearing_rad);
}
bool Same(const VisionMeasurement& a, const VisionMeasurement& b) {
  if (!(a.stamp_ns == b.stamp_ns && a.valid == b.valid && a.seq == b.seq &&
        a.count == b.count && a.wall_valid == b.wall_valid &&
        a.wall_index == b.wall_index &&
        Same(a.wall_distance_m, b.wall_distance_m) &&
        Same(a.wall_angle_rad, b.wall_angle_rad))) {
    return false;
  }
  for (std::size_t i = 0; i < a.landmarks.size(); ++i) {
    if (!Same(a.landmarks[i], b.landmarks[i])) return false;
  }
  return true;
}
bool Same(const RadiusMeasurement& a, const RadiusMeasurement& b) {
  return a.stamp_ns == b.stamp_ns && a.valid == b.valid && a.seq == b.seq &&
         Same(a.radius_m, b.radius_m);
}
bool Same(const TagEdges& a, const TagEdges& b) {
  if (a.total != b.total) return false;
  for (std::size_t i = 0; i < a.ring.size(); ++i) {
    if (!Same(a.ring[i], b.ring[i])) return false;
  }
  return true;
}
}  // namespace

bool SameBits(const Monitored& a, const Monitored& b) {
  return Same(a.pose, b.pose) && Same(a.gnss, b.gnss) && Same(a.imu, b.imu) &&
         Same(a.encoders, b.encoders) && Same(a.tags, b.tags) &&
         Same(a.vision, b.vision) && Same(a.radius, b.radius);
}

MonitoredChanges ChangedParts(const Monitored& prev, const Monitored& cur) {
  MonitoredChanges c;
  c.pose = !Same(prev.pose, cur.pose);
  c.gnss = !Same(prev.gnss, cur.gnss);
  c.imu = !Same(prev.imu, cur.imu);
  c.encoders = !Same(prev.encoders, cur.encoders);
  c.vision = !Same(prev.vision, cur.vision);
  c.radius = !Same(prev.radius, cur.radius);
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

}  // namespace furrow
