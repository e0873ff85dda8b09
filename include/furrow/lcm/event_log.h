#pragma once
/// @file
/// LCM event logs: writing and reading the files that lcm-logger writes and
/// lcm-logplayer, lcm-spy and lcm-logplayer-gui read.
///
/// The format (LCM's eventlog): a file is a sequence of events, each
///
///     uint32 sync word 0xEDA1DA01 | int64 event number | int64 timestamp (us)
///     | int32 channel length | int32 data length | channel bytes | data bytes
///
/// with every integer big-endian and no padding, index or trailer. The
/// writer uses LCM's own eventlog API; the reader parses the format itself,
/// because LCM 1.3.1's reader crashes on a corrupt data length and reports
/// neither where nor why it stopped.
///
/// Determinism: the caller gives every timestamp (a simulation passes its
/// simulated microseconds), and the file holds nothing else that varies, so
/// the same events give a byte-identical file on every run.
///
/// Not thread-safe: use one writer or reader from one thread.

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "furrow/lcm/lcm_bridge.h"

namespace furrow {

/// Size of one event's fixed header: sync word, event number, timestamp,
/// channel length, data length.
inline constexpr int kLogEventHeaderBytes = 4 + 8 + 8 + 4 + 4;
/// The sync word that starts every event.
inline constexpr std::uint32_t kLogSyncWord = 0xEDA1DA01u;
/// Longest channel the writer accepts: LCM's channel-name limit
/// (LCM_MAX_CHANNEL_NAME_LENGTH), so that lcm-logplayer can republish it.
inline constexpr int kMaxLogWriteChannelBytes = 63;
/// Longest channel the reader accepts: the limit of LCM's own log reader
/// (a length of 1000 or more is taken for corruption there too).
inline constexpr int kMaxLogReadChannelBytes = 999;

/// Writes an LCM event log. Events are numbered 0, 1, 2, ... in the order
/// written. Example:
///
///     LcmLogWriter log("run.lcmlog");
///     log.Write("FURROW_POSE", t_ns / 1000, pose_msg);
///     log.Close();
class LcmLogWriter {
 public:
  /// Creates (or truncates) the file at `path`. Throws std::runtime_error
  /// naming the path and the system's reason if it cannot be opened.
  explicit LcmLogWriter(const std::string& path);
  /// Closes the file; an error at this point is swallowed (call Close()
  /// first to see it).
  ~LcmLogWriter();
  LcmLogWriter(const LcmLogWriter&) = delete;
  LcmLogWriter& operator=(const LcmLogWriter&) = delete;
  /// Moves the open file; the moved-from writer is closed.
  LcmLogWriter(LcmLogWriter&& other) noexcept;
  /// Closes this writer's file (errors swallowed) and takes `other`'s.
  LcmLogWriter& operator=(LcmLogWriter&& other) noexcept;

  /// Appends one event of `size` raw bytes on `channel`, stamped
  /// `timestamp_us` (lcm-logplayer replays in timestamp order, so give
  /// non-decreasing values). Throws ArgumentError (naming the path
  /// and channel) for an empty channel, one longer than
  /// kMaxLogWriteChannelBytes, a negative size or null data with size > 0
  /// (nothing is written); std::runtime_error naming the path if the file is
  /// closed, the write fails, or an earlier write or flush failed (see
  /// error()). No heap allocation.
  void Write(const std::string& channel, std::int64_t timestamp_us,
             const void* data, int size);

  /// Encodes a generated message (furrow_lcm::*_t) and appends it as one
  /// event. Throws ArgumentError if the message cannot be encoded
  /// (e.g. vision_t.count disagrees with its landmarks), otherwise as the
  /// raw Write. Reuses one buffer: no heap allocation once it has grown to
  /// the largest message.
  template <class Msg>
  void Write(const std::string& channel, std::int64_t timestamp_us,
             const Msg& msg);

  /// Pushes buffered events to the operating system. Throws
  /// std::runtime_error naming the path on failure (e.g. a full disk) or if
  /// an earlier write failed.
  void Flush();
  /// Flushes and closes the file; later writes throw. Throws
  /// std::runtime_error naming the path if the final flush fails or any
  /// earlier write or flush failed, since the log is then incomplete (the
  /// file is closed all the same). Closing again is a no-op.
  void Close();

  /// True until Close() (or a move out of this writer).
  bool is_open() const;
  /// Empty until a write or flush fails; then the first failure's message.
  /// A failure is final: stdio may have dropped buffered events, so every
  /// later Write, Flush and the first Close throw it again.
  const std::string& error() const { return error_; }
  /// Events and bytes (headers included: the file's size once flushed)
  /// written so far.
  std::int64_t events_written() const { return events_written_; }
  std::int64_t bytes_written() const { return bytes_written_; }
  /// The path given to the constructor.
  const std::string& path() const { return path_; }

 private:
  [[noreturn]] void ThrowNotEncodable(const std::string& channel) const;
  [[noreturn]] void Fail(const std::string& what, int err);

  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::string path_;
  std::vector<std::uint8_t> buffer_;
  std::string error_;
  std::int64_t events_written_ = 0;
  std::int64_t bytes_written_ = 0;
};

/// One event read from a log.
struct LogRecord {
  /// The event number stored in the file (0, 1, ... for logs written by
  /// LcmLogWriter or lcm-logger).
  std::int64_t event_number = 0;
  /// The stored timestamp, microseconds.
  std::int64_t timestamp_us = 0;
  /// The channel the event was logged on.
  std::string channel;
  /// The message bytes, as published.
  std::vector<std::uint8_t> data;
};

/// Reads an LCM event log, one event at a time, from any writer of the
/// format. A truncated or corrupt file never crashes the reader nor makes it
/// allocate more than the file's size: Next() returns the events before the
/// damage intact, then false, and error() says where and why it stopped.
class LcmLogReader {
 public:
  /// Opens `path`. Throws std::runtime_error naming the path and the
  /// system's reason if it cannot be opened (or is a directory).
  explicit LcmLogReader(const std::string& path);
  ~LcmLogReader();
  LcmLogReader(const LcmLogReader&) = delete;
  LcmLogReader& operator=(const LcmLogReader&) = delete;
  /// Moves the open file; the moved-from reader reads nothing.
  LcmLogReader(LcmLogReader&& other) noexcept;
  /// Closes this reader's file and takes `other`'s.
  LcmLogReader& operator=(LcmLogReader&& other) noexcept;

  /// Reads the next event into *out (reusing its capacity: once the first
  /// event has been read, no allocation when the record is reused and has
  /// held an event as large). Returns
  /// false at the clean end of the file, or at the first damaged event, in
  /// which case error() is set and every later call returns false too.
  bool Next(LogRecord* out);

  /// Empty while the file reads cleanly; otherwise why reading stopped,
  /// naming the file, the event (counted from 0 in file order) and the byte
  /// offset where it starts, e.g. "x.lcmlog: the log ends inside event 17 at
  /// byte 1234 (the event needs 132 bytes, 40 are left)".
  const std::string& error() const { return error_; }
  /// True if reading stopped at damage (error() is not empty).
  bool failed() const { return !error_.empty(); }
  /// Events returned so far.
  std::int64_t events_read() const { return events_read_; }
  /// Offset of the next event to read (after an error: of the damaged one).
  std::int64_t byte_offset() const { return offset_; }
  /// Size of the file when it was opened.
  std::int64_t file_size() const { return file_size_; }
  /// The path given to the constructor.
  const std::string& path() const { return path_; }

 private:
  bool Fail(const std::string& why);

  std::FILE* file_ = nullptr;
  std::string path_;
  std::string error_;
  std::int64_t file_size_ = 0;
  std::int64_t offset_ = 0;
  std::int64_t events_read_ = 0;
};

/// Decodes a record's bytes as Msg. False (and *msg unspecified) when they
/// are not exactly one encoded Msg: another type's fingerprint, too few or
/// too many bytes, an impossible array length.
template <class Msg>
bool Decode(const LogRecord& record, Msg* msg) {
  return lcm_detail::Decode(record.data.data(),
                            static_cast<int>(record.data.size()), msg);
}

// ---- implementation ---------------------------------------------------------

template <class Msg>
void LcmLogWriter::Write(const std::string& channel, std::int64_t timestamp_us,
                         const Msg& msg) {
  if (!lcm_detail::Encodable(msg)) ThrowNotEncodable(channel);
  const int n = msg.getEncodedSize();
  if (n < 0) ThrowNotEncodable(channel);
  if (buffer_.size() < static_cast<std::size_t>(n)) {
    buffer_.resize(static_cast<std::size_t>(n));
  }
  if (msg.encode(buffer_.data(), 0, n) != n) ThrowNotEncodable(channel);
  Write(channel, timestamp_us, buffer_.data(), n);
}

}  // namespace furrow
