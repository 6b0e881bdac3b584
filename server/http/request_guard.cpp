#include "server/http/request_guard.hpp"

#include <algorithm>
#include <cctype>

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

/// Compares in constant time for equal lengths, so the token does not leak through timing.
bool same_secret(const std::string& a, const std::string& b) {
  if (a.size() != b.size()) return false;
  unsigned char diff = 0;
  for (std::size_t i = 0; i < a.size(); ++i) diff |= static_cast<unsigned char>(a[i] ^ b[i]);
  return diff == 0;
}

}  // namespace

bool RequestGuard::host_allowed(const std::string& host_header) const {
  const std::string h = lower(host_header);
  if (h.empty() || h.size() > 255) return false;
  // Split "name:port" (IPv6 literals are bracketed).
  std::string name = h, port;
  const std::size_t colon = h.rfind(':');
  if (colon != std::string::npos && h.find(']', colon) == std::string::npos) {
    name = h.substr(0, colon);
    port = h.substr(colon + 1);
  }
  if (port != std::to_string(opt_.port)) return false;
  if (name == "localhost" || name == "127.0.0.1" || name == "[::1]") return true;
  if (name == lower(opt_.bind)) return true;
  for (const std::string& a : opt_.allow_hosts)
    if (name == lower(a)) return true;
  const bool wildcard = opt_.bind == "0.0.0.0" || opt_.bind == "::";
  return wildcard && is_ip_literal(name);
}

bool RequestGuard::origin_allowed(const std::string& origin, const std::string& host) const {
  if (origin.empty()) return true;
  const std::string o = lower(origin);
  if (o == "http://" + lower(host)) return true;
  for (const std::string& a : opt_.allow_origins)
    if (o == lower(a)) return true;
  return false;
}

bool RequestGuard::token_ok(const HttpRequest& req, bool allow_query) const {
  if (opt_.token.empty()) return true;
  const std::string auth = req.header("authorization");
  const std::string prefix = "Bearer ";
  if (auth.size() > prefix.size() && auth.compare(0, prefix.size(), prefix) == 0 &&
      same_secret(auth.substr(prefix.size()), opt_.token))
    return true;
  if (allow_query) {
    auto it = req.query.find("token");
    if (it != req.query.end() && same_secret(it->second, opt_.token)) return true;
  }
  return false;
}

}  // namespace hstsim::http
