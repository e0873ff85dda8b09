#include "furrow/lcm/event_log.h"

#include <lcm/eventlog.h>
#include <sys/stat.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <string>
#include <utility>

#include "furrow/core/error.h"

namespace furrow {

namespace {

std::string SystemReason(int err) {
  return err != 0 ? std::string(std::strerror(err)) : "unknown error";
}

std::string Quoted(const std::string& path) { return "'" + path + "'"; }

std::uint32_t BigEndian32(const unsigned char* p) {
  return (std::uint32_t{p[0]} << 24) | (std::uint32_t{p[1]} << 16) |
         (std::uint32_t{p[2]} << 8) | std::uint32_t{p[3]};
}

std::uint64_t BigEndian64(const unsigned char* p) {
  return (std::uint64_t{BigEndian32(p)} << 32) | BigEndian32(p + 4);
}

std::string Hex32(std::uint32_t v) {
  char s[16];
  std::snprintf(s, sizeof s, "0x%08X", static_cast<unsigned>(v));
  return s;
}

}  // namespace

// ---- LcmLogWriter -----------------------------------------------------------

struct LcmLogWriter::Impl {
  lcm_eventlog_t* log = nullptr;

  ~Impl() {
    if (log != nullptr) lcm_eventlog_destroy(log);
  }
};

LcmLogWriter::LcmLogWriter(const std::string& path)
    : impl_(std::make_unique<Impl>()), path_(path) {
  errno = 0;
  impl_->log = lcm_eventlog_create(path.c_str(), "w");
  if (impl_->log == nullptr) {
    const int err = errno;
    throw std::runtime_error("cannot open LCM log " + Quoted(path) +
                             " for writing: " + SystemReason(err));
  }
}

LcmLogWriter::~LcmLogWriter() = default;
LcmLogWriter::LcmLogWriter(LcmLogWriter&& other) noexcept = default;
LcmLogWriter& LcmLogWriter::operator=(LcmLogWriter&& other) noexcept = default;

bool LcmLogWriter::is_open() const {
  return impl_ != nullptr && impl_->log != nullptr;
}

void LcmLogWriter::Write(const std::string& channel, std::int64_t timestamp_us,
                         const void* data, int size) {
  if (!is_open()) {
    throw std::runtime_error("LCM log " + Quoted(path_) +
                             " is closed: cannot write on channel '" + channel +
                             "'");
  }
  if (!error_.empty()) throw std::runtime_error(error_);
  if (channel.empty() ||
      channel.size() > static_cast<std::size_t>(kMaxLogWriteChannelBytes)) {
    throw ArgumentError(
        "LCM log " + Quoted(path_) + ": channel '" + channel + "' has " +
        std::to_string(channel.size()) + " bytes; it must have 1 to " +
        std::to_string(kMaxLogWriteChannelBytes));
  }
  if (size < 0 || (data == nullptr && size > 0)) {
    throw ArgumentError("LCM log " + Quoted(path_) + ": channel '" +
                                channel + "': invalid data (size " +
                                std::to_string(size) + ")");
  }
  lcm_eventlog_event_t event{};
  event.timestamp = timestamp_us;
  event.channellen = static_cast<std::int32_t>(channel.size());
  event.datalen = size;
  // LCM only reads through these pointers.
  event.channel = const_cast<char*>(channel.data());
  event.data = const_cast<void*>(data);
  errno = 0;
  if (lcm_eventlog_write_event(impl_->log, &event) != 0) {
    Fail("cannot write event " + std::to_string(events_written_) +
             " to LCM log " + Quoted(path_),
         errno);
  }
  ++events_written_;
  bytes_written_ +=
      kLogEventHeaderBytes + static_cast<std::int64_t>(channel.size()) + size;
}

void LcmLogWriter::Flush() {
  if (!is_open()) return;
  if (!error_.empty()) throw std::runtime_error(error_);
  errno = 0;
  if (std::fflush(impl_->log->f) != 0) {
    Fail("cannot flush LCM log " + Quoted(path_), errno);
  }
}

void LcmLogWriter::Close() {
  if (!is_open()) return;
  errno = 0;
  const bool flushed = std::fflush(impl_->log->f) == 0;
  const int err = errno;
  lcm_eventlog_destroy(impl_->log);
  impl_->log = nullptr;
  if (!error_.empty()) {
    throw std::runtime_error(error_ + " (the log is incomplete)");
  }
  if (!flushed) Fail("cannot write the end of LCM log " + Quoted(path_), err);
}

void LcmLogWriter::Fail(const std::string& what, int err) {
  error_ = what + ": " + SystemReason(err);
  throw std::runtime_error(error_);
}

void LcmLogWriter::ThrowNotEncodable(const std::string& channel) const {
  throw ArgumentError(
      "LCM log " + Quoted(path_) + ": the message for channel '" + channel +
      "' cannot be encoded (e.g. an array length disagrees with its count)");
}

// ---- LcmLogReader -----------------------------------------------------------

LcmLogReader::LcmLogReader(const std::string& path) : path_(path) {
  errno = 0;
  file_ = std::fopen(path.c_str(), "rb");
  if (file_ == nullptr) {
    const int err = errno;
    throw std::runtime_error("cannot open LCM log " + Quoted(path) +
                             " for reading: " + SystemReason(err));
  }
  struct stat st {};
  std::string why;
  if (fstat(fileno(file_), &st) != 0) {
    why = SystemReason(errno);
  } else if (S_ISDIR(st.st_mode)) {
    why = SystemReason(EISDIR);
  } else if (!S_ISREG(st.st_mode)) {
    why = "not a regular file";
  }
  if (!why.empty()) {
    std::fclose(file_);
    file_ = nullptr;
    throw std::runtime_error("cannot open LCM log " + Quoted(path) +
                             " for reading: " + why);
  }
  file_size_ = static_cast<std::int64_t>(st.st_size);
}

LcmLogReader::~LcmLogReader() {
  if (file_ != nullptr) std::fclose(file_);
}

LcmLogReader::LcmLogReader(LcmLogReader&& other) noexcept
    : file_(std::exchange(other.file_, nullptr)),
      path_(std::move(other.path_)),
      error_(std::move(other.error_)),
      file_size_(other.file_size_),
      offset_(other.offset_),
      events_read_(other.events_read_) {}

LcmLogReader& LcmLogReader::operator=(LcmLogReader&& other) noexcept {
  if (this != &other) {
    if (file_ != nullptr) std::fclose(file_);
    file_ = std::exchange(other.file_, nullptr);
    path_ = std::move(other.path_);
    error_ = std::move(other.error_);
    file_size_ = other.file_size_;
    offset_ = other.offset_;
    events_read_ = other.events_read_;
  }
  return *this;
}

bool LcmLogReader::Fail(const std::string& why) {
  error_ = path_ + ": " + why;
  return false;
}

bool LcmLogReader::Next(LogRecord* out) {
  if (file_ == nullptr || !error_.empty() || out == nullptr) return false;
  // Built only for a message: a clean read allocates nothing.
  const auto where = [this] {
    return "event " + std::to_string(events_read_) + " at byte " +
           std::to_string(offset_);
  };
  const std::int64_t left = file_size_ - offset_;
  if (left <= 0) return false;  // the clean end

  unsigned char h[kLogEventHeaderBytes];
  if (left < kLogEventHeaderBytes) {
    return Fail("the log ends inside the header of " + where() + " (" +
                std::to_string(left) + " of its " +
                std::to_string(kLogEventHeaderBytes) + " bytes are there)");
  }
  if (std::fread(h, 1, sizeof h, file_) != sizeof h) {
    return Fail("read error in the header of " + where());
  }
  const std::uint32_t sync = BigEndian32(h);
  if (sync != kLogSyncWord) {
    return Fail("no sync word at " + where() + " (found " + Hex32(sync) +
                ", expected " + Hex32(kLogSyncWord) +
                "): the log is corrupt or not an LCM log");
  }
  const auto event_number = static_cast<std::int64_t>(BigEndian64(h + 4));
  const auto timestamp_us = static_cast<std::int64_t>(BigEndian64(h + 12));
  const auto channel_len = static_cast<std::int32_t>(BigEndian32(h + 20));
  const auto data_len = static_cast<std::int32_t>(BigEndian32(h + 24));
  if (channel_len <= 0 || channel_len > kMaxLogReadChannelBytes) {
    return Fail(where() + " has an impossible channel length " +
                std::to_string(channel_len) + " (1 to " +
                std::to_string(kMaxLogReadChannelBytes) +
                "): the log is corrupt");
  }
  if (data_len < 0) {
    return Fail(where() + " has an impossible data length " +
                std::to_string(data_len) + ": the log is corrupt");
  }
  const std::int64_t needed =
      std::int64_t{kLogEventHeaderBytes} + channel_len + std::int64_t{data_len};
  if (needed > left) {
    return Fail("the log ends inside " + where() + " (the event needs " +
                std::to_string(needed) + " bytes, " + std::to_string(left) +
                " are left)");
  }
  out->channel.resize(static_cast<std::size_t>(channel_len));
  out->data.resize(static_cast<std::size_t>(data_len));
  if (std::fread(out->channel.data(), 1, out->channel.size(), file_) !=
          out->channel.size() ||
      std::fread(out->data.data(), 1, out->data.size(), file_) !=
          out->data.size()) {
    return Fail("read error inside " + where() +
                " (did the file change while it was read?)");
  }
  out->event_number = event_number;
  out->timestamp_us = timestamp_us;
  offset_ += needed;
  ++events_read_;
  return true;
}

}  // namespace furrow
