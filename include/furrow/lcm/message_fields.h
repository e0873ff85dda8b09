#pragma once
/// @file
/// The one list of fields of every LCM message type (lcmtypes/*.lcm), each
/// field paired with the contract member it carries. The converters
/// (contract_messages.h), the bit-exact comparison of the monitored parts
/// (SameBits, ChangedParts) and the catalog's text (message_catalog.h,
/// `furrow spy`) are all derived from it, so they cannot disagree.
///
/// MessageFields<Msg>::Visit(v) calls, in the .lcm declaration order, for
/// each field of Msg one of:
/// - v.Wire(name, &Msg::member, unit): a field that is no member of the
///   contract part (utime, a tag edge's index, a command's tick, t_ns and
///   done, every field of vehicle_state_t and control_tick_t); the
///   converter's own arguments set it.
/// - v.Field(name, part_member, &Msg::member, unit): a member of the
///   contract part (MessageFields<Msg>::Part) carried exactly: part_member
///   is a member pointer, or a NestedMember for a member of a member
///   (MissionReport's estimate.x_m). Both directions are a static_cast
///   between types of the same width (see contract_messages.cc).
/// - v.Converted(name, &Msg::member, unit, encode, decode): a field computed
///   from the part, encode(const Part&) returning the field's value, and
///   set back by decode(const Msg&, Part*) (an enum narrowed to int8, a
///   value present only with a flag).
/// - v.Sequence(count_name, count_member, &Msg::count, name, array_member,
///   &Msg::array): a count and a variable-length array of messages (its
///   elements by their own list): elements [0, count) of the part's
///   std::array travel, with count clamped to [0, array size].
///
/// Units: SI as in the names ("m", "rad", "ns", "us", "m/s", "rad/s",
/// "kg/s", "N m", "m^2", "rad^2"), "m|rad" for an arm joint's position or
/// command (m for a prismatic joint, rad for a revolute one: the message
/// does not say which, the vehicle's arm description does), "1" for
/// counters, ids and other pure numbers, "text" for strings, and kBoolUnit
/// for LCM booleans (int8_t in the generated C++, printed true/false).
///
/// PartToMessage, PartFromMessage and SameFields below are the three
/// visitors the converters are made of.

#include <algorithm>
#include <bit>
#include <cstddef>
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
#include <limits>
#include <string>
#include <string_view>
#include <type_traits>

#include "furrow/core/contract.h"
#include "furrow/core/geometry.h"
#include "furrow/core/health_warning.h"
#include "furrow/core/mission_report.h"

namespace furrow {

/// The unit of an LCM boolean field.
inline constexpr std::string_view kBoolUnit = "bool";

/// A contract member inside a member of Part: part.*outer.*inner.
template <class Part, class Outer, class T>
struct NestedMember {
  Outer Part::*outer;  ///< The member of Part.
  T Outer::*inner;     ///< The member of that member.
};

/// NestedMember{outer, inner}, with the types deduced.
template <class Part, class Outer, class T>
constexpr NestedMember<Part, Outer, T> Nested(Outer Part::*outer,
                                              T Outer::*inner) {
  return {outer, inner};
}

/// The field list of message type Msg (see the file comment); specialised
/// for every type of lcmtypes/*.lcm. `Part` is the contract struct it
/// carries (void when there is none).
template <class Msg>
struct MessageFields;

/// The value a contract int takes in an int8 field: itself when it fits,
/// else -1.
constexpr std::int8_t NarrowToInt8(int v) {
  return (v >= std::numeric_limits<std::int8_t>::min() &&
          v <= std::numeric_limits<std::int8_t>::max())
             ? static_cast<std::int8_t>(v)
             : std::int8_t{-1};
}

// ---- the lists, in .lcm declaration order -----------------------------------

/// vehicle_state_t: the simulator's state (no contract part).
template <>
struct MessageFields<furrow_lcm::vehicle_state_t> {
  using Part = void;  ///< No contract struct.
  using M = furrow_lcm::vehicle_state_t;  ///< The message.
  /// Visits the fields (see the file comment).
  template <class V>
  static void Visit(V& v) {
    v.Wire("utime", &M::utime, "us");
    v.Wire("x_m", &M::x_m, "m");
    v.Wire("y_m", &M::y_m, "m");
    v.Wire("yaw_rad", &M::yaw_rad, "rad");
    v.Wire("speed_mps", &M::speed_mps, "m/s");
    v.Wire("steer_rad", &M::steer_rad, "rad");
    v.Wire("xte_m", &M::xte_m, "m");
    v.Wire("speed_cmd_mps", &M::speed_cmd_mps, "m/s");
    v.Wire("steer_cmd_rad", &M::steer_cmd_rad, "rad");
    v.Wire("segment", &M::segment, "1");
  }
};

/// pose_t <-> PoseMeasurement.
template <>
struct MessageFields<furrow_lcm::pose_t> {
  using Part = PoseMeasurement;  ///< The contract struct.
  using M = furrow_lcm::pose_t;  ///< The message.
  /// Visits the fields (see the file comment).
  template <class V>
  static void Visit(V& v) {
    v.Wire("utime", &M::utime, "us");
    v.Field("stamp_ns", &Part::stamp_ns, &M::stamp_ns, "ns");
    v.Field("valid", &Part::valid, &M::valid, kBoolUnit);
    v.Field("x_m", &Part::x_m, &M::x_m, "m");
    v.Field("y_m", &Part::y_m, &M::y_m, "m");
    v.Field("yaw_rad", &Part::yaw_rad, &M::yaw_rad, "rad");
  }
};

/// gnss_t <-> GnssMeasurement.
template <>
struct MessageFields<furrow_lcm::gnss_t> {
  using Part = GnssMeasurement;  ///< The contract struct.
  using M = furrow_lcm::gnss_t;  ///< The message.
  /// Visits the fields (see the file comment).
  template <class V>
  static void Visit(V& v) {
    v.Wire("utime", &M::utime, "us");
    v.Field("stamp_ns", &Part::stamp_ns, &M::stamp_ns, "ns");
    v.Field("valid", &Part::valid, &M::valid, kBoolUnit);
    v.Field("seq", &Part::seq, &M::seq, "1");
    v.Field("x_m", &Part::x_m, &M::x_m, "m");
    v.Field("y_m", &Part::y_m, &M::y_m, "m");
  }
};

/// imu_t <-> ImuMeasurement.
template <>
struct MessageFields<furrow_lcm::imu_t> {
  using Part = ImuMeasurement;  ///< The contract struct.
  using M = furrow_lcm::imu_t;  ///< The message.
  /// Visits the fields (see the file comment).
  template <class V>
  static void Visit(V& v) {
    v.Wire("utime", &M::utime, "us");
    v.Field("stamp_ns", &Part::stamp_ns, &M::stamp_ns, "ns");
    v.Field("valid", &Part::valid, &M::valid, kBoolUnit);
    v.Field("seq", &Part::seq, &M::seq, "1");
    v.Field("yaw_rate_radps", &Part::yaw_rate_radps, &M::yaw_rate_radps,
            "rad/s");
    v.Field("roll_rate_radps", &Part::roll_rate_radps, &M::roll_rate_radps,
            "rad/s");
  }
};

/// encoders_t <-> EncoderMeasurement.
template <>
struct MessageFields<furrow_lcm::encoders_t> {
  using Part = EncoderMeasurement;   ///< The contract struct.
  using M = furrow_lcm::encoders_t;  ///< The message.
  /// Visits the fields (see the file comment).
  template <class V>
  static void Visit(V& v) {
    v.Wire("utime", &M::utime, "us");
    v.Field("stamp_ns", &Part::stamp_ns, &M::stamp_ns, "ns");
    v.Field("valid", &Part::valid, &M::valid, kBoolUnit);
    v.Field("seq", &Part::seq, &M::seq, "1");
    v.Field("rear_left_count", &Part::rear_left_count, &M::rear_left_count,
            "1");
    v.Field("rear_right_count", &Part::rear_right_count,
            &M::rear_right_count, "1");
    v.Field("steer_left_rad", &Part::steer_left_rad, &M::steer_left_rad,
            "rad");
    v.Field("steer_right_rad", &Part::steer_right_rad, &M::steer_right_rad,
            "rad");
  }
};

/// tag_edge_t <-> TagEdge (the running number `index` is the converter's
/// argument).
template <>
struct MessageFields<furrow_lcm::tag_edge_t> {
  using Part = TagEdge;              ///< The contract struct.
  using M = furrow_lcm::tag_edge_t;  ///< The message.
  /// Visits the fields (see the file comment).
  template <class V>
  static void Visit(V& v) {
    v.Wire("utime", &M::utime, "us");
    v.Wire("index", &M::index, "1");
    v.Field("edge_ns", &Part::edge_ns, &M::edge_ns, "ns");
    v.Field("report_ns", &Part::report_ns, &M::report_ns, "ns");
    v.Field("reader", &Part::reader, &M::reader, "1");
    v.Field("tag_id", &Part::tag_id, &M::tag_id, "1");
    v.Field("entering", &Part::entering, &M::entering, kBoolUnit);
    v.Field("rear_left_count", &Part::rear_left_count, &M::rear_left_count,
            "1");
    v.Field("rear_right_count", &Part::rear_right_count,
            &M::rear_right_count, "1");
  }
};

/// landmark_t <-> LandmarkObservation (an element of vision_t).
template <>
struct MessageFields<furrow_lcm::landmark_t> {
  using Part = LandmarkObservation;  ///< The contract struct.
  using M = furrow_lcm::landmark_t;  ///< The message.
  /// Visits the fields (see the file comment).
  template <class V>
  static void Visit(V& v) {
    v.Field("id", &Part::id, &M::id, "1");
    v.Field("range_m", &Part::range_m, &M::range_m, "m");
    v.Field("bearing_rad", &Part::bearing_rad, &M::bearing_rad, "rad");
  }
};

/// vision_t <-> VisionMeasurement: landmarks[0, count) travel.
template <>
struct MessageFields<furrow_lcm::vision_t> {
  using Part = VisionMeasurement;  ///< The contract struct.
  using M = furrow_lcm::vision_t;  ///< The message.
  /// Visits the fields (see the file comment).
  template <class V>
  static void Visit(V& v) {
    v.Wire("utime", &M::utime, "us");
    v.Field("stamp_ns", &Part::stamp_ns, &M::stamp_ns, "ns");
    v.Field("valid", &Part::valid, &M::valid, kBoolUnit);
    v.Field("seq", &Part::seq, &M::seq, "1");
    v.Sequence("count", &Part::count, &M::count, "landmarks",
               &Part::landmarks, &M::landmarks);
    v.Field("wall_valid", &Part::wall_valid, &M::wall_valid, kBoolUnit);
    v.Field("wall_index", &Part::wall_index, &M::wall_index, "1");
    v.Field("wall_distance_m", &Part::wall_distance_m, &M::wall_distance_m,
            "m");
    v.Field("wall_angle_rad", &Part::wall_angle_rad, &M::wall_angle_rad,
            "rad");
  }
};

/// radius_t <-> RadiusMeasurement.
template <>
struct MessageFields<furrow_lcm::radius_t> {
  using Part = RadiusMeasurement;  ///< The contract struct.
  using M = furrow_lcm::radius_t;  ///< The message.
  /// Visits the fields (see the file comment).
  template <class V>
  static void Visit(V& v) {
    v.Wire("utime", &M::utime, "us");
    v.Field("stamp_ns", &Part::stamp_ns, &M::stamp_ns, "ns");
    v.Field("valid", &Part::valid, &M::valid, kBoolUnit);
    v.Field("seq", &Part::seq, &M::seq, "1");
    v.Field("radius_m", &Part::radius_m, &M::radius_m, "m");
  }
};

/// arm_t <-> ArmMeasurement (joint positions in m or rad, "m|rad").
template <>
struct MessageFields<furrow_lcm::arm_t> {
  using Part = ArmMeasurement;  ///< The contract struct.
  using M = furrow_lcm::arm_t;  ///< The message.
  /// Visits the fields (see the file comment).
  template <class V>
  static void Visit(V& v) {
    v.Wire("utime", &M::utime, "us");
    v.Field("stamp_ns", &Part::stamp_ns, &M::stamp_ns, "ns");
    v.Field("valid", &Part::valid, &M::valid, kBoolUnit);
    v.Field("seq", &Part::seq, &M::seq, "1");
    v.Field("arm_a_q1", &Part::arm_a_q1, &M::arm_a_q1, "m|rad");
    v.Field("arm_a_q2", &Part::arm_a_q2, &M::arm_a_q2, "m|rad");
    v.Field("arm_b_q1", &Part::arm_b_q1, &M::arm_b_q1, "m|rad");
    v.Field("arm_b_q2", &Part::arm_b_q2, &M::arm_b_q2, "m|rad");
  }
};

/// command_t <-> Controlled (tick, t_ns and done are the converter's
/// arguments).
template <>
struct MessageFields<furrow_lcm::command_t> {
  using Part = Controlled;          ///< The contract struct.
  using M = furrow_lcm::command_t;  ///< The message.
  /// Visits the fields (see the file comment).
  template <class V>
  static void Visit(V& v) {
    v.Wire("utime", &M::utime, "us");
    v.Wire("tick", &M::tick, "1");
    v.Wire("t_ns", &M::t_ns, "ns");
    v.Field("speed_cmd_mps", &Part::speed_cmd_mps, &M::speed_cmd_mps, "m/s");
    v.Field("steer_cmd_rad", &Part::steer_cmd_rad, &M::steer_cmd_rad, "rad");
    v.Field("left_speed_cmd_mps", &Part::left_speed_cmd_mps,
            &M::left_speed_cmd_mps, "m/s");
    v.Field("right_speed_cmd_mps", &Part::right_speed_cmd_mps,
            &M::right_speed_cmd_mps, "m/s");
    v.Field("dispense_rate_kgps", &Part::dispense_rate_kgps,
            &M::dispense_rate_kgps, "kg/s");
    v.Field("drive_torque_cmd_nm", &Part::drive_torque_cmd_nm,
            &M::drive_torque_cmd_nm, "N m");
    v.Field("arm_a_q1_cmd", &Part::arm_a_q1_cmd, &M::arm_a_q1_cmd, "m|rad");
    v.Field("arm_a_q2_cmd", &Part::arm_a_q2_cmd, &M::arm_a_q2_cmd, "m|rad");
    v.Field("arm_b_q1_cmd", &Part::arm_b_q1_cmd, &M::arm_b_q1_cmd, "m|rad");
    v.Field("arm_b_q2_cmd", &Part::arm_b_q2_cmd, &M::arm_b_q2_cmd, "m|rad");
    v.Wire("done", &M::done, kBoolUnit);
  }
};

/// control_tick_t: the lockstep tick (no contract part).
template <>
struct MessageFields<furrow_lcm::control_tick_t> {
  using Part = void;                     ///< No contract struct.
  using M = furrow_lcm::control_tick_t;  ///< The message.
  /// Visits the fields (see the file comment).
  template <class V>
  static void Visit(V& v) {
    v.Wire("utime", &M::utime, "us");
    v.Wire("tick", &M::tick, "1");
    v.Wire("t_ns", &M::t_ns, "ns");
  }
};

/// estimator_state_t <-> MissionReport. The estimate's instant t_ns is the
/// converter's argument (a report has no time of its own), and so is
/// has_estimate (a report without one is not sent; a received one has it).
/// radius_mode and feeding_phase narrow to int8 (NarrowToInt8); without
/// has_feeding, feeding_phase and next_target are -1, and a feeding_phase
/// below 0 leaves the report's feeding fields as they were (has_feeding
/// false). A negative next_target arrives as 0.
template <>
struct MessageFields<furrow_lcm::estimator_state_t> {
  using Part = MissionReport;                ///< The contract struct.
  using M = furrow_lcm::estimator_state_t;  ///< The message.
  /// Visits the fields (see the file comment).
  template <class V>
  static void Visit(V& v) {
    v.Wire("utime", &M::utime, "us");
    v.Wire("t_ns", &M::t_ns, "ns");
    v.Field("x_m", Nested(&Part::estimate, &Pose2::x_m), &M::x_m, "m");
    v.Field("y_m", Nested(&Part::estimate, &Pose2::y_m), &M::y_m, "m");
    v.Field("yaw_rad", Nested(&Part::estimate, &Pose2::yaw_rad), &M::yaw_rad,
            "rad");
    v.Field("var_x_m2", &Part::var_x_m2, &M::var_x_m2, "m^2");
    v.Field("var_y_m2", &Part::var_y_m2, &M::var_y_m2, "m^2");
    v.Field("var_yaw_rad2", &Part::var_yaw_rad2, &M::var_yaw_rad2, "rad^2");
    v.Field("cov_xy_m2", &Part::cov_xy_m2, &M::cov_xy_m2, "m^2");
    v.Field("wheel_radius_m", &Part::wheel_radius_m, &M::wheel_radius_m, "m");
    v.Field("wheel_radius_sigma_m", &Part::wheel_radius_sigma_m,
            &M::wheel_radius_sigma_m, "m");
    v.Converted(
        "radius_mode", &M::radius_mode, "1",
        [](const Part& r) {
          return NarrowToInt8(static_cast<int>(r.radius_mode));
        },
        [](const M& m, Part* r) {
          r->radius_mode = static_cast<RadiusMode>(m.radius_mode);
        });
    v.Field("radius_passes", &Part::radius_passes, &M::radius_passes, "1");
    v.Field("predictions", Nested(&Part::stats, &EkfTrackerStats::predictions),
            &M::predictions, "1");
    v.Field("landmark_updates",
            Nested(&Part::stats, &EkfTrackerStats::landmark_updates),
            &M::landmark_updates, "1");
    v.Field("wall_updates",
            Nested(&Part::stats, &EkfTrackerStats::wall_updates),
            &M::wall_updates, "1");
    v.Field("tag_updates", Nested(&Part::stats, &EkfTrackerStats::tag_updates),
            &M::tag_updates, "1");
    v.Field("gnss_updates",
            Nested(&Part::stats, &EkfTrackerStats::gnss_updates),
            &M::gnss_updates, "1");
    v.Field("rejected", Nested(&Part::stats, &EkfTrackerStats::rejected),
            &M::rejected, "1");
    v.Converted(
        "feeding_phase", &M::feeding_phase, "1",
        [](const Part& r) {
          return NarrowToInt8(r.has_feeding ? static_cast<int>(r.feeding_phase)
                                            : -1);
        },
        [](const M& m, Part* r) {
          r->has_feeding = m.feeding_phase >= 0;
          if (r->has_feeding) {
            r->feeding_phase = static_cast<FeedingPhase>(m.feeding_phase);
          }
        });
    v.Converted(
        "next_target", &M::next_target, "1",
        [](const Part& r) {
          return r.has_feeding ? static_cast<std::int32_t>(r.next_target)
                               : std::int32_t{-1};
        },
        [](const M& m, Part* r) {
          if (m.feeding_phase >= 0) {
            r->next_target =
                static_cast<std::size_t>(m.next_target < 0 ? 0 : m.next_target);
          }
        });
  }
};

/// event_t <-> HealthWarning: kind "reader_missing", "tag_misplaced" or
/// "tag_unread" (HealthWarningKindName), text the warning's message. Other
/// kinds (the watchdog's events) are no HealthWarning.
template <>
struct MessageFields<furrow_lcm::event_t> {
  using Part = HealthWarning;     ///< The contract struct.
  using M = furrow_lcm::event_t;  ///< The message.
  /// Visits the fields (see the file comment).
  template <class V>
  static void Visit(V& v) {
    v.Wire("utime", &M::utime, "us");
    v.Field("t_ns", &Part::t_ns, &M::t_ns, "ns");
    v.Converted(
        "kind", &M::kind, "text",
        [](const Part& w) { return std::string(HealthWarningKindName(w.kind)); },
        [](const M& m, Part* w) { ParseHealthWarningKind(m.kind, &w->kind); });
    v.Field("text", &Part::message, &M::text, "text");
    v.Field("reader", &Part::reader, &M::reader, "1");
    v.Field("tag_id", &Part::tag_id, &M::tag_id, "1");
    v.Field("value", &Part::value, &M::value, "1");
  }
};

// ---- the visitors the converters are made of --------------------------------

/// Implementation details of the visitors (not part of the API).
namespace message_fields_detail {

// The member a list entry names, in `part` (const or not).

template <class P, class Owner, class T>
constexpr auto& MemberOf(P& part, T Owner::*member) {
  return part.*member;
}
template <class P, class Owner, class Outer, class T>
constexpr auto& MemberOf(P& part, const NestedMember<Owner, Outer, T>& m) {
  return (part.*m.outer).*m.inner;
}

// Equality, doubles by bit pattern.
inline bool SameValue(double a, double b) {
  return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b);
}
template <class T>
bool SameValue(const T& a, const T& b) {
  return a == b;
}

}  // namespace message_fields_detail

/// Writes every contract field of `part` into *msg (Field, Converted and
/// Sequence entries); Wire fields keep their values.
template <class Msg>
void PartToMessage(const typename MessageFields<Msg>::Part& part, Msg* msg);

/// Sets every contract field of *part from `msg`, with no validation (a
/// Sequence's elements beyond the part's array are dropped; its slots from
/// the array's length on become default).
template <class Msg>
void PartFromMessage(const Msg& msg, typename MessageFields<Msg>::Part* part);

/// True if a and b agree in every contract field of Msg's list: doubles by
/// bit pattern (-0.0 differs from 0.0, a NaN equals itself), a Converted
/// field by its encoded value, a Sequence's array in every slot (not only
/// [0, count)).
template <class Msg>
bool SameFields(const typename MessageFields<Msg>::Part& a,
                const typename MessageFields<Msg>::Part& b);

namespace message_fields_detail {

template <class Msg>
struct ToMessageVisitor {
  using Part = typename MessageFields<Msg>::Part;
  const Part& part;
  Msg* msg;

  template <class T>
  void Wire(const char*, T Msg::*, std::string_view) {}
  template <class PM, class T>
  void Field(const char*, const PM& pm, T Msg::*mm, std::string_view) {
    msg->*mm = static_cast<T>(MemberOf(part, pm));
  }
  template <class T, class E, class D>
  void Converted(const char*, T Msg::*mm, std::string_view, const E& encode,
                 const D&) {
    msg->*mm = encode(part);
  }
  template <class CP, class C, class AP, class A>
  void Sequence(const char*, const CP& cp, C Msg::*cm, const char*,
                const AP& ap, A Msg::*am) {
    const auto& array = MemberOf(part, ap);
    const int n = std::clamp(static_cast<int>(MemberOf(part, cp)), 0,
                             static_cast<int>(array.size()));
    msg->*cm = static_cast<C>(n);
    A& out = msg->*am;
    out.resize(static_cast<std::size_t>(n));
    for (std::size_t i = 0; i < out.size(); ++i) {
      PartToMessage(array[i], &out[i]);
    }
  }
};

template <class Msg>
struct FromMessageVisitor {
  using Part = typename MessageFields<Msg>::Part;
  const Msg& msg;
  Part* part;

  template <class T>
  void Wire(const char*, T Msg::*, std::string_view) {}
  template <class PM, class T>
  void Field(const char*, const PM& pm, T Msg::*mm, std::string_view) {
    auto& dst = MemberOf(*part, pm);
    dst = static_cast<std::remove_reference_t<decltype(dst)>>(msg.*mm);
  }
  template <class T, class E, class D>
  void Converted(const char*, T Msg::*, std::string_view, const E&,
                 const D& decode) {
    decode(msg, part);
  }
  template <class CP, class C, class AP, class A>
  void Sequence(const char*, const CP& cp, C Msg::*cm, const char*,
                const AP& ap, A Msg::*am) {
    auto& count = MemberOf(*part, cp);
    count = static_cast<std::remove_reference_t<decltype(count)>>(msg.*cm);
    auto& array = MemberOf(*part, ap);
    using Element = typename std::remove_reference_t<decltype(array)>::value_type;
    const A& in = msg.*am;
    for (std::size_t i = 0; i < array.size(); ++i) {
      array[i] = Element{};
      if (i < in.size()) PartFromMessage(in[i], &array[i]);
    }
  }
};

template <class Msg>
struct SameVisitor {
  using Part = typename MessageFields<Msg>::Part;
  const Part& a;
  const Part& b;
  bool same = true;

  template <class T>
  void Wire(const char*, T Msg::*, std::string_view) {}
  template <class PM, class T>
  void Field(const char*, const PM& pm, T Msg::*, std::string_view) {
    same = same && SameValue(MemberOf(a, pm), MemberOf(b, pm));
  }
  template <class T, class E, class D>
  void Converted(const char*, T Msg::*, std::string_view, const E& encode,
                 const D&) {
    same = same && SameValue(encode(a), encode(b));
  }
  template <class CP, class C, class AP, class A>
  void Sequence(const char*, const CP& cp, C Msg::*, const char*,
                const AP& ap, A Msg::*) {
    same = same && MemberOf(a, cp) == MemberOf(b, cp);
    const auto& x = MemberOf(a, ap);
    const auto& y = MemberOf(b, ap);
    for (std::size_t i = 0; same && i < x.size(); ++i) {
      same = SameFields<typename A::value_type>(x[i], y[i]);
    }
  }
};

}  // namespace message_fields_detail

template <class Msg>
void PartToMessage(const typename MessageFields<Msg>::Part& part, Msg* msg) {
  message_fields_detail::ToMessageVisitor<Msg> v{part, msg};
  MessageFields<Msg>::Visit(v);
}

template <class Msg>
void PartFromMessage(const Msg& msg, typename MessageFields<Msg>::Part* part) {
  message_fields_detail::FromMessageVisitor<Msg> v{msg, part};
  MessageFields<Msg>::Visit(v);
}

template <class Msg>
bool SameFields(const typename MessageFields<Msg>::Part& a,
                const typename MessageFields<Msg>::Part& b) {
  message_fields_detail::SameVisitor<Msg> v{a, b};
  MessageFields<Msg>::Visit(v);
  return v.same;
}

}  // namespace furrow
