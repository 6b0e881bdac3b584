#pragma once
// The checks every validator of the engine shares (the scenario's, the line's): each failed rule
// becomes an Error naming its field, so that all mistakes are reported at once.

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "engine/core/error.hpp"

namespace hstsim {

/// A number as a message shows it: the shortest of up to 10 significant digits ("7000", "0.25").
inline std::string format_number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}

class FieldChecker {
 public:
  std::vector<Error> errors;

  void fail(const std::string& path, const std::string& message) { errors.push_back({ErrorKind::invalid, path, message}); }

  bool finite(const std::string& path, double v) {
    if (std::isfinite(v)) return true;
    fail(path, "must be a finite number");
    return false;
  }
  void positive(const std::string& path, double v) {
    if (finite(path, v) && !(v > 0.0)) fail(path, "must be > 0");
  }
  void non_negative(const std::string& path, double v) {
    if (finite(path, v) && v < 0.0) fail(path, "must be >= 0");
  }
};

}  // namespace hstsim
