#pragma once
// The one error type of hstsim: why a scenario or a command was refused, naming the field.
// Scenario validation, live commands and the codecs all report with it, so that the server
// chooses its answer (400, 404, 409) from `kind` and never from the wording of `message`.

#include <cstddef>
#include <exception>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "engine/core/enum_table.hpp"

namespace hstsim {

/// What kind of refusal an Error is.
enum class ErrorKind {
  invalid,    // the value itself is wrong (out of range, wrong type, unknown field): fix the input
  not_found,  // it names something that does not exist (a fault id never given out)
  conflict,   // valid in itself, refused in the run's present state (a fault that already ended,
              // a motor that already has a fault, a run that has diverged or finished)
};

/// The spelling the REST and WebSocket answers use.
inline constexpr EnumNames<ErrorKind, 3> kErrorKinds{
    "error kind", {"invalid", "not_found", "conflict"}, {ErrorKind::invalid, ErrorKind::not_found, ErrorKind::conflict}};
inline const char* error_kind_name(ErrorKind kind) { return kErrorKinds.name_of(kind); }

struct Error {
  ErrorKind kind = ErrorKind::invalid;
  std::string path;     // JSON-style path of the offending field ("faults[2].motor"); "" = the whole input
  std::string message;  // what is wrong with it, for a person
  bool operator==(const Error&) const = default;
};

/// "base.key", or "key" when base is empty.
inline std::string join_path(const std::string& base, const std::string& key) {
  if (base.empty()) return key;
  if (key.empty()) return base;
  return base + "." + key;
}

/// "base[i]".
inline std::string index_path(const std::string& base, std::size_t i) { return base + "[" + std::to_string(i) + "]"; }

/// The error with its path placed under `base` ("gains.rho" under "controller").
inline Error under(const std::string& base, Error e) {
  e.path = join_path(base, e.path);
  return e;
}

/// "path: message", or the message alone for a whole-input error: one line of a report.
inline std::string to_string(const Error& e) { return e.path.empty() ? e.message : e.path + ": " + e.message; }

/// The one exception of a refusal: the input (or the command, in the run's present state) is
/// wrong, for every reason in errors(), in the order found. The engine throws it where a function
/// cannot return its errors (expand_line() on a bad line), the codecs and the command line where
/// they read the user's input; std::runtime_error and its kin stay for failures that are not the
/// user's mistake (a full disk, no GL context), so that a caller tells the two apart by type.
/// what() is the first error's message; to_string(error()) adds its field.
class Refusal : public std::exception {
 public:
  /// One error of kind invalid.
  Refusal(std::string path, std::string message)
      : errors_(std::make_shared<const std::vector<Error>>(
            std::vector<Error>{{ErrorKind::invalid, std::move(path), std::move(message)}})) {}
  /// Every error found; an empty list is the whole input refused without a reason.
  explicit Refusal(std::vector<Error> errors)
      : errors_(std::make_shared<const std::vector<Error>>(
            errors.empty() ? std::vector<Error>{{ErrorKind::invalid, "", "refused"}} : std::move(errors))) {}

  const char* what() const noexcept override { return errors_->front().message.c_str(); }
  const Error& error() const { return errors_->front(); }
  const std::string& path() const { return errors_->front().path; }
  const std::vector<Error>& errors() const { return *errors_; }

 private:
  // Shared, so that copying the exception (as throw and catch may) cannot throw.
  std::shared_ptr<const std::vector<Error>> errors_;
};

}  // namespace hstsim
