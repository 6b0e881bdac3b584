#pragma once
// A real client for the server tests, over real sockets on 127.0.0.1: Beast's HTTP and
// WebSocket clients, with timeouts so that a hanging server fails a test instead of hanging it.

#include <chrono>
#include <map>
#include <memory>
#include <optional>
#include <string>

namespace hstsim::testing_client {

struct Reply {
  int status = 0;  // 0: no answer (connection failed or closed)
  std::string body;
  std::map<std::string, std::string> headers;  // names in lower case
};

/// One request on a fresh connection. `headers` may override Host and Content-Type.
Reply request(int port, const std::string& method, const std::string& target, const std::string& body = "",
              const std::map<std::string, std::string>& headers = {});

/// Sends raw bytes and returns whatever comes back before the server closes or the timeout.
std::string raw_exchange(int port, const std::string& bytes, std::chrono::milliseconds timeout = std::chrono::seconds(3));

class WsClient {
 public:
  /// Connects and upgrades; `status` of the refusal when the server answers HTTP instead.
  /// `receive_buffer` > 0 shrinks the socket's receive buffer before connecting (a small window).
  WsClient(int port, const std::string& target = "/ws", const std::map<std::string, std::string>& headers = {},
           int receive_buffer = 0);
  ~WsClient();
  bool connected() const;
  int refusal_status() const;  // HTTP status when the upgrade was refused
  void send(const std::string& text);
  void send_binary(const std::string& bytes);
  /// The next message, or nullopt after the timeout or when the connection closed.
  std::optional<std::string> recv(std::chrono::milliseconds timeout = std::chrono::seconds(5));
  /// The close code the server sent (0 if none seen).
  int close_code() const;
  /// Whether the message recv() returned last came in a binary frame.
  bool last_binary() const;
  /// The subprotocol the server answered the upgrade with ("" for none).
  std::string subprotocol() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace hstsim::testing_client
