#pragma once
/// @file
/// A reader-health warning (estimation/reader_health.h raises them): plain
/// data in core, so that the LCM layer carries it as event_t
/// (lcm/contract_messages.h) without a mirror struct.

#include <initializer_list>
#include <string>

#include "furrow/core/time.h"

namespace furrow {

/// A warning raised by the reader-health monitor or the feeding sequence.
struct HealthWarning {
  /// What was found: a reader missing tags others read, a tag away from
  /// its mapped position, a tag no reader read; a feeding arm that cannot
  /// reach its row's placement (value: the reach needed, m).
  enum class Kind { kReaderMissing, kTagMisplaced, kTagUnread, kArmUnreachable };
  Kind kind = Kind::kReaderMissing;  ///< What was found.
  TimeNs t_ns = 0;                   ///< When it was raised.
  int reader = -1;                   ///< Reader index, -1 if none.
  int tag_id = -1;                   ///< Tag id, -1 if none.
  double value = 0.0;   ///< Streak length, position error (m) or passes.
  std::string message;  ///< Human-readable text.
  friend bool operator==(const HealthWarning&, const HealthWarning&) = default;
};

/// The kind's machine-readable name (event_t::kind): "reader_missing",
/// "tag_misplaced", "tag_unread" or "arm_unreachable".
constexpr const char* HealthWarningKindName(HealthWarning::Kind kind) {
  switch (kind) {
    case HealthWarning::Kind::kReaderMissing: return "reader_missing";
    case HealthWarning::Kind::kTagMisplaced: return "tag_misplaced";
    case HealthWarning::Kind::kTagUnread: return "tag_unread";
    case HealthWarning::Kind::kArmUnreachable: return "arm_unreachable";
  }
  return "";
}

/// The kind named `name` (HealthWarningKindName) into *kind; false, and
/// *kind untouched, for any other name.
inline bool ParseHealthWarningKind(const std::string& name,
                                   HealthWarning::Kind* kind) {
  for (HealthWarning::Kind k :
       {HealthWarning::Kind::kReaderMissing, HealthWarning::Kind::kTagMisplaced,
        HealthWarning::Kind::kTagUnread, HealthWarning::Kind::kArmUnreachable}) {
    if (name == HealthWarningKindName(k)) {
      *kind = k;
      return true;
    }
  }
  return false;
}

}  // namespace furrow
