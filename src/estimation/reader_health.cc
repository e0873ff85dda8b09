#include "furrow/estimation/reader_health.h"

#include <cmath>
#include <cstdio>

namespace furrow {

ReaderHealth::ReaderHealth(const HealthParams& p, std::vector<HealthReader> readers,
                           std::vector<std::pair<int, Vec2>> tags)
    : p_(p), readers_(std::move(readers)), tags_(std::move(tags)),
      cells_(readers_.size() * tags_.size()), streak_(readers_.size(), 0),
      streak_warned_(readers_.size(), 0), unread_(tags_.size(), 0),
      misplaced_warned_(tags_.size(), 0), judged_(tags_.size(), 0) {}

namespace {
Vec2 ToBody(const Pose2& q, const Vec2& w) {
  const double c = std::cos(q.yaw_rad), s = std::sin(q.yaw_rad);
  const Vec2 d = w - Vec2(q.x_m, q.y_m);
  return Vec2(c * d.x() + s * d.y(), -s * d.x() + c * d.y());
}
Vec2 ToWorld(const Pose2& q, const Vec2& b) {
  const double c = std::cos(q.yaw_rad), s = std::sin(q.yaw_rad);
  return Vec2(q.x_m + c * b.x() - s * b.y(), q.y_m + s * b.x() + c * b.y());
}
}  // namespace

void ReaderHealth::OnEdge(const TagEdge& e, TimeNs now, const Pose2& est,
                          double speed) {
  if (e.reader < 0 || e.reader >= static_cast<int>(readers_.size())) return;
  int j = -1;
  for (std::size_t k = 0; k < tags_.size(); ++k) {
    if (tags_[k].first == e.tag_id) j = static_cast<int>(k);
  }
  if (j < 0) return;
  Cell& c = cells_[static_cast<std::size_t>(e.reader) * tags_.size() + static_cast<std::size_t>(j)];
  if (e.entering) {
    c.read = true;
    c.in_s = ToSeconds(e.edge_ns);
    return;
  }
  if (c.in_s < 0.0) return;
  // Midway between the edges the tag was at the zone centre; the vehicle
  // has driven speed * (now - t_mid) since.
  const double t_mid = 0.5 * (c.in_s + ToSeconds(e.edge_ns));
  const HealthReader& r = readers_[static_cast<std::size_t>(e.reader)];
  const Vec2 body(r.offset_m.x() - speed * (ToSeconds(now) - t_mid), r.offset_m.y());
  const Vec2 seen = ToWorld(est, body);
  const double err = (seen - tags_[static_cast<std::size_t>(j)].second).norm();
  if (err > p_.misplaced_threshold_m && !misplaced_warned_[static_cast<std::size_t>(j)]) {
    misplaced_warned_[static_cast<std::size_t>(j)] = 1;
    char buf[160];
    std::snprintf(buf, sizeof(buf), "tag %d seen %.3f m from its mapped position by reader %d",
                  e.tag_id, err, e.reader);
    warnings_.push_back({HealthWarning::Kind::kTagMisplaced, now, e.reader, e.tag_id, err, buf});
  }
}

void ReaderHealth::Update(TimeNs now, const Pose2& est) {
  const std::size_t nt = tags_.size(), nr = readers_.size();
  for (std::size_t j = 0; j < nt; ++j) {
    const Vec2 b = ToBody(est, tags_[j].second);
    if (judged_[j]) {
      // A new pass starts once the tag is ahead of every reader again.
      bool ahead = true;
      for (const HealthReader& hr : readers_) {
        ahead = ahead && b.x() > hr.offset_m.x() + hr.half_length_m + p_.pass_margin_m;
      }
      if (ahead) judged_[j] = 0;
      continue;
    }
    bool all_passed = nr > 0;
    bool any_read = false, any_new_pass = false;
    for (std::size_t r = 0; r < nr; ++r) {
      Cell& c = cells_[r * nt + j];
      const HealthReader& hr = readers_[r];
      const bool behind = b.x() < hr.offset_m.x() - hr.half_length_m - p_.pass_margin_m;
      const bool across = std::fabs(b.y() - hr.offset_m.y()) <= hr.half_width_m;
      if (!c.passed && behind && across && b.x() > hr.offset_m.x() - 3.0) {
        c.passed = true;
        any_new_pass = true;
      }
      all_passed = all_passed && c.passed;
      any_read = any_read || c.read;
    }
    if (!any_new_pass || !all_passed) continue;
    // Every reader has now passed tag j: judge the pass.
    for (std::size_t r = 0; r < nr; ++r) {
      Cell& c = cells_[r * nt + j];
      if (any_read && !c.read) {
        ++streak_[r];
        if (streak_[r] >= p_.reader_miss_streak && !streak_warned_[r]) {
          streak_warned_[r] = 1;
          char buf[160];
          std::snprintf(buf, sizeof(buf),
                        "reader %zu missed %d consecutive tags the other readers read",
                        r, streak_[r]);
          warnings_.push_back({HealthWarning::Kind::kReaderMissing, now, static_cast<int>(r),
                               tags_[j].first, static_cast<double>(streak_[r]), buf});
        }
      } else if (c.read) {
        streak_[r] = 0;
        streak_warned_[r] = 0;
      }
    }
    if (!any_read) {
      ++unread_[j];
      if (unread_[j] >= p_.unread_passes) {
        char buf[160];
        std::snprintf(buf, sizeof(buf), "tag %d not read by any reader over %d passes",
                      tags_[j].first, unread_[j]);
        warnings_.push_back({HealthWarning::Kind::kTagUnread, now, -1, tags_[j].first,
                             static_cast<double>(unread_[j]), buf});
      }
    } else {
      unread_[j] = 0;
    }
    // Judged; the next pass starts when the tag is ahead again.
    for (std::size_t r = 0; r < nr; ++r) cells_[r * nt + j] = Cell{};
    judged_[j] = 1;
  }
}

}  // namespace furrow
