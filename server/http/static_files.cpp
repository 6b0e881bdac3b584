#include "server/http/static_files.hpp"

#include <stdexcept>

#include "server/codec/text_file.hpp"
#include "server/http/api_context.hpp"

namespace hstsim::http {

namespace fs = std::filesystem;

namespace {

HttpResponse not_found() { return error_response(404, "", "not found"); }

}  // namespace

StaticFiles::StaticFiles(const fs::path& root) : root_(fs::canonical(root)) {}

const char* StaticFiles::content_type(const fs::path& p) {
  const std::string ext = p.extension().string();
  if (ext == ".html" || ext == ".htm") return "text/html; charset=utf-8";
  if (ext == ".js" || ext == ".mjs") return "text/javascript; charset=utf-8";
  if (ext == ".css") return "text/css; charset=utf-8";
  if (ext == ".json") return "application/json";
  if (ext == ".svg") return "image/svg+xml";
  if (ext == ".png") return "image/png";
  if (ext == ".ico") return "image/x-icon";
  if (ext == ".woff2") return "font/woff2";
  if (ext == ".txt") return "text/plain; charset=utf-8";
  if (ext == ".map") return "application/json";
  return "application/octet-stream";
}

HttpResponse StaticFiles::serve(const std::string& path, bool head_only) const {
  if (path.empty() || path.front() != '/' || path.find('\0') != std::string::npos ||
      path.find('\\') != std::string::npos)
    return not_found();
  // Refuse any ".." segment outright rather than trying to normalise it.
  std::string rel = path.substr(1);
  for (std::size_t start = 0; start <= rel.size();) {
    const std::size_t slash = rel.find('/', start);
    const std::string seg = rel.substr(start, slash == std::string::npos ? std::string::npos : slash - start);
    if (seg == "..") return not_found();
    if (slash == std::string::npos) break;
    start = slash + 1;
  }
  if (rel.empty() || rel.back() == '/') rel += "index.html";
  std::error_code ec;
  const fs::path resolved = fs::weakly_canonical(root_ / rel, ec);
  if (ec) return not_found();
  // Containment against the canonical root, after symlinks are resolved.
  const std::string root_s = root_.string(), res_s = resolved.string();
  if (res_s.size() <= root_s.size() || res_s.compare(0, root_s.size(), root_s) != 0 || res_s[root_s.size()] != '/')
    return not_found();
  if (!fs::is_regular_file(resolved, ec)) return not_found();
  HttpResponse r;
  r.content_type = content_type(resolved);
  if (!head_only) {
    try {
      r.body = codec::read_text_file(resolved.string());
    } catch (const std::runtime_error&) {
      return not_found();  // gone or unreadable since it was found: as if never there
    }
  }
  r.headers.emplace_back("Cache-Control", "no-cache");
  r.headers.emplace_back("X-Content-Type-Options", "nosniff");
  return r;
}

}  // namespace hstsim::http
