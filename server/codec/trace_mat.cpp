#include "server/codec/trace_mat.hpp"

#include <cstdio>

#include "server/codec/trace_columns.hpp"

namespace hstsim::codec {

std::string trace_spacing_text(const Scenario& sc, std::uint64_t every_steps) {
  char buf[96];
  if (every_steps) std::snprintf(buf, sizeof buf, "every %llu steps of dt = %.17g s", static_cast<unsigned long long>(every_steps), sc.dt);
  else std::snprintf(buf, sizeof buf, "output_every = %.17g s", sc.output_every);
  return buf;
}

void write_trace_mat(const std::string& path, const TraceTable& table, const TraceMatInfo& info, MatVersion version) {
  MatWriter mat(path, "MATLAB 5.0 MAT-file, written by hstsim " + info.version + ": trace of " + info.scenario, version);
  std::vector<std::string> names;
  for (int k = 0; k < LightSample::channels(table.xi); ++k) names.emplace_back(LightSample::name(k));
  for (std::size_t k = 0; k < names.size(); ++k) mat.doubles(names[k], table.columns[k]);
  std::vector<MatField> units, descriptions;
  for (std::size_t k = 0; k < names.size(); ++k) {
    const TraceColumnInfo ci = trace_column_info(static_cast<int>(k));
    units.push_back({names[k], std::string(ci.unit)});
    descriptions.push_back({names[k], std::string(ci.description)});
  }
  mat.structure("units", units);
  mat.structure("description", descriptions);
  // columns: the names in file order, one comma list (plain text reads the same in MATLAB,
  // Octave and scipy).
  std::string list;
  for (const std::string& n : names) list += (list.empty() ? "" : ",") + n;
  mat.structure("metadata", {{"scenario", info.scenario},
                             {"dt", info.dt},
                             {"spacing", info.spacing},
                             {"source", info.source},
                             {"hstsim_version", info.version},
                             {"columns", list}});
  mat.close();
}

std::string trace_mat_bytes(const TraceTable& table, const TraceMatInfo& info, MatVersion version) {
  return mat_bytes([&](const std::string& path) { write_trace_mat(path, table, info, version); });
}

}  // namespace hstsim::codec
