#pragma once
// Sec-WebSocket-Protocol negotiation: the client lists what it speaks, the server answers with one
// of them it serves (RFC 6455, 4.2.2), or with none.

#include <span>
#include <string>
#include <string_view>

namespace hstsim::codec {

/// The first of `ours` (in our order of preference) that the header `offered` (a comma-separated
/// list) names, or "" when it names none of them.
std::string pick_subprotocol(std::string_view offered, std::span<const std::string_view> ours);

}  // namespace hstsim::codec
