#pragma once
// The names of the scenario's enumerations, each in one table: what a scenario file, a command
// line, a REST or WebSocket body and the OpenAPI document call each value. The codec reads and
// writes by them, the command line offers them, the OpenAPI generator writes them into the
// document; nothing else spells them.

#include "engine/core/enum_table.hpp"
#include "engine/core/scenario.hpp"

namespace hstsim {

inline constexpr EnumNames<ControllerKind, 4> kControllerKinds{
    "controller kind",
    {"adaptive", "fixed_gain", "pid", "plugin"},
    {ControllerKind::adaptive, ControllerKind::fixed_gain, ControllerKind::pid, ControllerKind::plugin}};
inline constexpr EnumNames<SwitchingKind, 2> kSwitchingKinds{"switching kind", {"sign", "sat"}, {SwitchingKind::sign, SwitchingKind::sat}};
inline constexpr EnumNames<AntiWindupKind, 2> kAntiWindupKinds{"anti-windup kind", {"none", "freeze"}, {AntiWindupKind::none, AntiWindupKind::freeze}};
inline constexpr EnumNames<SamplingKind, 2> kSamplingKinds{"sampling", {"continuous", "zoh"}, {SamplingKind::continuous, SamplingKind::zoh}};

}  // namespace hstsim
