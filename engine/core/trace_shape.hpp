#pragma once
// The columns of a run's trace: the LightSample channels the run fills (its xi coefficients
// last), then its plugin law's diagnostic channels (engine/plugin/hstsim_controller.h) under the
// names diag_<name>. Every writer of trace columns (CSV, MAT, their exports) takes them from
// here, so that a run without diagnostics keeps exactly the columns it always had.

#include <string>
#include <vector>

#include "engine/core/scenario.hpp"

namespace hstsim {

struct TraceShape {
  int xi = 0;                            // xi coefficients (xi_size())
  std::vector<std::string> diagnostics;  // the law's diagnostic names, in its order

  /// A run with `xi_count` coefficients and no diagnostic channel.
  TraceShape(int xi_count = 0) : xi(xi_count) {}  // NOLINT(google-explicit-constructor): every trace without diagnostics is one

  int columns() const;
  /// The LightSample channel of column `column` (0 <= column < columns()).
  int channel(int column) const;
  /// The column's name: the channel's ("t", ..., "xi1"), or "diag_" + the law's name.
  std::string name(int column) const;
};

/// The trace columns of a run with these controller settings.
TraceShape trace_shape(const ControllerSpec& c);

}  // namespace hstsim
