#include "server/render/theme_style.hpp"

namespace hstsim::render {

namespace {

ThemeStyle make_light() {
  ThemeStyle s;
  s.background = {255, 255, 255, 255};
  s.plot_background = {255, 255, 255, 255};
  s.frame = {68, 68, 68, 255};
  s.grid = {226, 226, 230, 255};
  s.text = {34, 34, 34, 255};
  s.text_muted = {85, 85, 85, 255};
  s.mode_band = {236, 241, 248, 255};
  s.mode_strip[0] = {214, 226, 242, 255};
  s.mode_strip[1] = {186, 205, 232, 255};
  s.fault_band = {214, 39, 40, 28};
  s.fault_strip = {242, 190, 190, 255};
  s.fault_text = {120, 20, 20, 255};
  s.event_line = {148, 0, 211, 255};
  s.tunnel = {205, 200, 190, 255};
  s.elevation = {110, 80, 40, 255};
  s.speed_limit = {31, 119, 180, 255};
  s.station = {85, 85, 85, 255};
  s.train = {214, 39, 40, 255};
  // matplotlib's tab10, minus red (faults are red).
  s.palette = {{31, 119, 180, 255}, {255, 127, 14, 255}, {44, 160, 44, 255}, {148, 103, 189, 255},
               {140, 86, 75, 255},  {227, 119, 194, 255}, {127, 127, 127, 255}, {23, 190, 207, 255}};
  s.line_width = 1.5f;
  s.frame_width = 1.0f;
  return s;
}

ThemeStyle make_print() {
  ThemeStyle s;
  s.background = {255, 255, 255, 255};
  s.plot_background = {255, 255, 255, 255};
  s.frame = {0, 0, 0, 255};
  s.grid = {210, 210, 210, 255};
  s.text = {0, 0, 0, 255};
  s.text_muted = {0, 0, 0, 255};
  s.mode_band = {242, 242, 242, 255};
  s.mode_strip[0] = {235, 235, 235, 255};
  s.mode_strip[1] = {200, 200, 200, 255};
  s.fault_band = {0, 0, 0, 70};  // the hatch lines
  s.fault_strip = {160, 160, 160, 255};
  s.fault_text = {0, 0, 0, 255};
  s.event_line = {0, 0, 0, 255};
  s.tunnel = {215, 215, 215, 255};
  s.elevation = {0, 0, 0, 255};
  s.speed_limit = {90, 90, 90, 255};
  s.station = {0, 0, 0, 255};
  s.train = {0, 0, 0, 255};
  s.palette = {{0, 0, 0, 255}, {90, 90, 90, 255}, {0, 0, 0, 255}, {130, 130, 130, 255}, {60, 60, 60, 255}};
  s.line_width = 1.4f;
  s.frame_width = 1.0f;
  s.hatch_faults = true;
  s.dash_odd_series = true;
  return s;
}

}  // namespace

const ThemeStyle& theme_style(Theme theme) {
  static const ThemeStyle light = make_light();
  static const ThemeStyle print = make_print();
  return theme == Theme::print ? print : light;
}

}  // namespace hstsim::render
