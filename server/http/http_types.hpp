#pragma once
// Requests and responses as the API sees them: plain data, so that routing, validation and the
// handlers compile (and are tested and fuzzed) without Beast. The sessions convert.

#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace hstsim::http {

struct HttpRequest {
  std::string method;  // "GET", "POST", ...
  std::string target;  // as received: path and query, percent-encoded
  std::string path;    // percent-decoded path, no query
  std::map<std::string, std::string> query;    // decoded; a repeated key keeps its last value
  /// In the order received, names in lower case. A flat list: a request carries a handful, and
  /// each would be an allocation of its own in a map.
  std::vector<std::pair<std::string, std::string>> headers;
  std::string body;

  /// `name` in any case; stored in lower case.
  void add_header(std::string_view name, std::string_view value);
  /// The value of the last header of that name (a repeated header keeps its last value), or "".
  std::string header(std::string_view lower_name) const {
    for (auto it = headers.rbegin(); it != headers.rend(); ++it)
      if (it->first == lower_name) return it->second;
    return {};
  }
};

/// An answer as the connection writes it whole (status line, headers, body), kept beside a shared
/// body so that it is framed once, by the first connection that writes it, and then written as
/// it is by every other. What framing means is the session's (Beast's); this only keeps it. Any
/// thread.
class FramedAnswer {
 public:
  template <class Frame>
  std::shared_ptr<const std::string> get(Frame&& frame) {
    std::lock_guard lk(mu_);
    if (!bytes_) bytes_ = std::make_shared<const std::string>(frame());
    return bytes_;
  }

 private:
  std::mutex mu_;
  std::shared_ptr<const std::string> bytes_;  // guarded by mu_
};

struct HttpResponse {
  int status = 200;
  /// Always a literal (or other text of static storage): held as a view, so that no answer
  /// copies it (the common "application/json" is one byte over std::string's inline buffer, so
  /// each copy would be an allocation).
  std::string_view content_type = "application/json";
  std::string body;
  std::vector<std::pair<std::string, std::string>> headers;  // extra headers
  /// When set, the body instead of `body`: one immutable serialization shared by every request
  /// that answers it (GET /api/state between two publications), written without a copy.
  std::shared_ptr<const std::string> shared_body = nullptr;
  /// With shared_body: where the whole answer of that body is kept once framed (the common case
  /// of a keep-alive HTTP/1.1 GET with no extra headers), shared like the body.
  std::shared_ptr<FramedAnswer> framed = nullptr;

  std::string_view body_view() const { return shared_body ? std::string_view(*shared_body) : std::string_view(body); }
};

/// Delivers the response; may be called from any thread (the session re-posts to its strand).
using Respond = std::function<void(HttpResponse)>;

/// Splits a request target into the decoded path and query. Returns false for a malformed
/// target: bad percent-encoding, a NUL byte, or no leading '/'.
bool parse_target(std::string_view target, std::string& path, std::map<std::string, std::string>& query);

/// Percent-decoding ('+' as space only when `plus_is_space`); false on a malformed escape.
bool percent_decode(std::string_view in, std::string& out, bool plus_is_space);

}  // namespace hstsim::http
