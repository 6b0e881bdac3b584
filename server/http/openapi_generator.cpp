// Build-time tool: writes the OpenAPI document the server embeds, from the hand-written
// server/http/openapi.json completed with what has its one source of truth in C++: info.version
// (CMake's project version), the gains' schema (the gain table, engine/core/gain_rules.cpp) and
// every enumeration the document marks "x-hstsim-enum": NAME (engine/core/enum_names.hpp).
// Usage: openapi_generator IN.json OUT.json

#include <nlohmann/json.hpp>

#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include "engine/core/enum_names.hpp"
#include "engine/core/gain_rules.hpp"
#include "hstsim_version.hpp"

namespace {

using json = nlohmann::ordered_json;  // keeps the hand-written order of the document

/// components.schemas.Gains.properties: each gain of the table, then switching.
json gain_properties() {
  json props = json::object();
  for (const hstsim::GainInfo& g : hstsim::gain_table()) {
    // OpenAPI 3.1 is JSON Schema 2020-12: the exclusive bound is a number, not 3.0's boolean flag.
    json p = {{"type", "number"}};
    p[g.strictly_positive ? "exclusiveMinimum" : "minimum"] = 0;
    std::string unit = *g.unit ? std::string(" [") + g.unit + "]" : "";
    p["description"] = std::string(g.symbol) + unit + ": " + g.description + "; controller." + g.path + " in a scenario";
    props[g.name] = p;
  }
  props["switching"] = {{"type", "string"}, {"enum", hstsim::kSwitchingKinds.list()}};
  return props;
}

/// The values of the enumeration a schema names by "x-hstsim-enum"; empty for an unknown name.
std::vector<std::string> enum_values(const std::string& name) {
  if (name == "controller_kind") return hstsim::kControllerKinds.list();
  if (name == "switching_kind") return hstsim::kSwitchingKinds.list();
  if (name == "sampling") return hstsim::kSamplingKinds.list();
  if (name == "anti_windup") return hstsim::kAntiWindupKinds.list();
  return {};
}

/// Replaces every "x-hstsim-enum": NAME by "enum": [its values], in place; false (and says
/// which) on an unknown name.
bool fill_enums(json& j) {
  if (j.is_array()) {
    for (json& e : j)
      if (!fill_enums(e)) return false;
    return true;
  }
  if (!j.is_object()) return true;
  if (auto it = j.find("x-hstsim-enum"); it != j.end()) {
    const std::string name = it->get<std::string>();
    const std::vector<std::string> values = enum_values(name);
    if (values.empty()) {
      std::fprintf(stderr, "openapi_generator: unknown x-hstsim-enum \"%s\"\n", name.c_str());
      return false;
    }
    json filled = json::object();
    for (auto& [k, v] : j.items()) filled[k == "x-hstsim-enum" ? std::string("enum") : k] = k == "x-hstsim-enum" ? json(values) : v;
    j = std::move(filled);
    return true;
  }
  for (auto& [k, v] : j.items())
    if (!fill_enums(v)) return false;
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: openapi_generator IN.json OUT.json\n");
    return 2;
  }
  json doc;
  try {
    std::ifstream in(argv[1]);
    doc = json::parse(in);
  } catch (const json::exception& e) {
    std::fprintf(stderr, "openapi_generator: %s: %s\n", argv[1], e.what());
    return 1;
  }
  // What is generated must not also be written by hand: it would be a second copy to drift.
  json& gains = doc["components"]["schemas"]["Gains"];
  if (doc["info"].contains("version") || !gains.is_object() || !gains["properties"].empty()) {
    std::fprintf(stderr, "openapi_generator: %s: info.version and the Gains properties are generated; leave them out\n",
                 argv[1]);
    return 1;
  }
  if (!fill_enums(doc)) return 1;
  doc["info"]["version"] = hstsim::kVersion;
  gains["properties"] = gain_properties();
  gains["description"] = "the live settings, flat: every gain of GET /api/gains/schema, and switching";
  std::ofstream out(argv[2]);
  out << doc.dump(1) << '\n';
  return out ? 0 : 1;
}
