#pragma once
/// @file
/// The catalog of Furrow's LCM message types (lcmtypes/*.lcm, package
/// furrow_lcm): identifies raw message bytes by their fingerprint and
/// describes them as one line of text, for monitors such as `furrow spy`.
///
/// Identification uses the fingerprint alone, never the channel name: the
/// first 8 bytes of an LCM message are its type's fingerprint (big-endian,
/// equal to T::getHash() of the lcm-gen output), so a message is recognised
/// on whatever channel it was published.
///
/// Robustness: every function here takes untrusted bytes (empty, truncated,
/// oversized, random) and never throws, never reads past the buffer, and
/// never allocates more than the buffer's size for a length read from it.

#include <cstdint>
#include <string>
#include <vector>

namespace furrow {

/// What DescribeMessage() found in one raw LCM message.
struct DecodedMessage {
  /// Full type name ("furrow_lcm.pose_t"), or "" if the fingerprint is not
  /// one of the catalog's (or the message is shorter than a fingerprint).
  std::string type;
  /// True if the bytes decoded as `type`, exactly (no bytes left over).
  bool ok = false;
  /// One line of text. Decoded: the fields as space-separated key=value
  /// pairs in declaration order, e.g. "utime=1500000 stamp_ns=1500000000
  /// valid=true x_m=1.234 y_m=-0.5 yaw_rad=0.25" (integers exact, doubles
  /// with %.6g, booleans true/false, strings double-quoted with C escapes,
  /// arrays of structs as [{k=v,k=v},{...}]). Otherwise a diagnosis:
  /// "unknown type (fingerprint 0x...) N bytes" or "malformed
  /// furrow_lcm.T: ...". Never contains a newline or a control character.
  std::string text;
  /// The message's `utime` field (microseconds), when it has one and
  /// decoded.
  std::int64_t utime = 0;
  /// True if `utime` holds the message's utime field.
  bool has_utime = false;
};

/// Identifies `size` bytes at `data` by their fingerprint and decodes them.
/// Unknown fingerprint: type "", ok false, text "unknown type (fingerprint
/// 0x0123456789abcdef) N bytes". Known fingerprint but not decodable
/// (truncated, trailing bytes, impossible lengths): type set, ok false, text
/// "malformed <type>: ...". Fewer than 8 bytes, a null pointer or a negative
/// size: type "", ok false. Never throws.
DecodedMessage DescribeMessage(const std::uint8_t* data, int size);

/// The full names of every type in the catalog ("furrow_lcm.pose_t", ...),
/// in a fixed order. Every struct of lcmtypes/*.lcm is in it (a test keeps
/// it so).
const std::vector<std::string>& KnownMessageTypes();

}  // namespace furrow
