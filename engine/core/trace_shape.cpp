#include "engine/core/trace_shape.hpp"

#include "engine/core/simulation.hpp"

namespace hstsim {

int TraceShape::columns() const { return LightSample::channels(xi) + static_cast<int>(diagnostics.size()); }

int TraceShape::channel(int column) const {
  const int own = LightSample::channels(xi);
  return column < own ? column : LightSample::diag0 + (column - own);
}

std::string TraceShape::name(int column) const {
  const int own = LightSample::channels(xi);
  if (column < own) return LightSample::name(column);
  return "diag_" + diagnostics[static_cast<std::size_t>(column - own)];
}

TraceShape trace_shape(const ControllerSpec& c) {
  TraceShape shape(xi_size(c));
  if (c.kind == ControllerKind::plugin && c.plugin.law)
    for (int i = 0; i < c.plugin.law->n_diagnostics; ++i) shape.diagnostics.emplace_back(c.plugin.law->diagnostic_names[i]);
  return shape;
}

}  // namespace hstsim
