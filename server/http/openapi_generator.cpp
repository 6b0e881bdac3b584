// Build-time tool: writes the OpenAPI document the server embeds, from the hand-written
// server/http/openapi.json plus what has one source of truth in C++: info.version (CMake's
// project version). Usage: openapi_generator IN.json OUT.json

#include <nlohmann/json.hpp>

#include <cstdio>
#include <fstream>

#include "hstsim_version.hpp"

int main(int argc, char** argv) {
  using json = nlohmann::ordered_json;  // keeps the hand-written order of the document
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
  if (doc["info"].contains("version")) {
    std::fprintf(stderr, "openapi_generator: %s: info.version is generated; remove it\n", argv[1]);
    return 1;
  }
  doc["info"]["version"] = hstsim::kVersion;
  std::ofstream out(argv[2]);
  out << doc.dump(1) << '\n';
  return out ? 0 : 1;
}
