#include "server/codec/subprotocols.hpp"

#include <vector>

namespace hstsim::codec {

namespace {

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return s;
}

}  // namespace

std::string pick_subprotocol(std::string_view offered, std::span<const std::string_view> ours) {
  std::vector<std::string_view> names;
  while (!offered.empty()) {
    const std::size_t comma = offered.find(',');
    names.push_back(trim(offered.substr(0, comma)));
    offered = comma == std::string_view::npos ? std::string_view() : offered.substr(comma + 1);
  }
  for (std::string_view mine : ours)
    for (std::string_view theirs : names)
      if (theirs == mine) return std::string(mine);
  return {};
}

}  // namespace hstsim::codec
