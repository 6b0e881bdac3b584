#pragma once
// What each trace column is: its unit and a sentence, for files that carry them beside the
// numbers (MAT files; server/INTERFACES.md's trace table says the same).

#include <string>

namespace hstsim::codec {

struct TraceColumnInfo {
  const char* unit;         // SI, "" for counts and dimensionless values
  const char* description;
};

/// Of LightSample channel `channel` (xi0.. share one entry, diag0.. another).
TraceColumnInfo trace_column_info(int channel);

}  // namespace hstsim::codec
