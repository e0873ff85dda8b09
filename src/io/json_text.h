#pragma once
// JSON output shared by the io writers (private to furrow_io): documents
// are built with nlohmann-json, so that every string is escaped and every
// number written in a form JSON readers accept.

#include <string>

#include <nlohmann/json.hpp>

namespace furrow::io {

/// A JSON document whose objects keep their keys in insertion order.
using Json = nlohmann::ordered_json;

/// The document as text: two-space indentation, UTF-8 kept as is, ended by
/// a newline. A string that is not valid UTF-8 (a file name given on the
/// command line in another encoding; file contents are checked at load)
/// gets U+FFFD in place of each invalid byte, so the text is always valid
/// JSON.
inline std::string DumpJson(const Json& j) {
  return j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n";
}

}  // namespace furrow::io
