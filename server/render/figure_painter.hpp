#pragma once
// Turns a laid-out Figure into a DrawList: bands for modes and faults, grid, curves (decimated
// per pixel column), frames and ticks, then text. CPU only; the GL renderer draws the result.

#include "server/render/draw_list.hpp"
#include "server/render/figure.hpp"
#include "server/render/figure_layout.hpp"
#include "server/render/font_atlas.hpp"
#include "server/render/theme_style.hpp"

namespace hstsim::render {

void paint_figure(const Figure& figure, const FigureLayout& layout, const ThemeStyle& style, FontAtlas& fonts,
                  DrawList& out);

/// The palette index a series gets: its own `color`, else the next one after the panel's
/// previous series.
int series_color_index(const Panel& panel, std::size_t series, const ThemeStyle& style);

}  // namespace hstsim::render
