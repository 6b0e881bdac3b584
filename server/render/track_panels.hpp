#pragma once
// The panels of the track plot by name: the one list and parser for `hstsim snapshot --panels`
// and GET /api/snapshot.png?panels=. Kept apart from the renderer (no OpenGL, no engine types) so
// that the Beast-free API library can refuse a bad list with 400 before a render is queued.

#include <string>
#include <vector>

#include "engine/core/enum_table.hpp"

namespace hstsim::render {

enum class TrackPanel { distance, error, speed_error, force, healthy };

inline constexpr EnumNames<TrackPanel, 5> kTrackPanels{
    "panel",
    {"distance", "error", "speed_error", "force", "healthy"},
    {TrackPanel::distance, TrackPanel::error, TrackPanel::speed_error, TrackPanel::force, TrackPanel::healthy}};

/// "distance", "error", "speed_error", "force", "healthy".
const char* track_panel_name(TrackPanel panel);
/// A comma-separated list ("distance,error"; blanks around names ignored). An empty list is the
/// default, distance then error. Throws std::invalid_argument naming the unknown or repeated entry.
std::vector<TrackPanel> parse_track_panels(const std::string& list);

}  // namespace hstsim::render
