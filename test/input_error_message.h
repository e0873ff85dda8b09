#pragma once
// The furrow::InputError a callable throws, for tests that check that a load
// names the file, line, field or value it rejects: an empty InputError (what()
// "", where() unknown) with a test failure when it throws something else or
// nothing.

#include <gtest/gtest.h>

#include <exception>
#include <string>

#include "furrow/core/error.h"

namespace furrow {

/// The InputError that fn() throws; records a test failure (and returns an
/// empty error) if it throws nothing or another type.
template <typename Fn>
InputError CatchInputError(Fn fn) {
  try {
    fn();
  } catch (const InputError& e) {
    return e;
  } catch (const std::exception& e) {
    ADD_FAILURE() << "threw a non-InputError exception: " << e.what();
    return InputError({}, "", "");
  }
  ADD_FAILURE() << "did not throw";
  return InputError({}, "", "");
}

/// The what() of the InputError that fn() throws; "" with a test failure if
/// it throws nothing or another type.
template <typename Fn>
std::string InputErrorMessage(Fn fn) {
  return CatchInputError(fn).what();
}

}  // namespace furrow
