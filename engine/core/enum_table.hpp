#pragma once
// A table of an enumeration's names: the one place each value's name is spelled, read both ways.
// Free of any engine type, so that the renderer's option parsers and the codec keep their own
// tables (themes, panels, MAT versions) in the same shape as the scenario's (enum_names.hpp).

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

namespace hstsim {

template <class T, std::size_t N>
struct EnumNames {
  const char* what;  // for messages: "controller kind"
  const char* names[N];
  T values[N];

  const char* name_of(T v) const {
    for (std::size_t i = 0; i < N; ++i)
      if (values[i] == v) return names[i];
    return names[0];
  }
  std::optional<T> value_of(const std::string& s) const {
    for (std::size_t i = 0; i < N; ++i)
      if (s == names[i]) return values[i];
    return std::nullopt;
  }
  std::vector<std::string> list() const { return {std::begin(names), std::end(names)}; }
  /// "adaptive, fixed_gain, pid": for help texts.
  std::string joined() const {
    std::string out;
    for (std::size_t i = 0; i < N; ++i) out += (i == 0 ? "" : ", ") + std::string(names[i]);
    return out;
  }
  /// "light or print", "sign or sat": for refusals that list what is allowed.
  std::string alternatives() const {
    std::string out;
    for (std::size_t i = 0; i < N; ++i) out += (i == 0 ? "" : i + 1 == N ? " or " : ", ") + std::string(names[i]);
    return out;
  }
  /// must be "adaptive", "fixed_gain" or "pid"
  std::string must_be() const {
    std::string out = "must be ";
    for (std::size_t i = 0; i < N; ++i) out += (i == 0 ? "" : i + 1 == N ? " or " : ", ") + std::string("\"") + names[i] + "\"";
    return out;
  }
  /// unknown controller kind "x": must be "adaptive", "fixed_gain" or "pid"
  std::string unknown(const std::string& s) const { return std::string("unknown ") + what + " \"" + s + "\": " + must_be(); }
};

}  // namespace hstsim
