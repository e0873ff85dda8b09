#pragma once
/// @file
/// Error types. User errors (bad input files or values) throw InputError,
/// which carries the location of the offending value so that messages name
/// the file, line, column, field, value and what was expected.

#include <stdexcept>
#include <string>

namespace furrow {

/// Where in an input file a value came from. Lines and columns are 1-based;
/// 0 means unknown.
struct SourceLocation {
  std::string file;  ///< Path as given by the user.
  int line = 0;      ///< 1-based line, 0 if unknown.
  int column = 0;    ///< 1-based column, 0 if unknown.

  /// "file:line:column" with unknown parts left out.
  std::string ToString() const;
};

/// A problem with user input: a file that cannot be read or parsed, an
/// unknown key, a wrong type, a value out of range. The message reads
/// "file:line:col: field 'a.b': <problem>".
class InputError : public std::runtime_error {
 public:
  /// @param where  location of the offending value
  /// @param field  dotted path of the field ("vehicle.wheelbase_m"); may be
  ///               empty for file-level problems
  /// @param problem what is wrong, including the value and what was expected
  InputError(SourceLocation where, std::string field, std::string problem);

  const SourceLocation& where() const { return where_; }
  const std::string& field() const { return field_; }
  const std::string& problem() const { return problem_; }

 private:
  SourceLocation where_;
  std::string field_;
  std::string problem_;
};

/// Thrown when a library call is given an argument that violates its
/// documented precondition (a programming error rather than bad input).
class ArgumentError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

}  // namespace furrow
