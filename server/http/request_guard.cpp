#include "server/http/request_guard.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <stdexcept>

namespace hstsim::http {

namespace {

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

bool is_ip_literal(const std::string& h) {
  if (h.size() > 2 && h.front() == '[' && h.back() == ']') return true;  // IPv6
  return !h.empty() && std::all_of(h.begin(), h.end(), [](char c) { return std::isdigit(static_cast<unsigned char>(c)) || c == '.'; });
}

/// An authority as a Host header or an Origin carries it: a host name (or a bracketed IPv6
/// literal) and an optional port. Lower case.
struct Authority {
  std::string name;
  std::string port;  // digits, or empty when the header gave none
};

/// Splits "name[:port]" and checks both parts; false for anything that is not a host name
/// (a scheme, a path, user info, spaces, an empty or out-of-range port).
bool parse_authority(const std::string& text, Authority& out) {
  const std::string s = lower(text);
  if (s.empty() || s.size() > 255) return false;
  std::string name = s, port;
  if (s.front() == '[') {
    const std::size_t close = s.find(']');
    if (close == std::string::npos) return false;
    name = s.substr(0, close + 1);
    const std::string rest = s.substr(close + 1);
    if (!rest.empty()) {
      if (rest.front() != ':') return false;
      port = rest.substr(1);
      if (port.empty()) return false;
    }
    if (name.size() < 3 || !std::all_of(name.begin() + 1, name.end() - 1, [](char c) {
          return std::isxdigit(static_cast<unsigned char>(c)) || c == ':' || c == '.';
        }))
      return false;
  } else {
    const std::size_t colon = s.find(':');
    if (colon != std::string::npos) {
      name = s.substr(0, colon);
      port = s.substr(colon + 1);
      if (port.empty()) return false;
    }
    if (name.empty() || !std::all_of(name.begin(), name.end(), [](char c) {
          return std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '.' || c == '_';
        }))
      return false;
  }
  if (!port.empty()) {
    if (port.size() > 5 || !std::all_of(port.begin(), port.end(), [](char c) { return std::isdigit(static_cast<unsigned char>(c)); }))
      return false;
    const int p = std::stoi(port);
    if (p < 1 || p > 65535) return false;
    port = std::to_string(p);  // "0080" and "80" are the same port
  }
  out = {name, port};
  return true;
}

/// "name:port" with the scheme's default port filled in, for comparing an Origin with a Host.
std::string with_port(const Authority& a, const std::string& scheme) {
  return a.name + ":" + (a.port.empty() ? (scheme == "https" ? "443" : "80") : a.port);
}

/// Compares in constant time for equal lengths, so the token does not leak through timing.
bool same_secret(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  unsigned char diff = 0;
  for (std::size_t i = 0; i < a.size(); ++i) diff |= static_cast<unsigned char>(a[i] ^ b[i]);
  return diff == 0;
}

}  // namespace

RequestGuard::RequestGuard(GuardOptions options) : opt_(std::move(options)) {
  for (const std::string& h : opt_.allow_hosts) {
    Authority a;
    if (!parse_authority(h, a))
      throw std::invalid_argument("--allow-host: \"" + h +
                                  "\" is not a host name (give a name such as lab.example, or name:port)");
    allowed_.push_back({a.name, a.port});
  }
}

bool RequestGuard::host_allowed(const std::string& host_header) const {
  Authority a;
  if (!parse_authority(host_header, a)) return false;
  const std::string& name = a.name;
  if (name == "localhost" || name == "127.0.0.1" || name == "[::1]") return true;
  if (name == lower(opt_.bind)) return true;
  for (const AllowedHost& h : allowed_)
    if (name == h.name && (h.port.empty() || h.port == a.port)) return true;
  const bool wildcard = opt_.bind == "0.0.0.0" || opt_.bind == "::";
  return wildcard && is_ip_literal(name);
}

bool RequestGuard::origin_allowed(const HttpRequest& req) const {
  const std::string origin = lower(req.header("origin"));
  if (origin.empty()) return true;
  for (const std::string& a : opt_.allow_origins)
    if (origin == lower(a)) return true;
  // The server's own pages: http or https (a TLS proxy in front) and the authority the browser
  // used, which is the Host header, or, behind a proxy that rewrites Host, X-Forwarded-Host.
  // A browser cannot set X-Forwarded-Host on a cross-site request without a preflight, and
  // not at all on a WebSocket handshake.
  const std::size_t sep = origin.find("://");
  if (sep == std::string::npos) return false;
  const std::string scheme = origin.substr(0, sep);
  Authority from;
  if ((scheme != "http" && scheme != "https") || !parse_authority(origin.substr(sep + 3), from)) return false;
  std::string forwarded = req.header("x-forwarded-host");
  forwarded = forwarded.substr(0, forwarded.find(','));  // the first proxy's: what the browser sent
  while (!forwarded.empty() && forwarded.back() == ' ') forwarded.pop_back();
  while (!forwarded.empty() && forwarded.front() == ' ') forwarded.erase(0, 1);
  for (const std::string& own : {req.header("host"), forwarded}) {
    Authority to;
    if (parse_authority(own, to) && with_port(to, scheme) == with_port(from, scheme)) return true;
  }
  return false;
}

namespace {

/// The tokens a request offers: its bearer token, and ?token= when `allow_query` (empty: none).
std::array<std::string, 2> offered_tokens(const HttpRequest& req, bool allow_query) {
  std::array<std::string, 2> out;
  const std::string auth = req.header("authorization");
  const std::string prefix = "Bearer ";
  if (auth.size() > prefix.size() && auth.compare(0, prefix.size(), prefix) == 0) out[0] = auth.substr(prefix.size());
  if (allow_query)
    if (auto it = req.query.find("token"); it != req.query.end()) out[1] = it->second;
  return out;
}

}  // namespace

bool RequestGuard::token_ok(const HttpRequest& req, bool allow_query) const {
  if (opt_.token.empty()) return true;
  for (const std::string& t : offered_tokens(req, allow_query))
    if (!t.empty() && same_secret(t, opt_.token)) return true;
  return false;
}

RequestGuard::Steer RequestGuard::steer(const HttpRequest& req, bool allow_query, std::string_view session_token) const {
  bool offered = false;
  for (const std::string& t : offered_tokens(req, allow_query)) {
    if (t.empty()) continue;
    offered = true;
    if (same_secret(t, session_token) || (!opt_.token.empty() && same_secret(t, opt_.token))) return Steer::allowed;
  }
  return offered ? Steer::wrong : Steer::missing;
}

}  // namespace hstsim::http
