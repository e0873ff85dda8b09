#pragma once
/// @file
/// What the libFuzzer harnesses share: a private copy of config/ in a
/// temporary directory, so that an input written beside the shipped files
/// resolves its relative references (../vehicles/lego_nxt.yaml,
/// data/lego_commands.csv) without touching the source tree, and the rule
/// for exceptions.
///
/// The rule: a reader of untrusted input either returns or throws
/// furrow::InputError (file, line, field). Any other exception escaping it
/// is a finding (an input error that is not converted, or a library
/// precondition the reader did not check first): the harness prints it and
/// aborts, and libFuzzer keeps the input as a crash.

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <string>
#include <typeinfo>

#include "furrow/core/error.h"

namespace furrow::fuzz {

/// A temporary copy of the source tree's config/ (scenarios, studies,
/// vehicles and their data), made on first use and removed at exit.
inline const std::filesystem::path& ConfigCopy() {
  static const std::filesystem::path dir = [] {
    namespace fs = std::filesystem;
    std::string pattern =
        (fs::temp_directory_path() / "furrow-fuzz-XXXXXX").string();
    if (mkdtemp(pattern.data()) == nullptr) {
      std::perror("furrow fuzz: mkdtemp");
      std::abort();
    }
    const fs::path root(pattern);
    fs::copy(fs::path(FURROW_SOURCE_DIR) / "config", root / "config",
             fs::copy_options::recursive);
    static const fs::path to_remove = root;
    std::atexit([] {
      std::error_code ec;
      fs::remove_all(to_remove, ec);
    });
    return root / "config";
  }();
  return dir;
}

/// Writes `size` bytes to `path`, replacing it.
inline void WriteInput(const std::filesystem::path& path, const std::uint8_t* data,
                       std::size_t size) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data),
            static_cast<std::streamsize>(size));
  if (!out) {
    std::fprintf(stderr, "furrow fuzz: cannot write %s\n", path.c_str());
    std::abort();
  }
}

/// Calls `f`; an InputError is the documented answer to bad input and is
/// dropped, any other exception aborts with its type and message.
template <class F>
void ExpectOnlyInputErrors(const char* what, F&& f) {
  try {
    f();
  } catch (const InputError&) {
  } catch (const std::exception& e) {
    std::fprintf(stderr, "furrow fuzz: %s let a %s escape: %s\n", what,
                 typeid(e).name(), e.what());
    std::abort();
  }
}

}  // namespace furrow::fuzz
