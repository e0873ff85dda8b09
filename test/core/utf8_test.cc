// UTF-8 validation (RFC 3629), checked on the boundary cases of the
// encoding: the first and last code point of each length, overlong forms,
// surrogates, code points above U+10FFFF and truncated sequences.

#include "furrow/core/utf8.h"

#include <gtest/gtest.h>

#include <string>

#include "../input_error_message.h"

namespace furrow {
namespace {

constexpr std::size_t kValid = std::string_view::npos;

TEST(Utf8Test, AcceptsEveryLengthAtItsBoundaries) {
  for (const char* s : {"", "plain ascii\n\t", "\x7F",       // U+007F
                        "\xC2\x80", "\xDF\xBF",              // U+0080, U+07FF
                        "\xE0\xA0\x80", "\xEF\xBF\xBF",      // U+0800, U+FFFF
                        "\xED\x9F\xBF", "\xEE\x80\x80",      // U+D7FF, U+E000
                        "\xF0\x90\x80\x80", "\xF4\x8F\xBF\xBF",  // U+10000, U+10FFFF
                        "r\xC3\xA9seau", "\xEF\xBB\xBF" "bom"}) {
    EXPECT_EQ(FirstInvalidUtf8(s), kValid) << s;
  }
}

TEST(Utf8Test, RejectsMalformedSequencesAtTheirFirstByte) {
  struct Case {
    std::string text;
    std::size_t offset;
  };
  const Case cases[] = {
      {"r\xE9seau", 1},               // Latin-1 e-acute
      {"ab\x80", 2},                  // a lone continuation byte
      {"\xC0\xAF", 0},                // overlong '/'
      {"\xC1\xBF", 0},                // overlong U+007F
      {"\xE0\x9F\xBF", 0},            // overlong U+07FF
      {"\xF0\x8F\xBF\xBF", 0},        // overlong U+FFFF
      {"\xED\xA0\x80", 0},            // surrogate U+D800
      {"\xED\xBF\xBF", 0},            // surrogate U+DFFF
      {"\xF4\x90\x80\x80", 0},        // U+110000
      {"\xF5\x80\x80\x80", 0},        // lead byte above F4
      {"\xFF", 0},
      {"ok\xC3", 2},                  // truncated at the end
      {"\xE2\x82x", 0},               // a 3-byte sequence cut short
      {"\xF0\x9F\x98", 0},            // a 4-byte sequence cut short
      {std::string("a\0\xFE", 3), 2},  // NUL is valid; FE is not
  };
  for (const Case& c : cases) {
    EXPECT_EQ(FirstInvalidUtf8(c.text), c.offset) << c.text;
  }
}

TEST(Utf8Test, PositionCountsLinesAndCharacters) {
  const std::string text = "a: 1\nn\xC3\xA9: \xE9";
  const std::size_t bad = FirstInvalidUtf8(text);
  ASSERT_EQ(bad, 10u);
  const TextPosition p = PositionOfByte(text, bad);
  EXPECT_EQ(p.line, 2);
  EXPECT_EQ(p.column, 5);  // n, e-acute, ':', ' ', then the bad byte
}

TEST(Utf8Test, RequireUtf8ThrowsAtTheByteWithItsValue) {
  const std::string msg = InputErrorMessage(
      [] { RequireUtf8("name: x\nvehicle: caf\xE9\n", "s.yaml"); });
  EXPECT_EQ(msg,
            "s.yaml:2:13: invalid UTF-8 byte 0xE9; expected UTF-8 text (was the "
            "file saved as Latin-1 or Windows-1252?)");
  EXPECT_NO_THROW(RequireUtf8("caf\xC3\xA9", "s.yaml"));
}

}  // namespace
}  // namespace furrow
