#pragma once
// Runs a shard's samples on worker threads and hands their rows to a sink in sample order,
// whatever order they finish in: a sample's rows wait in a reorder buffer until every earlier
// sample is written. A worker starts a sample only while it is fewer than `window` positions
// ahead of the oldest unwritten one, so the buffer (and the memory) stays bounded however long
// the campaign and however slow one sample is.
//
// Stopping: when `stop` turns true (SIGINT, SIGTERM) no new sample starts and the running ones
// are abandoned at their next output time; the rows already finished are all written, in order
// (those after an abandoned sample too: the table is then sorted with gaps, which --resume fills).

#include <atomic>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "server/study/campaign.hpp"

namespace hstsim::study {

struct Progress {
  std::uint64_t done = 0;    // samples of the shard in the table, including those of an earlier run
  std::uint64_t failed = 0;  // of them, samples with a row that is not `finished`
  std::uint64_t total = 0;   // samples of the shard
  std::uint64_t ran = 0;     // samples run by this call
  double elapsed_s = 0.0;    // s of wall time since this call started
};

/// Where the rows go; called with the scheduler's lock held, in sample order. May throw
/// std::runtime_error (a full disk): the run then stops as if interrupted and reports it.
using RowSink = std::function<void(std::uint64_t sample, const std::string& rows)>;

struct ScheduleRequest {
  const Campaign* campaign = nullptr;
  Shard shard;
  /// Per position k of the shard (sample shard.sample(k)): already in the table (a resumed
  /// campaign); empty = none.
  const std::vector<bool>* done = nullptr;
  std::uint64_t done_failed = 0;  // failures among those, for the progress line
  int jobs = 1;                   // worker threads, >= 1
  std::size_t window = 0;         // reorder window in samples; 0 = 64 per job
  const std::atomic<bool>* stop = nullptr;
  /// Called after each finished sample, with the lock held (keep it short).
  std::function<void(const Progress&)> on_progress;
};

struct ScheduleOutcome {
  Progress progress;
  bool interrupted = false;  // stopped before every sample was done
  std::string error;         // the sink's failure, if any
};

ScheduleOutcome run_samples(const ScheduleRequest& request, const RowSink& sink);

}  // namespace hstsim::study
