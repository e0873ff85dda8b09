#pragma once
// File and cell helpers shared by the study journal and outputs (private to
// furrow_io).

#include <fcntl.h>
#include <sys/types.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>

#include "furrow/dse/design_space.h"

namespace furrow::io {

/// A number cell: FormatExact (round-trips exactly), "" for NaN or inf.
inline std::string StudyNumber(double v) {
  return std::isfinite(v) ? FormatExact(v) : std::string();
}

/// The bytes of the file at `path` ("" if it cannot be read).
inline std::string ReadFileText(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  std::ostringstream os;
  os << f.rdbuf();
  return os.str();
}

/// Writes all of `data` to `fd` (retrying short writes and EINTR); false
/// with errno set when the system refuses (ENOSPC, EFBIG, EIO, ...).
inline bool WriteAll(int fd, const char* data, std::size_t size) {
  while (size > 0) {
    const ssize_t n = ::write(fd, data, size);
    if (n < 0) {
      if (errno == EINTR) continue;
      return false;
    }
    if (n == 0) {
      errno = EIO;
      return false;
    }
    data += n;
    size -= static_cast<std::size_t>(n);
  }
  return true;
}

/// "cannot write 'path': <the system's reason>" for the current errno.
inline std::string CannotWrite(const std::string& path) {
  return "cannot write '" + path + "': " + std::strerror(errno);
}

/// How WriteFileText ends a file before renaming it into place.
enum class Durability {
  kSynced,   ///< fsync'd: on disk before it replaces the old file (studies).
  kAtomic,   ///< Not fsync'd: readers see the old file or the whole new
             ///< one, but a power cut may lose it (a run's files, cheap to
             ///< make again; an fsync costs milliseconds, a run's 7 of them
             ///< several times the simulation).
};

/// Writes `text` to `path` whole or not at all: to path + ".tmp", written
/// and closed (every step checked; fsync'd for kSynced), then renamed over
/// `path`. On failure (a full disk, a file-size limit) the temporary file
/// is removed, `path` is unchanged, and std::runtime_error names the file
/// and the system's reason.
inline void WriteFileText(const std::string& path, const std::string& text,
                          Durability durability = Durability::kSynced) {
  const std::string tmp = path + ".tmp";
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) throw std::runtime_error(CannotWrite(tmp));
  if (!WriteAll(fd, text.data(), text.size()) ||
      (durability == Durability::kSynced && ::fsync(fd) != 0)) {
    const std::string why = CannotWrite(tmp);
    ::close(fd);
    ::unlink(tmp.c_str());
    throw std::runtime_error(why);
  }
  if (::close(fd) != 0) {
    const std::string why = CannotWrite(tmp);
    ::unlink(tmp.c_str());
    throw std::runtime_error(why);
  }
  if (::rename(tmp.c_str(), path.c_str()) != 0) {
    const std::string why = "cannot rename '" + tmp + "' to '" + path + "': " +
                            std::strerror(errno);
    ::unlink(tmp.c_str());
    throw std::runtime_error(why);
  }
}

}  // namespace furrow::io
