// hstsim: one binary: run, serve, snapshot, batch, batch-merge, tune (server/INTERFACES.md). This file
// only parses the command line.

#include <CLI/CLI.hpp>

#include <cstdio>
#include <optional>
#include <string>

#include "engine/core/enum_names.hpp"
#include "hstsim_version.hpp"
#include "server/cli/cli_options.hpp"
#include "server/codec/controller_choice.hpp"
#include "server/codec/mat_writer.hpp"
#include "server/codec/number_text.hpp"
#include "server/codec/trace_format.hpp"
#include "server/render/snapshot_look.hpp"

namespace {

using namespace hstsim::cli;

/// A built-in kind or plugin:FILE.so, refused in the codec's words.
const CLI::Validator kControllerChoice(
    [](std::string& name) -> std::string {
      try {
        (void)hstsim::codec::parse_controller_choice(name, "");
        return "";
      } catch (const hstsim::Refusal& e) {
        return e.errors().front().message;
      }
    },
    "KIND|plugin:FILE.so");
/// --every-steps by the rule and in the words of GET /api/trace's every_steps (1e3 is 1000 there
/// too), rewritten as the whole number the option holds.
const CLI::Validator kEverySteps(
    [](std::string& text) -> std::string {
      try {
        text = std::to_string(hstsim::codec::every_steps_of(hstsim::codec::number_text(text, ""), ""));
        return "";
      } catch (const hstsim::Refusal& e) {
        return e.errors().front().message;
      }
    },
    "1.." + std::to_string(hstsim::codec::kMaxEverySteps));
const std::string kChoices = hstsim::kControllerKinds.joined() + " or plugin:FILE.so";

/// The overrides `run` and `batch` both take, with one wording and one list of controllers.
void add_scenario_overrides(CLI::App* cmd, std::optional<double>& dt, std::optional<double>& duration,
                            std::optional<std::string>& controller) {
  cmd->add_option("--dt", dt, "integration step [s], overrides the scenario");
  cmd->add_option("--duration", duration, "simulated time [s], overrides the scenario");
  cmd->add_option("--controller", controller, "run this controller on the scenario instead: " + kChoices)
      ->check(kControllerChoice);
}

/// hstsim run: one scenario (or a comparison) headless, its files written.
CLI::App* add_run(CLI::App& app, RunOptions& run) {
  CLI::App* run_cmd = app.add_subcommand("run", "simulate a scenario as fast as possible; write trace.csv and metrics.json");
  CLI::Option* run_scenario =
      run_cmd->add_option("--scenario", run.scenario, "scenario file or preset name (paper-case1 .. paper-case5)");
  CLI::Option* run_line = run_cmd->add_option(
      "--line", run.line,
      "line file (.json or .csv): drive the scenario over it (the line replaces its modes, reference and duration); alone, "
      "the default scenario's train and adaptive law");
  run_cmd->callback([run_scenario, run_line] {
    if (run_scenario->count() == 0 && run_line->count() == 0) throw CLI::RequiredError("--scenario or --line");
  });
  run_cmd->add_option("--out", run.out_dir, "output directory (created if missing)");
  add_scenario_overrides(run_cmd, run.dt, run.duration, run.controller);
  run_cmd->add_option("--compare", run.compare,
                      "controllers side by side, e.g. adaptive,fixed_gain,pid,plugin:FILE.so: trace-NAME.csv each, metrics.json keyed by name")
      ->delimiter(',')
      ->check(kControllerChoice);
  run_cmd->add_option("--output-every", run.output_every, "seconds of simulated time between trace rows");
  run_cmd->add_option("--every-steps", run.every_steps,
                      "a trace row every N steps of dt (1: every step) instead of --output-every; the trajectory is unchanged")
      ->transform(kEverySteps)
      ->excludes("--output-every");
  run_cmd->add_option("--format", run.formats, "trace files: csv (trace.csv), mat (trace.mat, MATLAB), or csv,mat")
      ->delimiter(',')
      ->check(CLI::IsMember(hstsim::codec::kTraceFileFormats.list()));
  run_cmd->add_option("--mat-version", run.mat_version, "MAT file version: 5, or 7.3 (HDF5) where matio has it")
      ->check(CLI::IsMember(hstsim::codec::kMatVersions.list()));
  run_cmd->add_flag_callback("--quiet", [&run] { run.progress = false; }, "no progress bar");
  return run_cmd;
}

/// hstsim serve. The main options may also come from HSTSIM_* variables (the container image
/// sets them, so that its health check and a `serve --token T` override agree); the command line wins.
CLI::App* add_serve(CLI::App& app, ServeOptions& serve) {
  CLI::App* serve_cmd = app.add_subcommand("serve", "serve the dashboard, REST and WebSocket API on one port");
  serve_cmd->add_option("--bind", serve.bind, "address to listen on")->envname("HSTSIM_BIND");
  serve_cmd->add_option("--port", serve.port, "TCP port (0 = any free port)")->check(CLI::Range(0, 65535))->envname("HSTSIM_PORT");
  serve_cmd->add_option("--scenario", serve.scenario, "scenario file or preset name loaded at start");
  serve_cmd->add_option("--compare", serve.compare,
                        "controllers side by side in the live run, e.g. adaptive,fixed_gain,pid,plugin:NAME (NAME: a law of "
                        "--controllers, by the name it declares)")
      ->delimiter(',')
      ->check(kControllerChoice);
  serve_cmd->add_option("--token", serve.token, "require this bearer token for state-changing calls and /ws")
      ->envname("HSTSIM_TOKEN");
  serve_cmd->add_option("--web-root", serve.web_root, "directory of the dashboard's static files")->envname("HSTSIM_WEB_ROOT");
  serve_cmd->add_option("--lines", serve.lines_dir, "directory of the line files a scenario may name (GET /api/lines)")
      ->envname("HSTSIM_LINES_DIR");
  serve_cmd->add_option("--controllers", serve.controllers_dir,
                        "directory of plugin laws (*.so) clients may name by their declared name (GET /api/controllers); "
                        "each runs inside the server with its rights");
  serve_cmd->add_option("--base-path", serve.base_path,
                         "serve everything under this path, where a reverse proxy mounts it (e.g. /hstsim/)")
      ->envname("HSTSIM_BASE_PATH");
  serve_cmd->add_option("--allow-origin", serve.allow_origins, "extra Origin allowed to open /ws (repeatable)");
  serve_cmd->add_option("--allow-host", serve.allow_hosts,
                         "extra host name accepted in the Host header, on any port, or as name:port (repeatable)");
  serve_cmd->add_option("--threads", serve.threads, "I/O threads")->check(CLI::Range(1, 64));
  serve_cmd->add_option("--sim-threads", serve.sim_threads,
                        "threads that step every session, paced ones before those at max speed (default: one per core)")
      ->check(CLI::Range(1u, 1024u));
  serve_cmd->add_option("--max-sessions", serve.max_sessions, "sessions clients may create at once (POST /api/sessions; 429 beyond)")
      ->check(CLI::Range(0, 100000));
  serve_cmd->add_option("--session-idle-timeout", serve.session_idle_timeout_s,
                        "seconds a created session lives with no client connected and no request")
      ->check(CLI::Range(1, 30 * 24 * 3600));
  serve_cmd->add_option("--instance", serve.instance,
                        "this process's name when several serve behind one proxy: session ids start with NAME- "
                        "so that the proxy can route them (a-z, 0-9, '-')")
      ->envname("HSTSIM_INSTANCE");
  serve_cmd->add_flag("--no-root-session", serve.no_root_session,
                      "serve no default session at /api, /ws, /foxglove and /: only sessions created under /s/{id}/");
  serve_cmd->add_option("--ws-max-message", serve.ws_max_message, "largest WebSocket message accepted, bytes (1009 beyond)")
      ->check(CLI::Range(std::size_t{1024}, std::size_t{1} << 30));
  return serve_cmd;
}

/// hstsim snapshot: a scenario run headless and drawn to PNG.
CLI::App* add_snapshot(CLI::App& app, SnapshotOptions& snap) {
  CLI::App* snap_cmd = app.add_subcommand("snapshot", "run a scenario headless and render the track plot to PNG (OSMesa)");
  snap_cmd->add_option("--scenario", snap.scenario, "scenario file or preset name")->required();
  snap_cmd->add_option("--out", snap.out, "PNG file to write")->required();
  // Checked by read_snapshot_look(), as GET /api/snapshot.png's query is: one wording of each refusal.
  using namespace hstsim::render;
  const std::string sides = std::to_string(kMinImageSide) + ".." + std::to_string(kMaxImageSide);
  std::string panels;
  for (const char* p : kTrackPanels.names) panels += (panels.empty() ? "" : ",") + std::string(p);
  snap_cmd->add_option("--width", snap.look.width, "image width in pixels, " + sides + " (default 1280)");
  snap_cmd->add_option("--height", snap.look.height, "image height in pixels, " + sides + " (default 720)");
  std::string themes = kThemes.alternatives();  // the first is the default
  themes.insert(std::string(kThemes.names[0]).size(), " (default)");
  snap_cmd->add_option("--theme", snap.look.theme, themes);
  snap_cmd->add_option("--panels", snap.look.panels, "comma-separated panels: " + panels);
  snap_cmd->add_option("--from", snap.from, "start of the time window [s]");
  snap_cmd->add_option("--to", snap.to, "end of the time window [s]");
  snap_cmd->add_option("--compare", snap.compare,
                       "controllers side by side, e.g. adaptive,fixed_gain,pid,plugin:FILE.so: every run in the error, speed_error and force panels")
      ->delimiter(',')
      ->check(kControllerChoice);
  return snap_cmd;
}

/// hstsim batch: a campaign.
CLI::App* add_batch(CLI::App& app, BatchOptions& batch) {
  CLI::App* batch_cmd = app.add_subcommand(
      "batch", "a campaign: many runs of a scenario with fields drawn from distributions; results.csv, summary.json, worst/, plots/");
  batch_cmd->add_option("--scenario", batch.campaign.scenario, "base scenario: file or preset name");
  batch_cmd->add_option("--spec", batch.campaign.spec, "campaign file (JSON) instead of --scenario and --vary");
  batch_cmd->add_option("--vary", batch.campaign.vary,
                        "PATH[,PATH...]=DIST, e.g. 'faults[0].from=uniform(100,900)'; DIST: uniform(a,b), loguniform(a,b), "
                        "normal(mu,sigma), int(a,b), choice(x,...), grid(a,b,n) (repeatable)");
  batch_cmd->add_option("--samples", batch.campaign.samples, "random draws (per grid point when grids are given)");
  batch_cmd->add_option("--seed", batch.campaign.seed, "seed of the draws (default 1)");
  add_scenario_overrides(batch_cmd, batch.campaign.dt, batch.campaign.duration, batch.campaign.controller);
  batch_cmd->add_option("--compare", batch.campaign.compare,
                        "controllers side by side on every sample, e.g. adaptive,fixed_gain,pid,plugin:FILE.so: one results row each")
      ->delimiter(',')
      ->check(kControllerChoice);
  batch_cmd->add_option("--worst", batch.campaign.worst, "how many worst samples to keep as scenario files (default 10)");
  batch_cmd->add_option("--rank-by", batch.campaign.rank_by, "the metric that ranks the worst samples and the plots show (default max_abs_e_after_100s)");
  batch_cmd->add_option("--format", batch.campaign.formats,
                        "results files: csv (results.csv, always written), mat (results.mat too, for MATLAB), or csv,mat")
      ->delimiter(',')
      ->check(CLI::IsMember(hstsim::codec::kTraceFileFormats.list()));
  batch_cmd->add_option("--mat-version", batch.campaign.mat_version, "results.mat version: 5, or 7.3 (HDF5) where matio has it")
      ->check(CLI::IsMember(hstsim::codec::kMatVersions.list()));
  batch_cmd->add_option("--jobs", batch.jobs, "worker threads (default: every core this process may use)")->check(CLI::Range(1, 1024));
  batch_cmd->add_option("--shard", batch.shard, "run only shard i of N (i/N, from 0): the samples with number mod N = i");
  batch_cmd->add_option("--out", batch.out, "output directory (must not hold a campaign)");
  batch_cmd->add_option("--resume", batch.resume, "finish the interrupted campaign in this directory");
  batch_cmd->add_flag_callback("--quiet", [&batch] { batch.progress = false; }, "no progress bar");
  return batch_cmd;
}

/// hstsim batch-merge: a sharded campaign's directories combined.
CLI::App* add_batch_merge(CLI::App& app, BatchMergeOptions& merge) {
  CLI::App* merge_cmd = app.add_subcommand("batch-merge", "combine the shard directories of a campaign into the files of the whole campaign");
  merge_cmd->add_option("dirs", merge.shard_dirs, "shard directories (hstsim batch --shard i/N --out DIR)")->required();
  merge_cmd->add_option("--out", merge.out, "output directory (must not hold a campaign)")->required();
  return merge_cmd;
}

/// hstsim tune: a campaign's samples under candidate gains, an NLopt optimizer choosing them.
CLI::App* add_tune(CLI::App& app, TuneOptions& tune) {
  CLI::App* cmd = app.add_subcommand(
      "tune", "tune number fields (gains) over a campaign's samples with an NLopt optimizer; tune.csv, tune.json, tuned.scenario.json");
  cmd->add_option("--campaign", tune.campaign, "campaign file: the samples every candidate runs");
  cmd->add_option("--spec", tune.spec, "tune file (JSON) instead of --campaign and --param");
  cmd->add_option("--param", tune.params, "PATH=lin(lo,hi) or PATH=log(lo,hi), e.g. 'controller.r1=log(0.1,10)' (repeatable)");
  cmd->add_option("--objective", tune.objective, "the metric to minimise (default max_abs_e_after_100s)");
  cmd->add_option("--over", tune.over, "how the samples' values make the objective: max (default), p95 or mean");
  cmd->add_option("--constraint", tune.constraints, "METRIC<=VALUE on the worst sample, e.g. 'max_abs_F<=1.2e6' (cobyla, isres; repeatable)");
  cmd->add_option("--optimizer", tune.optimizer, "NLopt's bobyqa (default), cobyla, sbplx, crs2 or isres");
  cmd->add_option("--budget", tune.budget, "evaluations (each a whole campaign)");
  cmd->add_option("--seed", tune.seed, "seed of crs2's and isres's draws (default 1)");
  cmd->add_option("--validate-seed", tune.validate_seed, "seed of the validation campaign (default: the campaign's + 1)");
  cmd->add_option("--validate-samples", tune.validate_samples, "samples of the validation campaign (default: the campaign's)");
  cmd->add_option("--samples", tune.samples, "samples of the tuning campaign, overrides the campaign file");
  cmd->add_option("--duration", tune.duration, "simulated time [s], overrides the campaign file");
  cmd->add_option("--jobs", tune.jobs, "worker threads per evaluation (default: every core this process may use)")->check(CLI::Range(1, 1024));
  cmd->add_option("--out", tune.out, "output directory (must not hold a tune)");
  cmd->add_option("--resume", tune.resume, "go on with the interrupted tune in this directory");
  cmd->add_flag_callback("--quiet", [&tune] { tune.progress = false; }, "no progress bar");
  cmd->add_option("--slurm", tune.slurm,
                  "run each evaluation as a Slurm job array of this task script (docker/slurm/campaign-array.sbatch), "
                  "with sbatch --wait; DIR must be on a file system the nodes see");
  cmd->add_option("--slurm-shards", tune.slurm_shards, "array tasks per evaluation with --slurm (default 4)")->check(CLI::Range(1, 100000));
  cmd->add_option("--slurm-opt", tune.slurm_options,
                  "an sbatch option for every job with --slurm, e.g. --slurm-opt=--partition=compute (repeatable)");
  return cmd;
}

bool is_command(CLI::App& app, const std::string& word) {
  for (const CLI::App* sub : app.get_subcommands({}))
    if (sub->get_name() == word) return true;
  return false;
}

/// "run, serve, snapshot, batch, batch-merge": for the refusal of a word that is none of them.
std::string command_names(CLI::App& app) {
  std::string names;
  for (const CLI::App* sub : app.get_subcommands({})) names += (names.empty() ? "" : ", ") + sub->get_name();
  return names;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"hstsim: adaptive fault-tolerant position tracking of a high-speed train (Mao et al., IEEE TVT 2018)"};
  app.set_version_flag("--version", std::string("hstsim ") + hstsim::kVersion);
  app.require_subcommand(1);
  RunOptions run;
  ServeOptions serve;
  SnapshotOptions snap;
  BatchOptions batch;
  BatchMergeOptions merge;
  TuneOptions tune;
  CLI::App* run_cmd = add_run(app, run);
  CLI::App* serve_cmd = add_serve(app, serve);
  CLI::App* snap_cmd = add_snapshot(app, snap);
  CLI::App* batch_cmd = add_batch(app, batch);
  CLI::App* merge_cmd = add_batch_merge(app, merge);
  CLI::App* tune_cmd = add_tune(app, tune);

  if (argc > 1 && argv[1][0] != '-' && !is_command(app, argv[1])) {
    std::fprintf(stderr, "hstsim: unknown command \"%s\" (%s; see hstsim --help)\n", argv[1], command_names(app).c_str());
    return 2;
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "hstsim: %s (see hstsim --help)\n", e.what());
    return 2;
  }
  if (*run_cmd) return run_command(run);
  if (*serve_cmd) return serve_command(serve);
  if (*snap_cmd) return snapshot_command(snap);
  if (*batch_cmd) return batch_command(batch);
  if (*merge_cmd) return batch_merge_command(merge);
  if (*tune_cmd) return tune_command(tune);
  return 2;
}
