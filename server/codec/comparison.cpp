#include "server/codec/comparison.hpp"

#include <set>

#include "engine/core/enum_names.hpp"
#include "server/codec/controller_choice.hpp"
#include "server/codec/json_reader.hpp"
#include "server/codec/scenario_codec.hpp"

namespace hstsim::codec {

namespace {

using nlohmann::json;

/// An entry's errors under its own name: "controller.switching.kind" -> "compare[1].switching.kind";
/// a mistake elsewhere that this controller causes keeps its field in the message.
void collect_entry_errors(const Refusal& e, const std::string& at, bool bare_kind, ErrorList& out) {
  for (Error err : e.errors()) {
    if (err.path.rfind("controller", 0) == 0) {
      err.path = bare_kind ? at : at + err.path.substr(std::string("controller").size());
    } else {
      err.message = (err.path.empty() ? "" : err.path + ": ") + err.message;
      err.path = at;
    }
    out.push_back(std::move(err));
  }
}

}  // namespace

bool valid_run_name(const std::string& name) {
  if (name.empty() || name.size() > 64) return false;
  for (char ch : name)
    if (!((ch >= 'a' && ch <= 'z') || (ch >= 'A' && ch <= 'Z') || (ch >= '0' && ch <= '9') || ch == '_' || ch == '-'))
      return false;
  return true;
}

std::optional<std::vector<ComparedRun>> compared_runs_from_json(const json& j, const std::vector<std::string>& compare,
                                                                const LineResolver& lines) {
  if (!j.is_object() || (compare.empty() && !j.contains("compare"))) return std::nullopt;
  const std::string list_path = compare.empty() ? "compare" : "--compare";
  json entries = compare.empty() ? j["compare"] : json(compare);
  json base = j;
  base.erase("compare");
  // The scenario without the list must be valid on its own: its mistakes under their own names.
  const Scenario base_scenario = scenario_from_json(base, lines);
  if (!entries.is_array() || entries.empty())
    throw Refusal(list_path, "must list at least one controller: a kind (" + kControllerKinds.joined() +
                                 "), plugin:FILE.so, or an object of controller fields");
  const json base_controller = base.contains("controller") ? base["controller"] : json::object();

  ErrorList errors;
  std::vector<ComparedRun> runs;
  std::set<std::string> names;
  for (std::size_t i = 0; i < entries.size(); ++i) {
    const std::string at = index_path(list_path, i);
    const json& entry = entries[i];
    json patch;
    std::string name;
    if (entry.is_string()) {
      try {
        const ControllerChoice choice = parse_controller_choice(entry.get<std::string>(), at);
        name = choice_run_name(choice);
        patch = controller_patch(choice);
      } catch (const Refusal& e) {
        for (const Error& err : e.errors()) errors.push_back(err);
        continue;
      }
    } else if (entry.is_object()) {
      patch = entry;
      if (patch.contains("name")) {
        if (!patch["name"].is_string()) {
          errors.push_back({ErrorKind::invalid, at + ".name", std::string("expected a string, got ") + type_name(patch["name"])});
          continue;
        }
        name = patch["name"].get<std::string>();
        patch.erase("name");
      } else {
        name = patch.contains("kind") && patch["kind"].is_string() ? patch["kind"].get<std::string>()
                                                                    : controller_kind_name(base_scenario.controller.kind);
      }
    } else {
      errors.push_back({ErrorKind::invalid, at,
                        std::string("expected a controller kind or an object of controller fields, got ") + type_name(entry)});
      continue;
    }
    const std::string name_path = entry.is_object() && entry.contains("name") ? at + ".name" : at;
    if (!valid_run_name(name)) {
      errors.push_back({ErrorKind::invalid, name_path,
                        "\"" + name + "\" cannot name a run: 1 to 64 letters, digits, '_' or '-' (it names the run's files)"});
      continue;
    }
    if (!names.insert(name).second) {
      errors.push_back({ErrorKind::invalid, name_path, "\"" + name + "\" names two runs: give each entry its own \"name\""});
      continue;
    }
    json scenario = base;
    json controller = base_controller;
    controller.merge_patch(patch);
    scenario["controller"] = controller;
    try {
      runs.push_back({name, scenario_from_json(scenario, lines)});
    } catch (const Refusal& e) {
      collect_entry_errors(e, at, entry.is_string(), errors);
    }
  }
  if (!errors.empty()) throw Refusal(std::move(errors));
  return runs;
}

json comparison_to_json(const Scenario& base, const std::vector<ComparedRun>& runs) {
  json j = scenario_to_json(base);
  json list = json::array();
  for (const ComparedRun& r : runs) {
    json controller = scenario_to_json(r.scenario)["controller"];
    // A merge patch leaves what it does not name: a bound this run derives must say so.
    for (const char* bound : {"mass_max", "max_failed_motors", "delta0"})
      if (!controller["bounds"].contains(bound)) controller["bounds"][bound] = nullptr;
    json entry = {{"name", r.name}};
    entry.update(controller);
    list.push_back(std::move(entry));
  }
  j["compare"] = std::move(list);
  return j;
}

void refuse_controller_override(bool comparison, bool controller_given) {
  if (comparison && controller_given)
    throw Refusal("--controller", "a comparison runs the controllers it lists; name them with --compare instead");
}

std::string single_run_name(const nlohmann::json& scenario) {
  if (!scenario.is_object()) return "";
  const auto c = scenario.find("controller");
  if (c == scenario.end() || !c->is_object()) return "";
  const auto kind = c->find("kind");
  return kind != c->end() && kind->is_string() ? kind->get<std::string>() : "";
}

}  // namespace hstsim::codec
