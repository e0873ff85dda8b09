#include "furrow/core/error.h"

#include <string_view>
#include <utility>

namespace furrow {

std::string SourceLocation::ToString() const {
  std::string s;
  s.append(file.empty() ? std::string_view("<input>") : std::string_view(file));
  if (line > 0) {
    s.push_back(':');
    s.append(std::to_string(line));
    if (column > 0) {
      s.push_back(':');
      s.append(std::to_string(column));
    }
  }
  return s;
}

namespace {
std::string Compose(const SourceLocation& where, const std::string& field,
                    const std::string& problem) {
  std::string msg = where.ToString() + ": ";
  if (!field.empty()) msg += "field '" + field + "': ";
  msg += problem;
  return msg;
}
}  // namespace

InputError::InputError(SourceLocation where, std::string field,
                       std::string problem)
    : std::runtime_error(Compose(where, field, problem)),
      where_(std::move(where)),
      field_(std::move(field)),
      problem_(std::move(problem)) {}

}  // namespace furrow
