#include "server/study/sample_runner.hpp"

#include "engine/runtime/headless_run.hpp"
#include "server/codec/json_reader.hpp"
#include "server/codec/run_report.hpp"
#include "server/codec/scenario_codec.hpp"
#include "server/study/results_table.hpp"

namespace hstsim::study {

using nlohmann::json;

namespace {

std::string joined(const std::vector<Error>& errors) {
  std::string s;
  for (const Error& e : errors) s += (s.empty() ? "" : "; ") + to_string(e);
  return s;
}

/// What the message column says about a run: its divergence, the commands it refused.
std::string run_message(const runtime::HeadlessRun& run) {
  std::string s;
  if (run.status.state == RunState::diverged)
    s = "diverged at t = " + format_number(run.status.t) + " s: " + run.status.reason;
  for (const runtime::RunnerEvent& e : run.refused)
    s += (s.empty() ? "" : "; ") + std::string("refused at t = ") + format_number(e.t) + " s: " + e.text;
  return s;
}

}  // namespace

SampleResult run_sample(const Campaign& campaign, std::uint64_t sample, const std::function<bool()>& interrupted) {
  const std::vector<json> values = campaign.draws(sample);
  const json scenario_json = campaign.scenario_json(values);
  SampleResult out;
  std::vector<codec::ComparedRun> runs;
  try {
    runs = campaign.runs(scenario_json);
  } catch (const Refusal& e) {
    for (const std::string& name : campaign.run_names(scenario_json)) {
      append_result_row(out.rows, sample, values, name, "invalid", nullptr, joined(e.errors()));
      ++out.failed;
    }
    return out;
  }
  // The compared controllers one after another, in the list's order, each on its own copy.
  for (const codec::ComparedRun& r : runs) {
    try {
      const runtime::HeadlessRun run = runtime::run_headless(r.scenario, [&](const Simulation&) {
        if (interrupted()) throw SampleInterrupted{};
      });
      const json report = codec::run_report_to_json(r.scenario, run, 0.0);
      const std::string status = report["status"].get<std::string>();
      append_result_row(out.rows, sample, values, r.name, status, report, run_message(run));
      out.failed += status == "finished" ? 0 : 1;
    } catch (const SampleInterrupted&) {
      throw;
    } catch (const std::exception& e) {
      append_result_row(out.rows, sample, values, r.name, "error", nullptr, e.what());
      ++out.failed;
    }
  }
  return out;
}

json sample_scenario_file(const Campaign& campaign, std::uint64_t sample, const std::string& controller) {
  const std::vector<json> values = campaign.draws(sample);
  const std::vector<codec::ComparedRun> runs = campaign.runs(campaign.scenario_json(values));
  const codec::ComparedRun* run = &runs.front();
  for (const codec::ComparedRun& r : runs)
    if (r.name == controller) run = &r;
  Scenario sc = run->scenario;
  const std::vector<std::string> columns = campaign.columns();
  std::string drawn;
  for (std::size_t k = 0; k < values.size(); ++k)
    drawn += (k ? ", " : "") + columns[k] + " = " + (values[k].is_string() ? values[k].get<std::string>() : values[k].dump());
  const std::string compared = campaign.compare_names().empty() ? "" : ", controller " + run->name;
  sc.description = "sample " + std::to_string(sample) + " of a campaign on " + sc.name + " (seed " +
                   std::to_string(campaign.spec().seed) + compared + ")" + (drawn.empty() ? "" : ": " + drawn);
  sc.name = sc.name + " sample " + std::to_string(sample);
  return codec::scenario_to_json(sc);
}

}  // namespace hstsim::study
