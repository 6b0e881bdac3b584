// Build-time tool: writes the OpenAPI document the server embeds, from the hand-written
// server/http/openapi.json completed with what has its one source of truth in C++: info.version
// (CMake's project version), the gains' schema (the gain table, engine/core/gain_rules.cpp),
// every enumeration the document marks "x-hstsim-enum": NAME and every range it marks
// "x-hstsim-range": NAME (both in server/codec/api_vocabulary.hpp, as GET /api/meta answers them).
// Usage: openapi_generator IN.json OUT.json

#include <nlohmann/json.hpp>

#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include "engine/core/enum_names.hpp"
#include "engine/core/gain_rules.hpp"
#include "server/codec/api_vocabulary.hpp"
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
  for (const hstsim::codec::ApiEnum& e : hstsim::codec::api_enums())
    if (name == e.name) return e.values;
  return {};
}

/// The range a schema names by "x-hstsim-range"; null for an unknown name.
const hstsim::codec::ApiRange* range_of(const std::string& name) {
  static const std::vector<hstsim::codec::ApiRange> ranges = hstsim::codec::api_ranges();
  for (const hstsim::codec::ApiRange& r : ranges)
    if (name == r.name) return &r;
  return nullptr;
}

/// `j` with its marker `key` replaced, where it stands, by the members `fill` gives.
json replaced(const json& j, const std::string& key, const json& fill) {
  json out = json::object();
  for (auto& [k, v] : j.items()) {
    if (k != key) {
      out[k] = v;
      continue;
    }
    for (auto& [fk, fv] : fill.items()) out[fk] = fv;
  }
  return out;
}

/// Replaces every "x-hstsim-enum": NAME by "enum": [its values] and every "x-hstsim-range": NAME
/// by "minimum" and "maximum", in place; false (and says which) on an unknown name.
bool fill_markers(json& j) {
  if (j.is_array()) {
    for (json& e : j)
      if (!fill_markers(e)) return false;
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
    j = replaced(j, "x-hstsim-enum", {{"enum", values}});
  }
  if (auto it = j.find("x-hstsim-range"); it != j.end()) {
    const std::string name = it->get<std::string>();
    const hstsim::codec::ApiRange* r = range_of(name);
    if (!r) {
      std::fprintf(stderr, "openapi_generator: unknown x-hstsim-range \"%s\"\n", name.c_str());
      return false;
    }
    j = replaced(j, "x-hstsim-range", {{"minimum", r->minimum}, {"maximum", r->maximum}});
  }
  for (auto& [k, v] : j.items())
    if (!fill_markers(v)) return false;
  return true;
}

/// components.schemas.Meta's enums and ranges: one required member per entry of the vocabulary,
/// each holding exactly its values or its bounds.
void fill_meta(json& meta) {
  json& enums = meta["properties"]["enums"];
  json& ranges = meta["properties"]["ranges"];
  enums["required"] = ranges["required"] = json::array();
  for (const hstsim::codec::ApiEnum& e : hstsim::codec::api_enums()) {
    enums["required"].push_back(e.name);
    enums["properties"][e.name] = {{"type", "array"}, {"const", e.values}};
  }
  for (const hstsim::codec::ApiRange& r : hstsim::codec::api_ranges()) {
    ranges["required"].push_back(r.name);
    ranges["properties"][r.name] = {{"type", "object"},
                                    {"required", {"minimum", "maximum"}},
                                    {"additionalProperties", false},
                                    {"properties", {{"minimum", {{"const", r.minimum}}}, {"maximum", {{"const", r.maximum}}}}}};
  }
  enums["additionalProperties"] = ranges["additionalProperties"] = false;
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
  json& meta = doc["components"]["schemas"]["Meta"];
  const auto generated = [](json& j) { return j.contains("properties") || j.contains("required"); };
  if (doc["info"].contains("version") || !gains.is_object() || !gains["properties"].empty() || !meta.is_object() ||
      generated(meta["properties"]["enums"]) || generated(meta["properties"]["ranges"])) {
    std::fprintf(stderr,
                 "openapi_generator: %s: info.version, the Gains properties and the Meta enums and ranges are "
                 "generated; leave them out\n",
                 argv[1]);
    return 1;
  }
  if (!fill_markers(doc)) return 1;
  doc["info"]["version"] = hstsim::kVersion;
  gains["properties"] = gain_properties();
  fill_meta(meta);
  gains["description"] =
      "the live settings, flat: every gain of GET /api/gains/schema, and switching; a session running a plugin law "
      "(hstsim serve --controllers) has its declared parameters as plugin.LAW.PARAM";
  gains["patternProperties"] = {{"^plugin\\.[A-Za-z0-9_-]+\\..+$", {{"type", "number"}}}};
  std::ofstream out(argv[2]);
  out << doc.dump(1) << '\n';
  return out ? 0 : 1;
}
