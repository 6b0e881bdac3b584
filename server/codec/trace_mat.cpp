#include "server/codec/trace_mat.hpp"

#include <charconv>
#include <string>

#include "server/codec/trace_columns.hpp"

namespace hstsim::codec {

std::string trace_spacing_text(const Scenario& sc, std::uint64_t every_steps) {
  // The shortest text that reads back to the same double, as the scenario file has it ("0.1",
  // not printf's 0.10000000000000001).
  auto shortest = [](double v) {
    char buf[32];
    return std::string(buf, std::to_chars(buf, buf + sizeof buf, v).ptr);
  };
  std::string text;
  if (every_steps) {
    text = "every ";
    text += std::to_string(every_steps);
    text += " steps of dt = ";
    text += shortest(sc.dt);
  } else {
    text = "output_every = ";
    text += shortest(sc.output_every);
  }
  text += " s";
  return text;
}

void write_trace_mat(const std::string& path, const TraceTable& table, const TraceMatInfo& info, MatVersion version) {
  MatWriter mat(path, "MATLAB 5.0 MAT-file, written by hstsim " + info.version + ": trace of " + info.scenario, version);
  std::vector<std::string> names;
  for (int k = 0; k < table.shape.columns(); ++k) names.push_back(table.shape.name(k));
  for (std::size_t k = 0; k < names.size(); ++k) mat.doubles(names[k], table.columns[k]);
  std::vector<MatField> units, descriptions;
  for (std::size_t k = 0; k < names.size(); ++k) {
    const TraceColumnInfo ci = trace_column_info(table.shape.channel(static_cast<int>(k)));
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
