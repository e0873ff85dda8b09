#pragma once
// Reading a JSON file the program wrote, for tests that check its values at
// exact paths (`s.at("pacing").at("target_factor")`) rather than search its
// text for the first occurrence of a key.

#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "file_text.h"

namespace furrow_test {

/// The document in the file at `path`. A file that is missing, empty or not
/// valid JSON (RFC 8259, UTF-8) records a test failure naming the file and
/// the parser's message, and gives a null document, so that looking a key
/// up in it with `at` fails the test too.
inline nlohmann::json ReadJson(const std::filesystem::path& path) {
  const std::string text = ReadFile(path);
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    ADD_FAILURE() << path.string() << ": not a JSON document (" << text.size()
                  << " bytes): " << e.what();
    return nullptr;
  }
}

}  // namespace furrow_test
