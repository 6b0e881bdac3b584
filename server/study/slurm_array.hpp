#pragma once
// A campaign run as a Slurm job array: its campaign.json written into a directory every node
// sees, `sbatch --wait --array=0-(K-1)` of the array task script (docker/slurm/
// campaign-array.sbatch: task k runs `hstsim batch --shard k/K`), and, once every task has
// succeeded, the shards merged by batch-merge's own code. Slurm does all the scheduling; hstsim
// only submits and waits. Used by `hstsim tune --slurm` for each evaluation.

#include <atomic>
#include <cstdint>
#include <string>
#include <vector>

#include "server/study/campaign.hpp"

namespace hstsim::study {

struct SlurmArray {
  std::string script;                      // the array task script
  std::uint64_t shards = 4;                // array tasks per campaign (at most its samples)
  std::vector<std::string> sbatch_options; // passed to sbatch as they are, e.g. --partition=compute
  std::string hstsim;                      // the binary the tasks run (HSTSIM): the caller's own
  std::string sbatch = "sbatch";           // the client, found on PATH
  std::string scancel = "scancel";
};

/// Thrown when the stop flag was raised while the job ran: the job is cancelled.
struct SlurmInterrupted {};

/// Runs `campaign` as a job array in `dir` (emptied first; a shared file system) and returns
/// the rows of its merged results.csv, header left out: the bytes `hstsim batch` of the same
/// campaign writes. A failed submission, a failed task or an incomplete shard throws
/// std::runtime_error naming the job and its tasks' output files; a raised `stop` cancels the
/// job and throws SlurmInterrupted.
std::string run_campaign_on_slurm(const SlurmArray& slurm, const Campaign& campaign, const std::string& dir,
                                  const std::atomic<bool>* stop, const codec::PluginLoader& plugins);

}  // namespace hstsim::study
