#pragma once
/// @file
/// UTF-8 validation of input text. Every text file Furrow reads (YAML,
/// CSV, URDF) must be UTF-8, so that the names and labels it copies into
/// its outputs (summary.json, CSV headers, LCM strings) are valid text.

#include <cstddef>
#include <string>
#include <string_view>

#include "furrow/core/error.h"

namespace furrow {

/// Byte offset of the first byte of `text` that is not part of a
/// well-formed UTF-8 sequence (RFC 3629: 1 to 4 bytes, no overlong forms,
/// no UTF-16 surrogates U+D800..U+DFFF, nothing above U+10FFFF), or
/// std::string_view::npos when the whole text is valid.
inline std::size_t FirstInvalidUtf8(std::string_view text) {
  const std::size_t n = text.size();
  std::size_t i = 0;
  while (i < n) {
    const auto b0 = static_cast<unsigned char>(text[i]);
    if (b0 < 0x80) {
      ++i;
      continue;
    }
    std::size_t len = 0;
    unsigned char lo = 0x80, hi = 0xBF;  // range of the second byte
    if (b0 >= 0xC2 && b0 <= 0xDF) {
      len = 2;
    } else if (b0 >= 0xE0 && b0 <= 0xEF) {
      len = 3;
      if (b0 == 0xE0) lo = 0xA0;  // no overlong 3-byte forms
      if (b0 == 0xED) hi = 0x9F;  // no surrogates
    } else if (b0 >= 0xF0 && b0 <= 0xF4) {
      len = 4;
      if (b0 == 0xF0) lo = 0x90;  // no overlong 4-byte forms
      if (b0 == 0xF4) hi = 0x8F;  // nothing above U+10FFFF
    } else {
      return i;  // a continuation byte, an overlong C0/C1 lead, or F5..FF
    }
    if (i + 1 >= n) return i;
    const auto b1 = static_cast<unsigned char>(text[i + 1]);
    if (b1 < lo || b1 > hi) return i;
    for (std::size_t k = 2; k < len; ++k) {
      if (i + k >= n) return i;
      const auto bk = static_cast<unsigned char>(text[i + k]);
      if (bk < 0x80 || bk > 0xBF) return i;
    }
    i += len;
  }
  return std::string_view::npos;
}

/// The 1-based line and column of byte `offset` in `text`: lines end at
/// '\n'; the column counts UTF-8 characters (lead bytes) before the
/// offset on its line, plus one.
struct TextPosition {
  int line = 1;    ///< 1-based line.
  int column = 1;  ///< 1-based character column.
};

/// The position of byte `offset` (<= text.size()) of `text`.
inline TextPosition PositionOfByte(std::string_view text, std::size_t offset) {
  TextPosition p;
  for (std::size_t i = 0; i < offset && i < text.size(); ++i) {
    const auto b = static_cast<unsigned char>(text[i]);
    if (b == '\n') {
      ++p.line;
      p.column = 1;
    } else if ((b & 0xC0) != 0x80) {
      ++p.column;
    }
  }
  return p;
}

/// The problem text for an invalid byte: "invalid UTF-8 byte 0xE9;
/// expected UTF-8 text (was the file saved as Latin-1 or Windows-1252?)".
inline std::string InvalidUtf8Problem(unsigned char byte) {
  static const char kHex[] = "0123456789ABCDEF";
  std::string s = "invalid UTF-8 byte 0x";
  s += kHex[byte >> 4];
  s += kHex[byte & 0xF];
  s += "; expected UTF-8 text (was the file saved as Latin-1 or "
       "Windows-1252?)";
  return s;
}

/// Throws InputError at the line and column of the first invalid byte of
/// `text` (the contents of `file`), if there is one.
inline void RequireUtf8(std::string_view text, const std::string& file) {
  const std::size_t bad = FirstInvalidUtf8(text);
  if (bad == std::string_view::npos) return;
  const TextPosition at = PositionOfByte(text, bad);
  throw InputError(SourceLocation{file, at.line, at.column}, "",
                   InvalidUtf8Problem(static_cast<unsigned char>(text[bad])));
}

}  // namespace furrow
