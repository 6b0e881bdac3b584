#include "server/codec/json_reader.hpp"

#include <cmath>

namespace hstsim::codec {

using nlohmann::json;

void report(ErrorList* errors, std::string path, std::string message) {
  if (!errors) throw Refusal(std::move(path), message);
  errors->push_back({ErrorKind::invalid, std::move(path), std::move(message)});
}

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
  if (!j.is_number()) throw Refusal(path, std::string("expected a number, got ") + type_name(j));
  return j.get<double>();
}

std::optional<std::uint64_t> whole_count(const json& j) {
  if (j.is_number_unsigned()) return j.get<std::uint64_t>();
  if (j.is_number_integer()) {
    if (j.get<std::int64_t>() >= 0) return j.get<std::uint64_t>();
    return std::nullopt;
  }
  if (j.is_number_float()) {
    const double d = j.get<double>();
    if (d >= 0 && d == std::floor(d) && d < 18446744073709551616.0) return static_cast<std::uint64_t>(d);
  }
  return std::nullopt;
}

namespace {
const json& empty_object() {
  static const json empty = json::object();
  return empty;
}
}  // namespace

ObjectReader::ObjectReader(const json& j, std::string path, ErrorList* errors)
    : j_(j.is_object() ? j : empty_object()), path_(std::move(path)), errors_(errors) {
  if (!j.is_object()) report(errors_, path_, std::string("expected an object, got ") + type_name(j));
}

bool ObjectReader::has(const char* key) const { return j_.contains(key); }

const json* ObjectReader::get(const char* key) {
  read_.insert(key);
  auto it = j_.find(key);
  if (it == j_.end()) return nullptr;
  return &*it;
}

std::optional<double> ObjectReader::typed_number(const json& v, const char* key) {
  if (v.is_number()) return v.get<double>();
  fail(key, std::string("expected a number, got ") + type_name(v));
  return std::nullopt;
}

double ObjectReader::number(const char* key, double fallback) {
  const json* v = get(key);
  if (!v) return fallback;
  return typed_number(*v, key).value_or(fallback);
}

double ObjectReader::required_number(const char* key) {
  const json* v = get(key);
  if (!v) {
    fail(key, "is required");
    return 0.0;
  }
  return typed_number(*v, key).value_or(0.0);
}

std::optional<double> ObjectReader::optional_number(const char* key) {
  const json* v = get(key);
  if (!v || v->is_null()) return std::nullopt;
  return typed_number(*v, key);
}

double ObjectReader::number_or_inf(const char* key, double fallback) {
  const json* v = get(key);
  if (!v) return fallback;
  if (v->is_null()) return INFINITY;
  return typed_number(*v, key).value_or(fallback);
}

int ObjectReader::integer(const char* key, int fallback) {
  return optional_integer(key).value_or(fallback);
}

std::optional<int> ObjectReader::optional_integer(const char* key) {
  const json* v = get(key);
  if (!v || v->is_null()) return std::nullopt;
  const std::optional<double> d = typed_number(*v, key);
  if (!d) return std::nullopt;
  if (!(std::floor(*d) == *d) || std::abs(*d) > 1e9) {
    fail(key, "expected an integer");
    return std::nullopt;
  }
  return static_cast<int>(*d);
}

int ObjectReader::required_integer(const char* key) {
  if (!has(key)) {
    get(key);
    fail(key, "is required");
    return 0;
  }
  return integer(key, 0);
}

bool ObjectReader::boolean(const char* key, bool fallback) {
  const json* v = get(key);
  if (!v) return fallback;
  if (!v->is_boolean()) {
    fail(key, std::string("expected true or false, got ") + type_name(*v));
    return fallback;
  }
  return v->get<bool>();
}

std::string ObjectReader::string(const char* key, const std::string& fallback) {
  const json* v = get(key);
  if (!v) return fallback;
  if (!v->is_string()) {
    fail(key, std::string("expected a string, got ") + type_name(*v));
    return fallback;
  }
  return v->get<std::string>();
}

std::string ObjectReader::required_string(const char* key) {
  if (!has(key)) {
    get(key);
    fail(key, "is required");
    return "";
  }
  return string(key, "");
}

ObjectReader ObjectReader::object(const char* key) {
  const json* v = get(key);
  return ObjectReader(v ? *v : empty_object(), path(key), errors_);
}

std::vector<std::string> ObjectReader::keys() const {
  std::vector<std::string> out;
  if (j_.is_object())
    for (auto it = j_.begin(); it != j_.end(); ++it) out.push_back(it.key());
  return out;
}

void ObjectReader::finish() const {
  for (auto it = j_.begin(); it != j_.end(); ++it)
    if (!read_.count(it.key())) report(errors_, join_path(path_, it.key()), "unknown field");
}

}  // namespace hstsim::codec
