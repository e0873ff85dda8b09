#include "integer_option.h"

#include <charconv>
#include <system_error>

namespace furrow_cli {

namespace {

// true if `text` is an optional '-' then only digits, and its value lies in
// [min, max] (both decimal strings of the bounds given as integers).
bool InRange(const std::string& text, std::int64_t min, std::uint64_t max) {
  if (text.empty()) return false;
  const char* first = text.data();
  const char* last = text.data() + text.size();
  if (text[0] == '-') {
    if (text.size() == 1 || text[1] < '0' || text[1] > '9') return false;
    std::int64_t v = 0;
    const auto r = std::from_chars(first, last, v);
    return r.ec == std::errc() && r.ptr == last && v >= min &&
           (v < 0 || static_cast<std::uint64_t>(v) <= max);
  }
  if (text[0] < '0' || text[0] > '9') return false;
  std::uint64_t v = 0;
  const auto r = std::from_chars(first, last, v);
  return r.ec == std::errc() && r.ptr == last && v <= max &&
         (min <= 0 || v >= static_cast<std::uint64_t>(min));
}

}  // namespace

CLI::Validator IntegerIn(std::int64_t min, std::uint64_t max) {
  const std::string range = std::to_string(min) + ".." + std::to_string(max);
  return CLI::Validator(
      [min, max, range](std::string& text) -> std::string {
        if (InRange(text, min, max)) return "";
        return text + ": expected an integer in " + range;
      },
      "INT in " + range);
}

}  // namespace furrow_cli
