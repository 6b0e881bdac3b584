#include "server/study/scenario_path.hpp"

#include <cctype>

#include "server/codec/json_reader.hpp"

namespace hstsim::study {

using nlohmann::json;

std::vector<PathStep> parse_scenario_path(const std::string& path, const std::string& where) {
  auto fail = [&](const std::string& why) {
    throw Refusal(where, "\"" + path + "\" is not a scenario field path (" + why +
                             "); write it as faults[0].force[0].const");
  };
  std::vector<PathStep> steps;
  std::size_t i = 0;
  auto word_char = [](char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; };
  while (i < path.size()) {
    if (path[i] == '[') {
      if (steps.empty()) fail("it starts with an index");
      const auto close = path.find(']', i);
      if (close == std::string::npos || close == i + 1) fail("an index is not closed or empty");
      std::size_t idx = 0;
      for (std::size_t k = i + 1; k < close; ++k) {
        if (!std::isdigit(static_cast<unsigned char>(path[k]))) fail("an index is not a number");
        idx = idx * 10 + static_cast<std::size_t>(path[k] - '0');
        if (idx > 1'000'000) fail("an index is too large");
      }
      steps.push_back({"", idx});
      i = close + 1;
    } else {
      if (!steps.empty()) {
        if (path[i] != '.') fail("expected '.' or '[' after " + path.substr(0, i));
        ++i;
      }
      const std::size_t start = i;
      while (i < path.size() && word_char(path[i])) ++i;
      if (i == start) fail("a field name is empty or has a character other than letters, digits and _");
      steps.push_back({path.substr(start, i - start), 0});
    }
  }
  if (steps.empty()) fail("it is empty");
  return steps;
}

json& field_at(json& doc, const std::vector<PathStep>& steps, const std::string& path, const std::string& where) {
  json* cur = &doc;
  std::string so_far;
  for (const PathStep& s : steps) {
    const std::string here = s.key.empty() ? so_far + "[" + std::to_string(s.index) + "]"
                                           : (so_far.empty() ? s.key : so_far + "." + s.key);
    auto fail = [&](const std::string& why) { throw Refusal(where, path + ": " + why); };
    if (s.key.empty()) {
      if (!cur->is_array()) fail((so_far.empty() ? std::string("the scenario") : so_far) + " is not a list");
      if (s.index >= cur->size()) {
        const std::string range = cur->empty() ? "none" : "0.." + std::to_string(cur->size() - 1);
        fail(here + " does not exist: " + so_far + " has " + std::to_string(cur->size()) + " entries (" + range + ")");
      }
      cur = &(*cur)[s.index];
    } else {
      if (!cur->is_object()) fail((so_far.empty() ? std::string("the scenario") : so_far) + " has no fields");
      auto it = cur->find(s.key);
      if (it == cur->end()) {
        std::string keys;
        for (auto& [k, v] : cur->items()) keys += (keys.empty() ? "" : ", ") + k;
        fail(std::string("no such field") + (so_far.empty() ? std::string() : " in " + so_far) + "; " +
             (so_far.empty() ? std::string("the scenario") : so_far) + " has " + keys);
      }
      cur = &*it;
    }
    so_far = here;
  }
  return *cur;
}

}  // namespace hstsim::study
