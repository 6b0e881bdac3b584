// Build-time tool: writes the OpenAPI document the server embeds, from the hand-written
// server/http/openapi.json completed with what has its one source of truth in C++: info.version
// (CMake's project version) and the gains' schema (the gain table, engine/core/gain_rules.cpp).
// Usage: openapi_generator IN.json OUT.json

#include <nlohmann/json.hpp>

#include <cstdio>
#include <fstream>
#include <string>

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
  json kinds = json::array();
  for (const char* s : hstsim::switching_names()) kinds.push_back(s);
  props["switching"] = {{"type", "string"}, {"enum", kinds}};
  return props;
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
  doc["info"]["version"] = hstsim::kVersion;
  gains["properties"] = gain_properties();
  gains["description"] = "the live settings, flat: every gain of GET /api/gains/schema, and switching";
  std::ofstream out(argv[2]);
  out << doc.dump(1) << '\n';
  return out ? 0 : 1;
}
