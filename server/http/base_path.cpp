#include "server/http/base_path.hpp"

#include <algorithm>
#include <cctype>
#include <stdexcept>

#include "server/http/api_context.hpp"

namespace hstsim::http {

namespace {

/// Characters that need no percent-encoding in a path segment (RFC 3986 unreserved): the prefix
/// then means the same before and after the path is decoded.
bool unreserved(char c) {
  return std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '.' || c == '_' || c == '~';
}

}  // namespace

BasePath::BasePath(std::string_view text) {
  std::string p(text);
  if (p.empty() || p == "/") return;
  const auto bad = [&](const std::string& why) {
    return std::invalid_argument("--base-path: \"" + std::string(text) + "\" " + why);
  };
  if (p.size() > 200) throw bad("is longer than 200 characters");
  if (p.front() != '/') throw bad("must start with / (for example /hstsim/)");
  if (p.back() != '/') p += '/';
  for (std::size_t start = 1; start < p.size();) {
    const std::size_t slash = p.find('/', start);
    const std::string seg = p.substr(start, slash - start);
    if (seg.empty()) throw bad("has an empty segment (//)");
    if (seg == "." || seg == "..") throw bad("has a . or .. segment");
    if (!std::all_of(seg.begin(), seg.end(), unreserved))
      throw bad("may hold only letters, digits and . _ ~ - between its slashes");
    start = slash + 1;
  }
  prefix_ = p;
}

std::optional<std::string> BasePath::strip(const std::string& path) const {
  if (is_root()) return path;
  if (path.compare(0, prefix_.size(), prefix_) != 0) return std::nullopt;
  return path.substr(prefix_.size() - 1);  // keeps the slash the inner path starts with
}

std::string BasePath::redirect_for(const std::string& path) const {
  if (is_root()) return {};
  if (path == "/" || path == prefix_.substr(0, prefix_.size() - 1)) return prefix_;
  return {};
}

std::optional<HttpResponse> BasePath::enter(HttpRequest& req) const {
  if (std::optional<std::string> inner = strip(req.path)) {
    req.path = std::move(*inner);
    return std::nullopt;
  }
  if (const std::string to = redirect_for(req.path); !to.empty()) {
    const std::size_t q = req.target.find('?');
    HttpResponse r = error_response(307, "", "this server is at " + to);
    r.headers.emplace_back("Location", to + (q == std::string::npos ? "" : req.target.substr(q)));
    return r;
  }
  return error_response(404, "", "not found: this server is mounted at " + prefix_);
}

}  // namespace hstsim::http
