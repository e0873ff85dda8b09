#pragma once
// A word in single quotes for /bin/sh, for tests that run the CLI through
// std::system.

#include <string>

namespace furrow_test {

/// `s` quoted so that /bin/sh passes it as one word, unchanged.
inline std::string ShellQuote(const std::string& s) {
  std::string q = "'";
  for (char c : s) {
    if (c == '\'') {
      q += "'\\''";
    } else {
      q += c;
    }
  }
  return q + "'";
}

}  // namespace furrow_test
