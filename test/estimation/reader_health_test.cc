// ReaderHealth on a drive written out here: the vehicle drives along +x at
// a constant speed with a perfect estimate; two readers (A ahead of B) see
// the tags on their axis, and the edges are computed in closed form (a tag
// at x_tag enters a zone centred at body x = o with half length a when the
// vehicle is at x_tag - o - a, and leaves at x_tag - o + a). Which reader
// sees which tag is the test's choice; the warnings are checked against
// the rules in reader_health.h.
#include "furrow/estimation/reader_health.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <functional>
#include <vector>

#include "furrow/core/time.h"

namespace furrow {
namespace {

constexpr double kSpeedMps = 0.5;
constexpr TimeNs kPollNs = 10 * kNsPerMs;
constexpr double kHalfLengthM = 0.05, kHalfWidthM = 0.1;
const std::vector<HealthReader> kReaders = {
    {Vec2(0.5, 0.0), kHalfLengthM, kHalfWidthM},   // A, ahead
    {Vec2(-0.4, 0.0), kHalfLengthM, kHalfWidthM},  // B, behind
};

// Tags 1..6 mapped every 2 m from x = 2 m on the readers' axis.
std::vector<std::pair<int, Vec2>> MappedTags() {
  std::vector<std::pair<int, Vec2>> t;
  for (int id = 1; id <= 6; ++id) t.emplace_back(id, Vec2(2.0 * id, 0.0));
  return t;
}

struct Drive {
  // Where each tag really lies (defaults: where the map has it).
  std::vector<std::pair<int, Vec2>> actual = MappedTags();
  // Whether reader r detects tag id.
  std::function<bool(int reader, int tag_id)> sees = [](int, int) { return true; };
  double until_s = 30.0;  // tag 6 passes B at 25.2 s
};

// Drives from x = 0 and returns the monitor's warnings.
std::vector<HealthWarning> DriveAndWatch(const Drive& drive,
                               const HealthParams& params = HealthParams{}) {
  ReaderHealth health(params, kReaders, MappedTags());
  struct Edge {
    double t_s;
    TagEdge e;
  };
  std::vector<Edge> edges;
  for (int r = 0; r < static_cast<int>(kReaders.size()); ++r) {
    for (const auto& [id, p] : drive.actual) {
      if (!drive.sees(r, id)) continue;
      const double o = kReaders[static_cast<std::size_t>(r)].offset_m.x();
      const double t_in = (p.x() - o - kHalfLengthM) / kSpeedMps;
      const double t_out = (p.x() - o + kHalfLengthM) / kSpeedMps;
      for (auto [t, entering] : {std::pair{t_in, true}, std::pair{t_out, false}}) {
        TagEdge e;
        e.edge_ns = FromSeconds(t);
        e.reader = r;
        e.tag_id = id;
        e.entering = entering;
        edges.push_back({t, e});
      }
    }
  }
  std::sort(edges.begin(), edges.end(),
            [](const Edge& a, const Edge& b) { return a.t_s < b.t_s; });
  std::size_t next = 0;
  for (TimeNs now = 0; now <= FromSeconds(drive.until_s); now += kPollNs) {
    const Pose2 pose{kSpeedMps * ToSeconds(now), 0.0, 0.0};
    for (; next < edges.size() && edges[next].e.edge_ns <= now; ++next) {
      TagEdge e = edges[next].e;
      e.report_ns = now;
      health.OnEdge(e, now, pose, kSpeedMps);
    }
    health.Update(now, pose);
  }
  return health.warnings();
}

// The instant a mapped tag at x has passed both readers: behind B's zone
// by the pass margin, x - v t < o_B - a_B - margin.
double PassedBothAt(double tag_x, const HealthParams& p = HealthParams{}) {
  return (tag_x - (kReaders[1].offset_m.x() - kHalfLengthM - p.pass_margin_m)) /
         kSpeedMps;
}

void ExpectRaisedAt(const HealthWarning& w, double t_s) {
  // At the first poll at or after t_s.
  EXPECT_GE(w.t_ns, FromSeconds(t_s) - kNsPerMs) << w.message;
  EXPECT_LE(w.t_ns, FromSeconds(t_s) + kPollNs + kNsPerMs) << w.message;
}

TEST(ReaderHealthTest, ACleanRunRaisesNoWarnings) {
  const std::vector<HealthWarning> w = DriveAndWatch(Drive{});
  EXPECT_TRUE(w.empty()) << w.front().message;
}

// Reader B stops seeing tags from tag 2 on while A reads them all: with
// N = 3 the warning comes when the third missed tag (4, at x = 8 m) has
// passed both readers, naming reader 1 and the streak, once.
TEST(ReaderHealthTest, AReaderThatStopsSeeingTagsRaisesReaderMissing) {
  Drive d;
  d.sees = [](int reader, int tag) { return reader == 0 || tag < 2; };
  const std::vector<HealthWarning> w = DriveAndWatch(d);
  ASSERT_EQ(w.size(), 1u);
  EXPECT_EQ(w[0].kind, HealthWarning::Kind::kReaderMissing);
  EXPECT_EQ(w[0].reader, 1);
  EXPECT_EQ(w[0].tag_id, 4);
  EXPECT_EQ(w[0].value, 3.0);
  EXPECT_EQ(w[0].message, "reader 1 missed 3 consecutive tags the other readers read");
  ExpectRaisedAt(w[0], PassedBothAt(8.0));
}

// Missed streaks must be consecutive: B misses 2 and 3, reads 4, misses 5
// and 6: never 3 in a row, no warning. A lower N = 2 does warn, at tag 3.
TEST(ReaderHealthTest, ReaderMissingNeedsConsecutiveMisses) {
  Drive d;
  d.sees = [](int reader, int tag) {
    return reader == 0 || tag == 1 || tag == 4;
  };
  EXPECT_TRUE(DriveAndWatch(d).empty());
  HealthParams p;
  p.reader_miss_streak = 2;
  const std::vector<HealthWarning> w = DriveAndWatch(d, p);
  ASSERT_GE(w.size(), 1u);
  EXPECT_EQ(w[0].kind, HealthWarning::Kind::kReaderMissing);
  EXPECT_EQ(w[0].reader, 1);
  EXPECT_EQ(w[0].tag_id, 3);
  ExpectRaisedAt(w[0], PassedBothAt(6.0, p));
}

// Tag 3 read by neither reader: with K = 1 one tag_unread warning for it,
// with no reader (-1), once it has passed both readers; no reader is
// blamed, since neither read it.
TEST(ReaderHealthTest, ATagNeitherReaderReadsRaisesTagUnread) {
  Drive d;
  d.sees = [](int, int tag) { return tag != 3; };
  const std::vector<HealthWarning> w = DriveAndWatch(d);
  ASSERT_EQ(w.size(), 1u);
  EXPECT_EQ(w[0].kind, HealthWarning::Kind::kTagUnread);
  EXPECT_EQ(w[0].tag_id, 3);
  EXPECT_EQ(w[0].reader, -1);
  EXPECT_EQ(w[0].value, 1.0);
  EXPECT_EQ(w[0].message, "tag 3 not read by any reader over 1 passes");
  ExpectRaisedAt(w[0], PassedBothAt(6.0));
}

// With K = 2 a single unread pass is not yet a warning.
TEST(ReaderHealthTest, TagUnreadWaitsForKPasses) {
  Drive d;
  d.sees = [](int, int tag) { return tag != 3; };
  HealthParams p;
  p.unread_passes = 2;
  EXPECT_TRUE(DriveAndWatch(d, p).empty());
}

// Tag 2 lies 0.3 m short of its mapped (4, 0): the position observed at the
// zone centre midway between A's edges is 0.3 m off, above the 0.25 m
// threshold: one tag_misplaced warning (not one per reader) at A's out edge.
TEST(ReaderHealthTest, AMisplacedTagRaisesTagMisplacedOnce) {
  Drive d;
  d.actual[1].second = Vec2(3.7, 0.0);
  const std::vector<HealthWarning> w = DriveAndWatch(d);
  ASSERT_EQ(w.size(), 1u);
  EXPECT_EQ(w[0].kind, HealthWarning::Kind::kTagMisplaced);
  EXPECT_EQ(w[0].tag_id, 2);
  EXPECT_EQ(w[0].reader, 0);
  EXPECT_NEAR(w[0].value, 0.3, 0.01);
  ExpectRaisedAt(w[0], (3.7 - 0.5 + kHalfLengthM) / kSpeedMps);
  // 0.2 m off is within the threshold.
  d.actual[1].second = Vec2(3.8, 0.0);
  EXPECT_TRUE(DriveAndWatch(d).empty());
}

}  // namespace
}  // namespace furrow
