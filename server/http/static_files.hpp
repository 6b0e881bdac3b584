#pragma once
// The dashboard's static files, served only from inside the web root. The order matters and is
// where Beast's own example goes wrong: decode first (done by parse_target), then refuse ".."
// segments, backslashes and NUL, then resolve and check containment against the canonical root,
// so that neither an encoded "%2e%2e" nor a symlink leads outside it. A 404 never echoes the
// request target.

#include <filesystem>
#include <string>

#include "server/http/http_types.hpp"

namespace hstsim::http {

class StaticFiles {
 public:
  /// `root` must exist; it is canonicalised once.
  explicit StaticFiles(const std::filesystem::path& root);

  /// The file for a decoded request path ("/" -> index.html), or 404 / 403.
  HttpResponse serve(const std::string& decoded_path, bool head_only) const;
  const std::filesystem::path& root() const { return root_; }

  /// Content type for a file name's extension.
  static const char* content_type(const std::filesystem::path& p);

 private:
  std::filesystem::path root_;
};

}  // namespace hstsim::http
