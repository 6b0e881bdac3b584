// libFuzzer target: WebSocket command messages, parsed as the session does. Any bytes give a
// command or a Refusal; never a crash or another exception.

#include <cstddef>
#include <cstdint>
#include <string>

#include "server/codec/api_codec.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const hstsim::ControllerSpec current;
  const std::string text(reinterpret_cast<const char*>(data), size);
  nlohmann::json id;
  try {
    const nlohmann::json msg = hstsim::codec::parse_json(text);
    hstsim::codec::ws_command_from_json(msg, id, current);
  } catch (const hstsim::Refusal&) {
  }
  return 0;
}
