#include "server/render/track_panels.hpp"

#include <algorithm>
#include <iterator>
#include <stdexcept>

namespace hstsim::render {

namespace {

constexpr TrackPanel kAllPanels[] = {TrackPanel::distance, TrackPanel::error, TrackPanel::speed_error,
                                     TrackPanel::force, TrackPanel::healthy};

std::string trim(const std::string& s) {
  const auto a = s.find_first_not_of(" \t");
  if (a == std::string::npos) return "";
  const auto b = s.find_last_not_of(" \t");
  return s.substr(a, b - a + 1);
}

}  // namespace

const char* track_panel_name(TrackPanel p) {
  switch (p) {
    case TrackPanel::distance: return "distance";
    case TrackPanel::error: return "error";
    case TrackPanel::speed_error: return "speed_error";
    case TrackPanel::force: return "force";
    case TrackPanel::healthy: return "healthy";
  }
  return "?";
}

std::vector<TrackPanel> parse_track_panels(const std::string& list) {
  std::vector<TrackPanel> out;
  if (trim(list).empty()) return {TrackPanel::distance, TrackPanel::error};
  std::size_t start = 0;
  while (start <= list.size()) {
    const std::size_t comma = std::min(list.find(',', start), list.size());
    const std::string name = trim(list.substr(start, comma - start));
    const auto* it = std::find_if(std::begin(kAllPanels), std::end(kAllPanels),
                                  [&](TrackPanel p) { return name == track_panel_name(p); });
    if (it == std::end(kAllPanels))
      throw std::invalid_argument("unknown panel \"" + name +
                                  "\" (expected a comma-separated list of distance, error, speed_error, force, healthy)");
    if (std::find(out.begin(), out.end(), *it) != out.end())
      throw std::invalid_argument("panel \"" + name + "\" is listed twice");
    out.push_back(*it);
    start = comma + 1;
  }
  return out;
}

}  // namespace hstsim::render
