#pragma once
// The API's enumerations and ranges, each under the name the OpenAPI document marks it by
// ("x-hstsim-enum": NAME, "x-hstsim-range": NAME) and GET /api/meta answers it by: the one list
// that the document, the server's answers and the dashboard's selects and limits all read. Each
// entry points at the table that owns it; none spells a value. Header-only, so that the
// build-time OpenAPI generator reads it without linking the codec.

#include <string>
#include <vector>

#include "engine/core/enum_names.hpp"
#include "engine/runtime/event_log.hpp"
#include "engine/runtime/runner_command.hpp"
#include "server/codec/mat_writer.hpp"
#include "server/codec/run_status.hpp"
#include "server/codec/trace_format.hpp"
#include "server/render/snapshot_look.hpp"
#include "server/render/track_panels.hpp"

namespace hstsim::codec {

struct ApiEnum {
  const char* name;
  std::vector<std::string> values;
};

/// A closed range of whole numbers: what a field accepts.
struct ApiRange {
  const char* name;
  long long minimum;
  long long maximum;
};

/// The controller kinds a live session runs: every kind but plugin unless the server loaded
/// plugin laws (--controllers), since it opens no library that a request names (attach_plugin,
/// scenario_request.cpp). The dashboard offers these.
inline std::vector<std::string> session_controller_kinds(bool plugins_loaded = false) {
  std::vector<std::string> out;
  for (ControllerKind k : kControllerKinds.values)
    if (k != ControllerKind::plugin || plugins_loaded) out.emplace_back(kControllerKinds.name_of(k));
  return out;
}

inline std::vector<ApiEnum> api_enums() {
  return {{"controller_kind", kControllerKinds.list()}, {"session_controller_kind", session_controller_kinds()},
          {"switching_kind", kSwitchingKinds.list()},
          {"sampling", kSamplingKinds.list()},          {"anti_windup", kAntiWindupKinds.list()},
          {"theme", render::kThemes.list()},            {"panel", render::kTrackPanels.list()},
          {"mat_version", kMatVersions.list()},         {"trace_format", kTraceFormats.list()},
          {"fault_kind", kFaultKinds.list()},           {"event_kind", runtime::event_kind_names()},
          {"run_status", kRunStatuses.list()},          {"error_kind", kErrorKinds.list()},
          {"control_action", runtime::Control::kActions.list()}};
}

inline std::vector<ApiRange> api_ranges() {
  return {{"speed_factor", runtime::kMinSpeedFactor, runtime::kMaxSpeedFactor},
          {"steps", runtime::kMinStepsPerCommand, runtime::kMaxStepsPerCommand},
          {"image_side", render::kMinImageSide, render::kMaxImageSide},
          {"max_points", kMinTracePoints, kMaxTracePoints},
          {"every_steps", kMinEverySteps, kMaxEverySteps}};
}

/// How a person is shown a controller kind (the dashboard's select): the kind's name and what
/// it is. A switch, so that a new kind without a label does not compile warning-free.
inline const char* controller_kind_label(ControllerKind kind) {
  switch (kind) {
    case ControllerKind::adaptive: return "adaptive (Theorems 1-5)";
    case ControllerKind::fixed_gain: return "fixed_gain baseline";
    case ControllerKind::pid: return "pid baseline";
    case ControllerKind::plugin: return "plugin (a C library: hstsim run, batch, snapshot; a server refuses it)";
  }
  return "";
}

/// The plugin kind's label on a server that loaded plugin laws (--controllers).
inline const char* served_plugin_kind_label() { return "plugin (a law this server loaded: GET /api/controllers)"; }

/// How the page's fault form shows a fault kind.
inline const char* fault_kind_label(FaultSpec::Kind kind) {
  switch (kind) {
    case FaultSpec::Kind::force: return "a force of its own instead of the command";
    case FaultSpec::Kind::effectiveness: return "loss of effectiveness";
    case FaultSpec::Kind::lock_in_place: return "lock_in_place (frozen at its last force)";
  }
  return "";
}

}  // namespace hstsim::codec
