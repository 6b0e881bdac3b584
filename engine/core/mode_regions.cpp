#include "engine/core/mode_regions.hpp"

#include <algorithm>

namespace hstsim {

ModeRegions::ModeRegions(const std::vector<ModeSpec>& modes) : modes_(modes) {
  for (const ModeSpec& m : modes_) any_position_ |= m.at_position.has_value();
}

int ModeRegions::active(double t, double x) const {
  int a = 0;
  for (std::size_t i = 0; i < modes_.size(); ++i) {
    const ModeSpec& m = modes_[i];
    if (m.at_position ? *m.at_position <= x : m.from <= t) a = static_cast<int>(i);
  }
  return a;
}

bool ModeRegions::ramping(int i, int k, double x) const {
  const ModeSpec& m = modes_[i];
  return m.ramp[k] > 0.0 && x < *m.at_position + m.ramp[k];
}

ModeRegions::Window ModeRegions::window(double t, double x) const {
  Window w;
  if (!any_position_) return w;
  const int a = active(t, x);
  // Upwards: the first position start after the active mode (the starts increase along the
  // list, validate(), and every later one lies beyond x, or it would be the active mode).
  for (std::size_t j = a + 1; j < modes_.size(); ++j)
    if (modes_[j].at_position) {
      w.hi = *modes_[j].at_position;
      break;
    }
  const ModeSpec& m = modes_[a];
  if (!m.at_position) return w;
  // The active position mode: its start below, its ramp ends on either side.
  w.lo = *m.at_position;
  for (double r : m.ramp) {
    if (!(r > 0.0)) continue;
    const double end = *m.at_position + r;
    if (end > x) w.hi = std::min(w.hi, end);
    else w.lo = std::max(w.lo, end);
  }
  return w;
}

}  // namespace hstsim
