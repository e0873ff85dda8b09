// The field lists are complete: every field of every message type and every
// member of every contract part is listed, each field survives
// FromMessage -> ToMessage on its own value, and SameFields (so SameBits and
// ChangedParts) notices a change in any single field.
#include "furrow/lcm/message_fields.h"

#include <gtest/gtest.h>

#include <cstddef>
#include <cstdint>
#include <set>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

#include "contract_test_values.h"
#include "furrow/lcm/contract_messages.h"
#include "furrow/lcm/message_catalog.h"

namespace furrow {
namespace {

using lcm_test::Encode;

// ---- counting members of an aggregate ---------------------------------------

struct AnyValue {
  template <class T>
  operator T() const;  // NOLINT: only in unevaluated initialisers
};

// The number of members of aggregate T: the longest brace initialiser it
// accepts.
template <class T, class... A>
constexpr std::size_t MemberCount() {
  if constexpr (requires { T{A{}..., AnyValue{}}; }) {
    return MemberCount<T, A..., AnyValue>();
  } else {
    return sizeof...(A);
  }
}

template <class P, class Owner, class T>
std::ptrdiff_t TopOffset(const P& p, T Owner::*m) {
  return reinterpret_cast<const char*>(&(p.*m)) -
         reinterpret_cast<const char*>(&p);
}
template <class P, class Owner, class Outer, class T>
std::ptrdiff_t TopOffset(const P& p, const NestedMember<Owner, Outer, T>& m) {
  return TopOffset(p, m.outer);
}
template <class Owner, class T>
T MemberType(T Owner::*);
template <class Owner, class Outer, class T>
T MemberType(const NestedMember<Owner, Outer, T>&);

struct NoPart {};

// What a list names: its entries, and the part members they reach.
template <class Msg>
struct Census {
  using Part = typename MessageFields<Msg>::Part;
  std::conditional_t<std::is_void_v<Part>, NoPart, Part> part{};
  std::vector<std::string> names;
  std::size_t message_fields = 0, converted = 0;
  std::set<std::ptrdiff_t> part_members;
  std::vector<std::string> bad_units;

  template <class T>
  void Wire(const char* name, T Msg::*, std::string_view unit) {
    names.push_back(name);
    ++message_fields;
    if (unit == kBoolUnit && !std::is_same_v<T, std::int8_t>) {
      bad_units.push_back(name);
    }
  }
  template <class PM, class T>
  void Field(const char* name, const PM& pm, T Msg::*, std::string_view unit) {
    names.push_back(name);
    ++message_fields;
    part_members.insert(TopOffset(part, pm));
    const bool is_bool = std::is_same_v<decltype(MemberType(pm)), bool>;
    if (is_bool != (unit == kBoolUnit)) bad_units.push_back(name);
  }
  template <class T, class E, class D>
  void Converted(const char* name, T Msg::*, std::string_view, const E&,
                 const D&) {
    names.push_back(name);
    ++message_fields;
    ++converted;
  }
  template <class CP, class C, class AP, class A>
  void Sequence(const char* count_name, const CP& cp, C Msg::*,
                const char* name, const AP& ap, A Msg::*) {
    names.push_back(count_name);
    names.push_back(name);
    message_fields += 2;
    part_members.insert(TopOffset(part, cp));
    part_members.insert(TopOffset(part, ap));
  }
};

template <class Msg>
Census<Msg> Count() {
  Census<Msg> c;
  MessageFields<Msg>::Visit(c);
  return c;
}

// ---- writing distinct values through the list -------------------------------

// Gives entry number k (in list order, elements of a sequence included) a
// value of its own, nonzero and valid for its field (booleans 1, a health
// kind one of the kinds); entry `bump` gets a different one.
template <class Msg>
struct DistinctWriter {
  Msg* m;
  int* next;
  int bump;
  std::vector<std::pair<int, std::string>>* contract_entries;

  template <class T>
  void Set(T* x, std::string_view unit, bool converted, const char* name,
           bool contract) {
    const int k = (*next)++;
    if (contract && contract_entries != nullptr) {
      contract_entries->emplace_back(k, name);
    }
    const bool b = k == bump;
    if constexpr (std::is_same_v<T, double>) {
      *x = 0.25 + k + (b ? 0.5 : 0.0);
    } else if constexpr (std::is_same_v<T, std::string>) {
      if (converted) {
        *x = b ? "reader_missing" : "tag_unread";
      } else {
        *x = "field " + std::to_string(k) + (b ? "'" : "");
      }
    } else if (unit == kBoolUnit) {
      *x = b ? T{0} : T{1};
    } else {
      *x = static_cast<T>(k + 1 + (b ? 1 : 0));
    }
  }

  template <class T>
  void Wire(const char* name, T Msg::*mm, std::string_view unit) {
    Set(&(m->*mm), unit, false, name, false);
  }
  template <class PM, class T>
  void Field(const char* name, const PM&, T Msg::*mm, std::string_view unit) {
    Set(&(m->*mm), unit, false, name, true);
  }
  template <class T, class E, class D>
  void Converted(const char* name, T Msg::*mm, std::string_view unit,
                 const E&, const D&) {
    Set(&(m->*mm), unit, true, name, true);
  }
  template <class CP, class C, class AP, class A>
  void Sequence(const char* count_name, const CP&, C Msg::*cm, const char*,
                const AP&, A Msg::*am) {
    const int k = (*next)++;
    if (contract_entries != nullptr) {
      contract_entries->emplace_back(k, count_name);
    }
    const int n = k == bump ? 2 : 3;
    m->*cm = static_cast<C>(n);
    (m->*am).resize(static_cast<std::size_t>(n));
    for (auto& e : m->*am) {
      using Element = std::remove_reference_t<decltype(e)>;
      DistinctWriter<Element> w{&e, next, bump, contract_entries};
      MessageFields<Element>::Visit(w);
    }
    if (n == 2) {
      // Keep the numbering of later entries as with three elements.
      typename A::value_type spare{};
      DistinctWriter<typename A::value_type> w{&spare, next, bump, nullptr};
      MessageFields<typename A::value_type>::Visit(w);
    }
  }
};

// A message with distinct values in every field (entry `bump` changed), and
// the numbers and names of the entries that carry a contract member.
template <class Msg>
Msg Distinct(int bump = -1,
             std::vector<std::pair<int, std::string>>* entries = nullptr) {
  Msg m{};
  int next = 0;
  DistinctWriter<Msg> w{&m, &next, bump, entries};
  MessageFields<Msg>::Visit(w);
  return m;
}

// FromMessage, then ToMessage with the converter's own arguments taken from
// the message.
template <class Msg>
Msg Reencode(const Msg& msg) {
  typename MessageFields<Msg>::Part part{};
  EXPECT_TRUE(FromMessage(msg, &part));
  return ToMessage(part, msg.utime * 1000);
}
furrow_lcm::tag_edge_t Reencode(const furrow_lcm::tag_edge_t& msg) {
  TagEdge e;
  EXPECT_TRUE(FromMessage(msg, &e));
  return ToMessage(e, msg.index, msg.utime * 1000);
}
furrow_lcm::command_t Reencode(const furrow_lcm::command_t& msg) {
  Controlled c;
  EXPECT_TRUE(FromMessage(msg, &c));
  return ToMessage(c, msg.tick, msg.t_ns, msg.done != 0);
}
furrow_lcm::estimator_state_t Reencode(
    const furrow_lcm::estimator_state_t& msg) {
  MissionReport r;
  TimeNs t = 0;
  EXPECT_TRUE(FromMessage(msg, &r, &t));
  EXPECT_TRUE(r.has_estimate);
  return ToMessage(r, t, msg.utime * 1000);
}

// The message as the converters would send it: command_t's utime is its
// t_ns's, done is a boolean.
template <class Msg>
Msg Sendable(Msg m) {
  if constexpr (std::is_same_v<Msg, furrow_lcm::command_t>) {
    m.utime = UtimeFromNs(m.t_ns);
  }
  return m;
}

// ---- the tests ----------------------------------------------------------------

template <class Msg>
void ExpectEveryMessageFieldListed() {
  SCOPED_TRACE(Msg::getTypeName());
  const Census<Msg> c = Count<Msg>();
  EXPECT_EQ(c.message_fields, MemberCount<Msg>());
  EXPECT_EQ(std::set<std::string>(c.names.begin(), c.names.end()).size(),
            c.names.size());
  EXPECT_TRUE(c.bad_units.empty()) << c.bad_units.front();
  // The catalog describes it with every byte accounted for.
  const std::vector<std::uint8_t> bytes = Encode(Distinct<Msg>());
  const DecodedMessage d =
      DescribeMessage(bytes.data(), static_cast<int>(bytes.size()));
  EXPECT_TRUE(d.ok) << d.text;
  EXPECT_EQ(d.text.find("does not list"), std::string::npos) << d.text;
}

TEST(MessageFieldsTest, EveryFieldOfEveryMessageIsListedOnce) {
  ExpectEveryMessageFieldListed<furrow_lcm::vehicle_state_t>();
  ExpectEveryMessageFieldListed<furrow_lcm::pose_t>();
  ExpectEveryMessageFieldListed<furrow_lcm::gnss_t>();
  ExpectEveryMessageFieldListed<furrow_lcm::imu_t>();
  ExpectEveryMessageFieldListed<furrow_lcm::encoders_t>();
  ExpectEveryMessageFieldListed<furrow_lcm::tag_edge_t>();
  ExpectEveryMessageFieldListed<furrow_lcm::landmark_t>();
  ExpectEveryMessageFieldListed<furrow_lcm::vision_t>();
  ExpectEveryMessageFieldListed<furrow_lcm::radius_t>();
  ExpectEveryMessageFieldListed<furrow_lcm::arm_t>();
  ExpectEveryMessageFieldListed<furrow_lcm::command_t>();
  ExpectEveryMessageFieldListed<furrow_lcm::control_tick_t>();
  ExpectEveryMessageFieldListed<furrow_lcm::estimator_state_t>();
  ExpectEveryMessageFieldListed<furrow_lcm::event_t>();
  EXPECT_EQ(KnownMessageTypes().size(), 14u);
}

// Every member of the part is reached by a Field or Sequence entry, or is
// one of the Converted entries' (one member each), or is one of the
// `unlisted` that its converter sets itself.
template <class Msg>
void ExpectEveryPartMemberListed(std::size_t unlisted = 0) {
  SCOPED_TRACE(Msg::getTypeName());
  using Part = typename MessageFields<Msg>::Part;
  const Census<Msg> c = Count<Msg>();
  EXPECT_EQ(c.part_members.size() + c.converted + unlisted,
            MemberCount<Part>());
}

TEST(MessageFieldsTest, EveryMemberOfEveryContractPartIsListed) {
  ExpectEveryPartMemberListed<furrow_lcm::pose_t>();
  ExpectEveryPartMemberListed<furrow_lcm::gnss_t>();
  ExpectEveryPartMemberListed<furrow_lcm::imu_t>();
  ExpectEveryPartMemberListed<furrow_lcm::encoders_t>();
  ExpectEveryPartMemberListed<furrow_lcm::tag_edge_t>();
  ExpectEveryPartMemberListed<furrow_lcm::landmark_t>();
  ExpectEveryPartMemberListed<furrow_lcm::vision_t>();
  ExpectEveryPartMemberListed<furrow_lcm::radius_t>();
  ExpectEveryPartMemberListed<furrow_lcm::arm_t>();
  ExpectEveryPartMemberListed<furrow_lcm::command_t>();
  // MissionReport: has_estimate (FromMessage sets it) and has_feeding
  // (carried by feeding_phase) have no entry of their own.
  ExpectEveryPartMemberListed<furrow_lcm::estimator_state_t>(2);
  ExpectEveryPartMemberListed<furrow_lcm::event_t>();
}

template <class Msg>
void ExpectEveryFieldRoundTrips() {
  SCOPED_TRACE(Msg::getTypeName());
  const Msg m = Sendable(Distinct<Msg>());
  EXPECT_EQ(Encode(Reencode(m)), Encode(m));
}

TEST(MessageFieldsTest, EveryFieldTravelsThroughItsPart) {
  ExpectEveryFieldRoundTrips<furrow_lcm::pose_t>();
  ExpectEveryFieldRoundTrips<furrow_lcm::gnss_t>();
  ExpectEveryFieldRoundTrips<furrow_lcm::imu_t>();
  ExpectEveryFieldRoundTrips<furrow_lcm::encoders_t>();
  ExpectEveryFieldRoundTrips<furrow_lcm::tag_edge_t>();
  ExpectEveryFieldRoundTrips<furrow_lcm::vision_t>();
  ExpectEveryFieldRoundTrips<furrow_lcm::radius_t>();
  ExpectEveryFieldRoundTrips<furrow_lcm::arm_t>();
  ExpectEveryFieldRoundTrips<furrow_lcm::command_t>();
  ExpectEveryFieldRoundTrips<furrow_lcm::estimator_state_t>();
  ExpectEveryFieldRoundTrips<furrow_lcm::event_t>();
}

template <class Msg>
typename MessageFields<Msg>::Part PartOf(const Msg& m) {
  typename MessageFields<Msg>::Part part{};
  EXPECT_TRUE(FromMessage(m, &part));
  return part;
}

// Each contract entry changed alone: SameFields sees it; for a monitored
// part (`member` of Monitored, `changed` of MonitoredChanges), so do
// SameBits and ChangedParts.
template <class Msg, class Member = std::nullptr_t,
          class Changed = std::nullptr_t>
void ExpectSameSeesEachField(Member member = nullptr,
                             Changed changed = nullptr) {
  SCOPED_TRACE(Msg::getTypeName());
  std::vector<std::pair<int, std::string>> entries;
  const auto a = PartOf(Distinct<Msg>(-1, &entries));
  EXPECT_TRUE(SameFields<Msg>(a, PartOf(Distinct<Msg>())));
  ASSERT_FALSE(entries.empty());
  for (const auto& [k, name] : entries) {
    const auto b = PartOf(Distinct<Msg>(k));
    EXPECT_FALSE(SameFields<Msg>(a, b)) << name << " (entry " << k << ")";
    if constexpr (!std::is_same_v<Member, std::nullptr_t>) {
      Monitored ma, mb;
      ma.*member = a;
      mb.*member = b;
      EXPECT_FALSE(SameBits(ma, mb)) << name;
      EXPECT_TRUE(ChangedParts(ma, mb).*changed) << name;
      EXPECT_EQ(ChangedParts(ma, mb).messages(), 1) << name;
    }
  }
}

TEST(MessageFieldsTest, SameNoticesAChangeInAnySingleField) {
  ExpectSameSeesEachField<furrow_lcm::pose_t>(&Monitored::pose,
                                              &MonitoredChanges::pose);
  ExpectSameSeesEachField<furrow_lcm::gnss_t>(&Monitored::gnss,
                                              &MonitoredChanges::gnss);
  ExpectSameSeesEachField<furrow_lcm::imu_t>(&Monitored::imu,
                                             &MonitoredChanges::imu);
  ExpectSameSeesEachField<furrow_lcm::encoders_t>(
      &Monitored::encoders, &MonitoredChanges::encoders);
  ExpectSameSeesEachField<furrow_lcm::vision_t>(&Monitored::vision,
                                                &MonitoredChanges::vision);
  ExpectSameSeesEachField<furrow_lcm::radius_t>(&Monitored::radius,
                                                &MonitoredChanges::radius);
  ExpectSameSeesEachField<furrow_lcm::arm_t>(&Monitored::arm,
                                             &MonitoredChanges::arm);
  ExpectSameSeesEachField<furrow_lcm::tag_edge_t>();
  ExpectSameSeesEachField<furrow_lcm::command_t>();
  ExpectSameSeesEachField<furrow_lcm::estimator_state_t>();
  ExpectSameSeesEachField<furrow_lcm::event_t>();

  // A tag edge changed in its ring slot.
  std::vector<std::pair<int, std::string>> entries;
  const TagEdge e = PartOf(Distinct<furrow_lcm::tag_edge_t>(-1, &entries));
  for (const auto& [k, name] : entries) {
    Monitored ma, mb;
    ma.tags.total = mb.tags.total = 1;
    ma.tags.ring[0] = e;
    mb.tags.ring[0] = PartOf(Distinct<furrow_lcm::tag_edge_t>(k));
    EXPECT_FALSE(SameBits(ma, mb)) << name;
  }
}

// Doubles compare by their bits, whatever the field.
TEST(MessageFieldsTest, SameTellsTheSignOfZero) {
  MissionReport a, b;
  b.estimate.yaw_rad = -0.0;
  EXPECT_TRUE(a == b);
  EXPECT_FALSE(SameFields<furrow_lcm::estimator_state_t>(a, b));
  LandmarkObservation la, lb;
  lb.range_m = -0.0;
  EXPECT_FALSE(SameFields<furrow_lcm::landmark_t>(la, lb));
}

// A report received without a feeding phase keeps its feeding fields, and a
// negative next target arrives as 0 (what the field list's Converted
// entries promise).
TEST(MessageFieldsTest, FeedingFieldsFollowTheFeedingPhase) {
  MissionReport r;
  r.has_feeding = true;
  r.feeding_phase = FeedingPhase::kFeeding;
  r.next_target = 4;
  furrow_lcm::estimator_state_t m = ToMessage(MissionReport{}, 0, 0);
  EXPECT_EQ(m.feeding_phase, -1);
  EXPECT_EQ(m.next_target, -1);
  ASSERT_TRUE(FromMessage(m, &r));
  EXPECT_FALSE(r.has_feeding);
  EXPECT_EQ(r.feeding_phase, FeedingPhase::kFeeding);
  EXPECT_EQ(r.next_target, 4u);
  m.feeding_phase = furrow_lcm::estimator_state_t::FEEDING_DONE;
  m.next_target = -5;
  ASSERT_TRUE(FromMessage(m, &r));
  EXPECT_TRUE(r.has_feeding);
  EXPECT_EQ(r.feeding_phase, FeedingPhase::kDone);
  EXPECT_EQ(r.next_target, 0u);
}

// Events that are no health warning (the watchdog's) are refused and leave
// the warning as it was.
TEST(MessageFieldsTest, OnlyHealthKindsBecomeWarnings) {
  HealthWarning w;
  w.message = "before";
  EXPECT_FALSE(
      FromMessage(MakeEvent(5, "watchdog_stop", "stop", 0.5, 5), &w));
  EXPECT_EQ(w.message, "before");
  for (HealthWarning::Kind k :
       {HealthWarning::Kind::kReaderMissing, HealthWarning::Kind::kTagMisplaced,
        HealthWarning::Kind::kTagUnread, HealthWarning::Kind::kArmUnreachable}) {
    HealthWarning x;
    x.kind = k;
    x.message = "m";
    const furrow_lcm::event_t m = ToMessage(x, 0);
    EXPECT_EQ(m.kind, HealthWarningKindName(k));
    HealthWarning y;
    y.kind = k == HealthWarning::Kind::kTagUnread
                 ? HealthWarning::Kind::kReaderMissing
                 : HealthWarning::Kind::kTagUnread;
    ASSERT_TRUE(FromMessage(m, &y));
    EXPECT_EQ(y, x);
  }
}

}  // namespace
}  // namespace furrow
