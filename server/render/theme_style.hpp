#pragma once
// The colours and strokes of a Theme. `light` is for screens (coloured curves, tinted mode
// bands); `print` is for paper and greyscale copies (black and greys, dashes tell the curves
// apart, faults hatched rather than tinted).

#include <cstdint>
#include <vector>

#include "server/render/figure.hpp"

namespace hstsim::render {

/// An sRGB colour with straight (not premultiplied) alpha.
struct Rgba {
  std::uint8_t r = 0, g = 0, b = 0, a = 255;
  bool operator==(const Rgba&) const = default;
};

struct ThemeStyle {
  Rgba background;       // the whole image
  Rgba plot_background;  // inside the axes
  Rgba frame;            // axes box and tick marks
  Rgba grid;
  Rgba text;
  Rgba text_muted;       // tick labels, strip captions
  Rgba mode_band;        // every other mode, drawn over the plot background
  Rgba mode_strip[2];    // the mode blocks of the strip, alternating
  Rgba fault_band;       // translucent, over the plot background (unless hatched)
  Rgba fault_strip;
  Rgba fault_text;
  Rgba event_line;       // an instant (t1 == t0), e.g. divergence
  // The line profile strip.
  Rgba tunnel;        // a tunnel's stretch, full height
  Rgba elevation;     // the elevation line
  Rgba speed_limit;   // the speed limit steps
  Rgba station;       // a station's marker line
  Rgba train;         // where the train is
  std::vector<Rgba> palette;
  float line_width = 1.5f;   // px at scale 1, the curves
  float frame_width = 1.0f;  // px at scale 1, rounded to whole pixels (crisp)
  bool hatch_faults = false;
  bool dash_odd_series = false;  // every second curve of a panel dashed, for greyscale
};

const ThemeStyle& theme_style(Theme theme);

}  // namespace hstsim::render
