// hstsim snapshot: run a scenario headless and render the track plot to PNG.
#include <cstdio>

#include "server/cli/cli_options.hpp"

namespace hstsim::cli {
int snapshot_command(const SnapshotOptions&) {
  std::fprintf(stderr, "hstsim snapshot: not part of this build yet\n");
  return 1;
}
}  // namespace hstsim::cli
