#include "app/json_file.hpp"

#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "format/file_io.hpp"

namespace breccia {

namespace {

std::string type_of(const OrderedJson& v) {
  if (v.is_number_float()) return "the number " + v.dump();
  if (v.is_number()) return "the integer " + v.dump();
  const std::string t = v.type_name();
  return (t == "array" || t == "object" ? "an " : "a ") + t;
}

std::string shown(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

}  // namespace

OrderedJson read_json_file(const std::string& path, const char* what) {
  std::string text;
  try {
    text = read_text_file(path, kMaxJsonBytes, what);
  } catch (const FileError& e) {
    throw std::runtime_error(std::string("cannot read ") + what + " " + e.what());
  }
  try {
    return OrderedJson::parse(text);
  } catch (const OrderedJson::exception& e) {
    throw std::runtime_error(path + " is not valid JSON (" + e.what() + ")");
  }
}

JsonFields::JsonFields(const OrderedJson& j, std::string where, std::string path)
    : j_(j), where_(std::move(where)), path_(std::move(path)) {
  if (!j_.is_object())
    throw std::runtime_error(where_ + (path_.empty() ? std::string() : ": " + path_.substr(0, path_.size() - 1)) +
                             ": expected a JSON object, got " + type_of(j_));
}

void JsonFields::fail(const char* key, const std::string& why) const {
  throw std::runtime_error(where_ + ": " + path_ + key + ": " + why);
}

const OrderedJson& JsonFields::at(const char* key) const {
  const auto it = j_.find(key);
  if (it == j_.end()) fail(key, "missing");
  return *it;
}

std::string JsonFields::string(const char* key) const {
  const OrderedJson& v = at(key);
  if (!v.is_string()) fail(key, "expected a string, got " + type_of(v));
  return v.get<std::string>();
}

bool JsonFields::boolean(const char* key) const {
  const OrderedJson& v = at(key);
  if (!v.is_boolean()) fail(key, "expected true or false, got " + type_of(v));
  return v.get<bool>();
}

std::int64_t JsonFields::integer(const char* key, std::int64_t lo, std::int64_t hi) const {
  const OrderedJson& v = at(key);
  if (!v.is_number_integer()) fail(key, "expected an integer, got " + type_of(v));
  const bool fits = v.is_number_unsigned()
                        ? v.get<std::uint64_t>() <= static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max())
                        : true;
  const std::int64_t x = fits ? v.get<std::int64_t>() : 0;
  if (!fits || x < lo || x > hi)
    fail(key, v.dump() + " is out of range [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
  return x;
}

std::uint64_t JsonFields::unsigned_integer(const char* key) const {
  const OrderedJson& v = at(key);
  if (!v.is_number_integer()) fail(key, "expected an integer, got " + type_of(v));
  if (!v.is_number_unsigned())
    fail(key, v.dump() + " is out of range [0, " + std::to_string(std::numeric_limits<std::uint64_t>::max()) + "]");
  return v.get<std::uint64_t>();
}

double JsonFields::number(const char* key, double lo, double hi, bool null_is_nan) const {
  const OrderedJson& v = at(key);
  if (null_is_nan && v.is_null()) return std::nan("");
  if (!v.is_number()) fail(key, "expected a number, got " + type_of(v));
  const double x = v.get<double>();
  if (!std::isfinite(x) || x < lo || x > hi)
    fail(key, v.dump() + " is out of range [" + shown(lo) + ", " + shown(hi) + "]");
  return x;
}

double JsonFields::number(const char* key, bool null_is_nan) const {
  return number(key, -std::numeric_limits<double>::max(), std::numeric_limits<double>::max(), null_is_nan);
}

JsonFields JsonFields::sub(const char* key) const { return JsonFields(at(key), where_, path_ + key + "."); }

}  // namespace breccia
