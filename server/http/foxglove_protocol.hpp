#pragma once
// The Foxglove WebSocket protocol on /foxglove (and on /ws for a client that offers it): on open
// serverInfo and the advertised channels (samples, events); subscribe and unsubscribe; each
// subscribed channel's messages as binary messageData stamped with simulated time, and the
// simulated time as the server's clock (binary time); the gains as
// parameters (getParameters, setParameters with the validation of POST /api/gains,
// subscribeParameterUpdates); refusals as status messages. Messages of the protocol this server
// does not offer (client publishing, services, assets, the connection graph) are refused the same way.

#include <nlohmann/json_fwd.hpp>

#include <cstdint>
#include <map>
#include <set>
#include <string>

#include "engine/runtime/sim_runner.hpp"
#include "server/http/ws_protocol.hpp"

namespace hstsim::http {

class FoxgloveProtocol : public WsProtocol {
 public:
  /// `session_id` names this server process (a Foxglove client resets its state when it changes).
  FoxgloveProtocol(runtime::SimRunner& runner, std::string session_id)
      : runner_(runner), session_id_(std::move(session_id)) {}

  void open(std::weak_ptr<WsPeer> peer, WsOutput& out) override;
  void message(std::string_view data, bool binary, WsOutput& out) override;
  void broadcast(const Broadcast& b, WsOutput& out) override;

  /// Subscriptions by id: the channel each one reads.
  const std::map<std::uint32_t, std::uint32_t>& subscriptions() const { return subscriptions_; }

 private:
  void subscribe(const nlohmann::json& msg, WsOutput& out);
  void unsubscribe(const nlohmann::json& msg, WsOutput& out);
  void get_parameters(const nlohmann::json& msg, WsOutput& out);
  void set_parameters(const nlohmann::json& msg, WsOutput& out);
  void parameter_updates(const nlohmann::json& msg, bool subscribe, WsOutput& out);

  runtime::SimRunner& runner_;
  const std::string session_id_;
  std::weak_ptr<WsPeer> peer_;
  std::map<std::uint32_t, std::uint32_t> subscriptions_;  // subscription id -> channel id
  std::set<std::string> parameter_subscriptions_;
};

}  // namespace hstsim::http
