#pragma once
// Strict reading of JSON objects: every field is typed, range errors and unknown fields are
// reported with the field's path ("controller.gains.rho"), and nothing is read twice.
//
// Two ways to fail. Without an ErrorList a reader throws Refusal at the first mistake (REST
// and WebSocket commands). With one, a field that cannot be read is recorded there and keeps
// its default, and reading goes on, so that a scenario file with several mistakes reports all.

#include <nlohmann/json.hpp>

#include <cstdint>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "engine/core/error.hpp"

namespace hstsim::codec {

/// "a, b, c": the names a message lists, as the known ones after an unknown one (a preset, a
/// line, a compared run). Any range of strings or string literals.
template <class Names>
std::string join_names(const Names& names) {
  std::string out;
  for (const auto& n : names) {
    if (!out.empty()) out += ", ";
    out += n;
  }
  return out;
}

/// Where readers collect what they cannot read (all of kind invalid).
using ErrorList = std::vector<Error>;

/// Records the error in `errors`, or throws it as a Refusal when `errors` is null.
void report(ErrorList* errors, std::string path, std::string message);

/// What a JSON value is, for messages ("expected a number, got a string").
const char* type_name(const nlohmann::json& j);

/// A double from a JSON number; throws for other types. Integers are accepted.
double as_number(const nlohmann::json& j, const std::string& path);

/// A count from a JSON number: a whole number >= 0 below 2^64, also as JSON writes large ones
/// (1e12) or with a zero fraction (3.0), whose limits are the caller's to name; nullopt for
/// anything else.
std::optional<std::uint64_t> whole_count(const nlohmann::json& j);

class ObjectReader {
 public:
  /// A value that is not an object is reported (and read as an empty object).
  ObjectReader(const nlohmann::json& j, std::string path, ErrorList* errors = nullptr);

  bool has(const char* key) const;
  /// The value, or null if absent; marks the key as read.
  const nlohmann::json* get(const char* key);

  double number(const char* key, double fallback);
  double required_number(const char* key);
  /// null or absent -> nullopt.
  std::optional<double> optional_number(const char* key);
  /// A number where null means +infinity (open interval ends, "no limit").
  double number_or_inf(const char* key, double fallback);
  int integer(const char* key, int fallback);
  /// null or absent -> nullopt.
  std::optional<int> optional_integer(const char* key);
  int required_integer(const char* key);
  bool boolean(const char* key, bool fallback);
  std::string string(const char* key, const std::string& fallback);
  std::string required_string(const char* key);
  /// The object's keys, read or not (none when it is not an object).
  std::vector<std::string> keys() const;
  /// A reader of the object at `key` (absent: an empty one), reporting where this one does.
  ObjectReader object(const char* key);

  std::string path(const char* key) const { return join_path(path_, key); }
  const std::string& path() const { return path_; }
  ErrorList* errors() const { return errors_; }
  /// Reports a mistake at `key` (throws without an ErrorList).
  void fail(const char* key, std::string message) const { report(errors_, path(key), std::move(message)); }

  /// Reports every key that was never read.
  void finish() const;

 private:
  /// The number at `key`, or nullopt after reporting what it is instead.
  std::optional<double> typed_number(const nlohmann::json& v, const char* key);

  const nlohmann::json& j_;
  std::string path_;
  ErrorList* errors_;
  std::set<std::string> read_;
};

}  // namespace hstsim::codec
