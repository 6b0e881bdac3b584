#include "server/render/snapshot_look.hpp"

#include <charconv>
#include <stdexcept>

namespace hstsim::render {

namespace {

std::optional<int> image_side(const std::string& text) {
  int v = 0;
  const char* end = text.data() + text.size();
  const auto r = std::from_chars(text.data(), end, v);
  if (r.ec != std::errc() || r.ptr != end || v < kMinImageSide || v > kMaxImageSide) return std::nullopt;
  return v;
}

}  // namespace

const char* theme_name(Theme theme) { return kThemes.name_of(theme); }

SnapshotLook read_snapshot_look(const SnapshotLookText& text, std::vector<Error>& errors) {
  SnapshotLook look;
  const std::string side_rule =
      "must be a whole number of pixels within " + std::to_string(kMinImageSide) + ".." + std::to_string(kMaxImageSide);
  const std::pair<const char*, const std::optional<std::string>*> sides[] = {{"width", &text.width}, {"height", &text.height}};
  for (const auto& [field, given] : sides) {
    if (!*given) continue;
    const std::optional<int> v = image_side(**given);
    if (!v) {
      errors.push_back({ErrorKind::invalid, field, side_rule + " (got \"" + **given + "\")"});
      continue;
    }
    (std::string(field) == "width" ? look.render.width : look.render.height) = *v;
  }
  if (text.theme) {
    if (const std::optional<Theme> theme = kThemes.value_of(*text.theme)) look.render.theme = *theme;
    else errors.push_back({ErrorKind::invalid, "theme", "must be " + kThemes.alternatives() + " (got \"" + *text.theme + "\")"});
  }
  if (text.panels) {
    try {
      look.panels = parse_track_panels(*text.panels);
    } catch (const std::invalid_argument& e) {
      errors.push_back({ErrorKind::invalid, "panels", e.what()});
    }
  }
  return look;
}

}  // namespace hstsim::render
