#include "server/cli/snapshot_service.hpp"

namespace hstsim::cli {

std::unique_ptr<http::SnapshotService> make_snapshot_service(runtime::SimRunner&) { return nullptr; }

}  // namespace hstsim::cli
