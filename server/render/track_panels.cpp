#include "server/render/track_panels.hpp"

#include <algorithm>
#include <stdexcept>

namespace hstsim::render {

namespace {

std::string trim(const std::string& s) {
  const auto a = s.find_first_not_of(" \t");
  if (a == std::string::npos) return "";
  const auto b = s.find_last_not_of(" \t");
  return s.substr(a, b - a + 1);
}

}  // namespace

const char* track_panel_name(TrackPanel p) { return kTrackPanels.name_of(p); }

std::vector<TrackPanel> parse_track_panels(const std::string& list) {
  std::vector<TrackPanel> out;
  if (trim(list).empty()) return {TrackPanel::distance, TrackPanel::error};
  std::size_t start = 0;
  while (start <= list.size()) {
    const std::size_t comma = std::min(list.find(',', start), list.size());
    const std::string name = trim(list.substr(start, comma - start));
    const std::optional<TrackPanel> panel = kTrackPanels.value_of(name);
    if (!panel)
      throw std::invalid_argument("unknown panel \"" + name + "\" (expected a comma-separated list of " + kTrackPanels.joined() + ")");
    if (std::find(out.begin(), out.end(), *panel) != out.end())
      throw std::invalid_argument("panel \"" + name + "\" is listed twice");
    out.push_back(*panel);
    start = comma + 1;
  }
  return out;
}

}  // namespace hstsim::render
