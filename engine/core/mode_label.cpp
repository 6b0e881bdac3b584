#include "engine/core/mode_label.hpp"

#include <vector>

namespace hstsim {

std::string mode_label(const Scenario& sc, std::size_t i) {
  const ModeSpec& base = sc.modes.front();
  const ModeSpec& m = sc.modes[i];
  // Appended rather than "M" + to_string(): GCC 12 warns falsely (-Wrestrict) on the latter.
  std::string label(1, 'M');
  label += std::to_string(i + 1);
  if (i == 0) return label;
  std::vector<std::string> what;
  // A tunnel shows as quadratic drag above the open track's (1 % margin for rounding).
  if (m.c > base.c * 1.01 + 1e-15) what.emplace_back("tunnel");
  if (m.theta_deg != 0.0) what.emplace_back("slope");
  if (m.D != 0.0) what.emplace_back("curve");
  if (mode_mass(m, sc.train) != mode_mass(base, sc.train)) what.emplace_back("load");
  for (std::size_t k = 0; k < what.size(); ++k) label += (k == 0 ? ": " : "+") + what[k];
  return label;
}

}  // namespace hstsim
