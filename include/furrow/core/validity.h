#pragma once
/// @file
/// The failure path of an options struct's `bool IsValid(std::string* error)
/// const`: write what is wrong into `*error` (when the caller asked for it)
/// and return false, so each check reads `if (!ok) return InvalidField(...)`.

#include <string>
#include <string_view>
#include <utility>

namespace furrow {

/// Writes `message` into `*error` (when `error` is not null) and returns
/// false. For checks whose message is not "field = value, expected ...".
inline bool Invalid(std::string* error, std::string_view message) {
  if (error != nullptr) error->assign(message);
  return false;
}

/// Writes "<field> = <value>, expected <expected>" into `*error` (when
/// `error` is not null) and returns false. The value is formatted by
/// std::to_string(double) ("0.500000"), integers included ("2.000000").
inline bool InvalidField(std::string* error, std::string_view field,
                         double value, std::string_view expected) {
  if (error != nullptr) {
    std::string m(field);
    m += " = ";
    m += std::to_string(value);
    m += ", expected ";
    m += expected;
    *error = std::move(m);
  }
  return false;
}

}  // namespace furrow
