#pragma once
// Parsed command lines of `hstsim run | serve | snapshot | batch | batch-merge | tune` (server/INTERFACES.md).

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "server/render/snapshot_look.hpp"
#include "server/study/campaign_flags.hpp"

namespace hstsim::cli {

struct RunOptions {
  std::string scenario;                 // file or preset name ("" with --line: the default scenario)
  std::optional<std::string> line;      // a line file (.json, .csv) that replaces the scenario's modes and reference
  std::string out_dir = ".";            // trace.csv and metrics.json go here
  std::optional<double> dt;             // s, overrides the scenario
  std::optional<double> duration;       // s
  std::optional<double> output_every;   // s
  std::uint64_t every_steps = 0;        // >= 1: a trace row every N steps of dt instead of output_every
  std::vector<std::string> formats = {"csv"};  // trace files: csv (trace.csv), mat (trace.mat)
  std::string mat_version = "5";        // 5 or 7.3
  std::optional<std::string> controller;  // adaptive | fixed_gain | pid: run a baseline on the scenario
  std::vector<std::string> compare;     // controller kinds side by side (replaces the file's compare)
  bool progress = true;                 // progress bar when stderr is a terminal
};

struct ServeOptions {
  std::string bind = "127.0.0.1";
  int port = 8080;
  std::string scenario = "paper-case2";
  std::vector<std::string> compare;     // controller kinds side by side (replaces the file's compare)
  std::string token;
  std::string web_root;                 // empty: the build's web output
  std::string lines_dir;                // empty: the source tree's assets/lines
  std::string controllers_dir;          // --controllers: plugin laws clients may name; empty: none
  std::string base_path;                // a reverse proxy's mount point, e.g. /hstsim/; empty: the root
  std::vector<std::string> allow_origins;
  std::vector<std::string> allow_hosts;
  int threads = 1;
  unsigned sim_threads = 0;              // the pool that steps every session; 0: one per core
  std::size_t ws_max_message = 1 << 20;  // bytes
  std::size_t max_sessions = 64;         // created sessions at once
  int session_idle_timeout_s = 30 * 60;  // s
  bool no_root_session = false;          // only created sessions, under /s/{id}/
  std::string instance;                  // prefix of the session ids (several processes behind a proxy)
};

struct SnapshotOptions {
  std::string scenario;
  std::string out;
  render::SnapshotLookText look;       // width, height, theme, panels as given
  std::optional<double> from, to;       // s
  std::vector<std::string> compare;     // controller kinds side by side (replaces the file's compare)
};

struct BatchOptions {
  study::CampaignFlags campaign;        // --scenario, --spec, --vary, --samples, ... (the spec)
  std::string resume;                   // a campaign directory to finish
  std::string out;
  std::string shard;                    // "i/N", empty = the whole campaign
  int jobs = 0;                         // 0 = every core this process may use
  bool progress = true;
};

struct TuneOptions {
  std::string campaign;                 // campaign file (or --spec)
  std::string spec;                     // tune file
  std::string resume;                   // a tune directory to go on with
  std::string out;
  std::vector<std::string> params;      // PATH=lin(lo,hi) | PATH=log(lo,hi)
  std::optional<std::string> objective;
  std::optional<std::string> over;      // max | p95 | mean
  std::vector<std::string> constraints; // METRIC<=VALUE
  std::optional<std::string> optimizer;
  std::optional<std::uint64_t> budget;
  std::optional<std::uint64_t> seed;
  std::optional<std::uint64_t> validate_seed;
  std::optional<std::uint64_t> validate_samples;
  std::optional<std::uint64_t> samples; // overrides the campaign's
  std::optional<double> duration;       // s, overrides the campaign's
  int jobs = 0;                         // 0 = every core this process may use
  bool progress = true;
  std::string slurm;                    // the array task script: each campaign as a Slurm job array
  std::optional<std::uint64_t> slurm_shards;
  std::vector<std::string> slurm_options;  // sbatch's own options
};

struct BatchMergeOptions {
  std::vector<std::string> shard_dirs;
  std::string out;
};

/// Each returns the process exit status (0 ok, 1 run failed, 2 bad input; batch: 130 interrupted).
int run_command(const RunOptions& opts);
int batch_command(const BatchOptions& opts);
int batch_merge_command(const BatchMergeOptions& opts);
int tune_command(const TuneOptions& opts);
int serve_command(const ServeOptions& opts);
int snapshot_command(const SnapshotOptions& opts);

}  // namespace hstsim::cli
