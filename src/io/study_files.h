#pragma once
// File and cell helpers shared by the study journal and outputs (private to
// furrow_io).

#include <cmath>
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

/// Writes `text` to `path` whole or not at all: to path + ".tmp", then
/// renamed. Throws std::runtime_error naming the file it cannot write.
inline void WriteFileText(const std::string& path, const std::string& text) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream f(tmp, std::ios::binary | std::ios::trunc);
    if (!f) throw std::runtime_error("cannot open '" + tmp + "' for writing");
    f << text;
    f.close();
    if (!f) throw std::runtime_error("failed writing '" + tmp + "'");
  }
  std::filesystem::rename(tmp, path);
}

}  // namespace furrow::io
