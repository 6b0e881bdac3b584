#pragma once
// A number given as text outside JSON (a URL query's value, a command-line option's): the
// whole text one finite double, or a refusal in one wording for both.

#include <charconv>
#include <cmath>
#include <string>
#include <string_view>

#include "engine/core/error.hpp"

namespace hstsim::codec {

/// `text` as a finite double; a Refusal at `field` ("must be a number") when any of it is not.
inline double number_text(std::string_view text, const std::string& field) {
  double v = 0.0;
  const char* end = text.data() + text.size();
  const auto r = std::from_chars(text.data(), end, v);
  if (r.ec != std::errc() || r.ptr != end || !std::isfinite(v)) throw Refusal(field, "must be a number");
  return v;
}

}  // namespace hstsim::codec
