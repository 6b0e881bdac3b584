#pragma once
// What a snapshot looks like (its size, theme and panels), read from text as `hstsim snapshot`'s
// options and GET /api/snapshot.png's query give it: one set of rules and one wording of each
// refusal for both. Kept apart from the renderer (no OpenGL), like the panel names, so that the
// API library refuses a bad query with 400 before a render is queued.

#include <optional>
#include <string>
#include <vector>

#include "engine/core/enum_table.hpp"
#include "engine/core/error.hpp"
#include "server/render/figure.hpp"
#include "server/render/track_panels.hpp"

namespace hstsim::render {

inline constexpr EnumNames<Theme, 2> kThemes{"theme", {"light", "print"}, {Theme::light, Theme::print}};

/// An image side [px], each way.
inline constexpr int kMinImageSide = 64;
inline constexpr int kMaxImageSide = 4096;

struct SnapshotLook {
  RenderOptions render;
  std::vector<TrackPanel> panels{TrackPanel::distance, TrackPanel::error};
};

/// The look as given, each value as text; unset: the default.
struct SnapshotLookText {
  std::optional<std::string> width, height, theme, panels;
};

/// The look `text` asks for. Every refusal is added to `errors`, naming its field ("width",
/// "height", "theme", "panels"); the look is then the defaults where a value was refused.
SnapshotLook read_snapshot_look(const SnapshotLookText& text, std::vector<Error>& errors);

/// "light" or "print".
const char* theme_name(Theme theme);

}  // namespace hstsim::render
