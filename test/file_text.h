#pragma once
// Whole-file and line helpers for tests that compare output files.

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace furrow_test {

/// The bytes of the file at `path` ("" if it cannot be read).
inline std::string ReadFile(const std::filesystem::path& path) {
  std::ifstream f(path, std::ios::binary);
  std::ostringstream s;
  s << f.rdbuf();
  return s.str();
}

/// `text` split at newlines (without them).
inline std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream is(text);
  for (std::string l; std::getline(is, l);) out.push_back(l);
  return out;
}

}  // namespace furrow_test
