#include "server/codec/json_reader.hpp"

#include <cmath>

namespace hstsim::codec {

using nlohmann::json;

CodecError::CodecError(std::string path, const std::string& message)
    : std::runtime_error(message), errors_{{ErrorKind::invalid, std::move(path), message}} {}

CodecError::CodecError(std::vector<Error> errors)
    : std::runtime_error(errors.at(0).message), errors_(std::move(errors)) {}

const char* type_name(const json& j) {
  switch (j.type()) {
    case json::value_t::null: return "null";
    case json::value_t::boolean: return "a boolean";
    case json::value_t::number_integer:
    case json::value_t::number_unsigned:
    case json::value_t::number_float: return "a number";
    case json::value_t::string: return "a string";
    case json::value_t::array: return "an array";
    case json::value_t::object: return "an object";
    default: return "an unsupported value";
  }
}

double as_number(const json& j, const std::string& path) {
  if (!j.is_number()) throw CodecError(path, std::string("expected a number, got ") + type_name(j));
  return j.get<double>();
}

ObjectReader::ObjectReader(const json& j, std::string path) : j_(j), path_(std::move(path)) {
  if (!j_.is_object())
    throw CodecError(path_.empty() ? "" : path_, std::string("expected an object, got ") + type_name(j_));
}

bool ObjectReader::has(const char* key) const { return j_.contains(key); }

const json* ObjectReader::get(const char* key) {
  read_.insert(key);
  auto it = j_.find(key);
  if (it == j_.end()) return nullptr;
  return &*it;
}

double ObjectReader::number(const char* key, double fallback) {
  const json* v = get(key);
  if (!v) return fallback;
  return as_number(*v, path(key));
}

double ObjectReader::required_number(const char* key) {
  const json* v = get(key);
  if (!v) throw CodecError(path(key), "is required");
  return as_number(*v, path(key));
}

std::optional<double> ObjectReader::optional_number(const char* key) {
  const json* v = get(key);
  if (!v || v->is_null()) return std::nullopt;
  return as_number(*v, path(key));
}

double ObjectReader::number_or_inf(const char* key, double fallback) {
  const json* v = get(key);
  if (!v) return fallback;
  if (v->is_null()) return INFINITY;
  return as_number(*v, path(key));
}

int ObjectReader::integer(const char* key, int fallback) {
  const json* v = get(key);
  if (!v) return fallback;
  const double d = as_number(*v, path(key));
  if (!(std::floor(d) == d) || std::abs(d) > 1e9) throw CodecError(path(key), "expected an integer");
  return static_cast<int>(d);
}

int ObjectReader::required_integer(const char* key) {
  if (!has(key)) {
    get(key);
    throw CodecError(path(key), "is required");
  }
  return integer(key, 0);
}

bool ObjectReader::boolean(const char* key, bool fallback) {
  const json* v = get(key);
  if (!v) return fallback;
  if (!v->is_boolean()) throw CodecError(path(key), std::string("expected true or false, got ") + type_name(*v));
  return v->get<bool>();
}

std::string ObjectReader::string(const char* key, const std::string& fallback) {
  const json* v = get(key);
  if (!v) return fallback;
  if (!v->is_string()) throw CodecError(path(key), std::string("expected a string, got ") + type_name(*v));
  return v->get<std::string>();
}

std::string ObjectReader::required_string(const char* key) {
  if (!has(key)) {
    get(key);
    throw CodecError(path(key), "is required");
  }
  return string(key, "");
}

void ObjectReader::finish() const {
  for (auto it = j_.begin(); it != j_.end(); ++it)
    if (!read_.count(it.key())) throw CodecError(join_path(path_, it.key()), "unknown field");
}

}  // namespace hstsim::codec
