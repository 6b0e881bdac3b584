#pragma once
// The names of the scenario's enumerations, each in one table: what a scenario file, a command
// line, a REST or WebSocket body and the OpenAPI document call each value. The codec reads and
// writes by them, the command line offers them, the OpenAPI generator writes them into the
// document; nothing else spells them.

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "engine/core/scenario.hpp"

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
  /// must be "adaptive", "fixed_gain" or "pid"
  std::string must_be() const {
    std::string out = "must be ";
    for (std::size_t i = 0; i < N; ++i) out += (i == 0 ? "" : i + 1 == N ? " or " : ", ") + std::string("\"") + names[i] + "\"";
    return out;
  }
  /// unknown controller kind "x": must be "adaptive", "fixed_gain" or "pid"
  std::string unknown(const std::string& s) const { return std::string("unknown ") + what + " \"" + s + "\": " + must_be(); }
};

inline constexpr EnumNames<ControllerKind, 3> kControllerKinds{
    "controller kind", {"adaptive", "fixed_gain", "pid"}, {ControllerKind::adaptive, ControllerKind::fixed_gain, ControllerKind::pid}};
inline constexpr EnumNames<SwitchingKind, 2> kSwitchingKinds{"switching kind", {"sign", "sat"}, {SwitchingKind::sign, SwitchingKind::sat}};
inline constexpr EnumNames<AntiWindupKind, 2> kAntiWindupKinds{"anti-windup kind", {"none", "freeze"}, {AntiWindupKind::none, AntiWindupKind::freeze}};
inline constexpr EnumNames<SamplingKind, 2> kSamplingKinds{"sampling", {"continuous", "zoh"}, {SamplingKind::continuous, SamplingKind::zoh}};

}  // namespace hstsim
