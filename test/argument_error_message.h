#pragma once
// The message of the furrow::ArgumentError a callable throws, for tests that
// check error messages: "" with a test failure when it throws something else
// or nothing.

#include <gtest/gtest.h>

#include <exception>
#include <string>

#include "furrow/core/error.h"

namespace furrow {

template <typename Fn>
std::string ArgumentErrorMessage(Fn fn) {
  try {
    fn();
  } catch (const ArgumentError& e) {
    return e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << "threw a non-ArgumentError exception: " << e.what();
    return "";
  }
  ADD_FAILURE() << "did not throw";
  return "";
}

}  // namespace furrow
