#pragma once
// Traces as MATLAB files, through matio: one double column vector per trace column (named as the
// CSV header names it), `units` and `description` structs with one char field per column, and
// `metadata`, a struct of the scenario's name, dt, the rows' spacing and the hstsim version.
// MAT v5 has no attributes on a variable, so the units sit beside the columns under the same
// names: units.F is "N". v7.3 (HDF5) where this matio has it (mat_v73_available()).

#include <cstdint>
#include <string>
#include <vector>

#include "engine/core/simulation.hpp"
#include "engine/core/trace_shape.hpp"
#include "server/codec/mat_writer.hpp"

namespace hstsim::codec {

/// A trace held in memory, column by column (LightSample channel order, xi ones, then the
/// law's diagnostic channels: TraceShape).
struct TraceTable {
  TraceShape shape;
  std::vector<std::vector<double>> columns;  // shape.columns() columns of equal length

  explicit TraceTable(const TraceShape& s) : shape(s), columns(static_cast<std::size_t>(s.columns())) {}
  void append(const LightSample& s) {
    for (std::size_t k = 0; k < columns.size(); ++k) columns[k].push_back(s.c[shape.channel(static_cast<int>(k))]);
  }
  std::size_t rows() const { return columns.empty() ? 0 : columns[0].size(); }
};

struct TraceMatInfo {
  std::string scenario;       // its name
  double dt = 0.0;            // s, the integrator step
  std::string spacing;        // how the rows are spaced: "output_every = 0.1 s", "every 10 steps of dt"
  std::string source;         // "hstsim run", "replay of the live session", ...
  std::string version;        // hstsim's
};

/// How rows of `scenario` with every_steps (0: its output grid) are spaced, for TraceMatInfo.
std::string trace_spacing_text(const Scenario& scenario, std::uint64_t every_steps);

/// Writes `table` to `path`; throws std::runtime_error naming the file (and, for v7.3 without
/// HDF5, saying so).
void write_trace_mat(const std::string& path, const TraceTable& table, const TraceMatInfo& info, MatVersion version);

/// The same file as bytes (for a download): written to a temporary file and read back.
std::string trace_mat_bytes(const TraceTable& table, const TraceMatInfo& info, MatVersion version);

}  // namespace hstsim::codec
