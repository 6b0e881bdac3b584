// Subcommands that later commits provide.
#include <cstdio>

#include "server/cli/cli_options.hpp"

namespace hstsim::cli {
int serve_command(const ServeOptions&) {
  std::fprintf(stderr, "hstsim serve: not part of this build yet\n");
  return 1;
}
}  // namespace hstsim::cli
