#pragma once
// The one error type of hstsim: why a scenario or a command was refused, naming the field.
// Scenario validation, live commands and the codecs all report with it, so that the server
// chooses its answer (400, 404, 409) from `kind` and never from the wording of `message`.

#include <cstddef>
#include <utility>
#include <stdexcept>
#include <string>
#include <vector>

namespace hstsim {

/// What kind of refusal an Error is.
enum class ErrorKind {
  invalid,    // the value itself is wrong (out of range, wrong type, unknown field): fix the input
  not_found,  // it names something that does not exist (a fault id never given out)
  conflict,   // valid in itself, refused in the run's present state (a fault that already ended,
              // a motor that already has a fault, a run that has diverged or finished)
};

/// "invalid", "not_found", "conflict": the spelling the REST and WebSocket answers use.
constexpr const char* error_kind_name(ErrorKind kind) {
  switch (kind) {
    case ErrorKind::invalid: return "invalid";
    case ErrorKind::not_found: return "not_found";
    case ErrorKind::conflict: return "conflict";
  }
  return "invalid";
}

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

/// Thrown where a function cannot return its errors (expand_line() on a bad line): every Error
/// found, the first one as what().
class ScenarioError : public std::runtime_error {
 public:
  explicit ScenarioError(std::vector<Error> errors)
      : std::runtime_error(errors.empty() ? std::string("invalid scenario") : to_string(errors.front())),
        errors_(std::move(errors)) {}
  const std::vector<Error>& errors() const { return errors_; }

 private:
  std::vector<Error> errors_;
};

}  // namespace hstsim
