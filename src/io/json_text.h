#pragma once
// JSON text helpers shared by the io writers (private to furrow_io).

#include <cstdio>
#include <string>

namespace furrow::io {

/// A JSON string literal: quotes, backslashes and control characters
/// escaped (\uXXXX for those without a short form).
inline std::string JsonQuote(const std::string& s) {
  std::string o = "\"";
  for (char c : s) {
    switch (c) {
      case '"': o += "\\\""; break;
      case '\\': o += "\\\\"; break;
      case '\n': o += "\\n"; break;
      case '\t': o += "\\t"; break;
      case '\r': o += "\\r"; break;
      default:
        if (static_cast<unsigned char>(c) < 0x20) {
          char buf[8];
          std::snprintf(buf, sizeof(buf), "\\u%04x", static_cast<unsigned>(static_cast<unsigned char>(c)));
          o += buf;
        } else {
          o += c;
        }
    }
  }
  return o + "\"";
}

}  // namespace furrow::io
