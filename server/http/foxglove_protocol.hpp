#pragma once
// The Foxglove WebSocket protocol on /foxglove (and on /ws for a client that offers it): on open
// serverInfo and the advertised channels (samples, events, and during a comparison one per run,
// unadvertised and advertised as a scenario load changes the runs); subscribe and unsubscribe; each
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
#include <vector>

#include "engine/runtime/sim_runner.hpp"
#include "server/codec/foxglove_codec.hpp"
#include "server/http/ws_protocol.hpp"

namespace hstsim::http {

class FoxgloveProtocol : public WsProtocol {
 public:
  /// `session_id` names the session (the root's: this server process; a Foxglove client resets
  /// its state when it changes).
  /// `can_steer` false: a watch-only connection, whose parameter changes are refused.
  FoxgloveProtocol(runtime::SimRunner& runner, std::string session_id, bool can_steer = true)
      : runner_(runner), session_id_(std::move(session_id)), can_steer_(can_steer) {}

  void open(std::weak_ptr<WsPeer> peer, WsOutput& out) override;
  void message(std::string_view data, bool binary, WsOutput& out) override;
  void broadcast(const Broadcast& b, WsOutput& out) override;

  /// Subscriptions by id: the channel each one reads.
  const std::map<std::uint32_t, std::uint32_t>& subscriptions() const { return subscriptions_; }
  /// The channels of a comparison's runs advertised now, by run name.
  const std::map<std::string, std::uint32_t>& run_channels() const { return run_channels_; }

 private:
  void subscribe(const nlohmann::json& msg, WsOutput& out);
  void unsubscribe(const nlohmann::json& msg, WsOutput& out);
  void get_parameters(const nlohmann::json& msg, WsOutput& out);
  void set_parameters(const nlohmann::json& msg, WsOutput& out);
  void parameter_updates(const nlohmann::json& msg, bool subscribe, WsOutput& out);
  /// Advertises the runs that appeared in `runs`, unadvertises those that vanished (and ends the
  /// subscriptions to them).
  void follow_runs(const std::vector<std::string>& runs, WsOutput& out);
  std::vector<codec::foxglove::RunChannel> new_run_channels(const std::vector<std::string>& runs);
  bool is_run_channel(std::uint32_t channel) const;

  runtime::SimRunner& runner_;
  const std::string session_id_;
  const bool can_steer_;
  std::weak_ptr<WsPeer> peer_;
  std::map<std::uint32_t, std::uint32_t> subscriptions_;  // subscription id -> channel id
  std::set<std::string> parameter_subscriptions_;
  std::uint64_t opened_version_ = 0;                 // the snapshot open() advertised from
  std::vector<std::string> runs_;                    // the runs advertised, primary first
  std::map<std::string, std::uint32_t> run_channels_;  // run name -> channel id
  std::uint32_t next_channel_ = codec::foxglove::kFirstRunChannel;
};

}  // namespace hstsim::http
