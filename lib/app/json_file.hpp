// JSON files breccia reads back (plans, test specs, summaries, trackers,
// calibration caches): read bounded, from regular files only
// (format/file_io.hpp), and each field read strictly. A missing key, a value
// of another type, a number that is not an integer where one is due (-5 for
// an unsigned field, 1e308, 7.5) or out of its range is refused, naming the
// file and the field: never converted, wrapped or clamped.
#pragma once
#include <cstdint>
#include <string>

#include <nlohmann/json.hpp>

namespace breccia {

using OrderedJson = nlohmann::ordered_json;

/// The JSON document at `path`: a regular file of at most kMaxJsonBytes.
/// std::runtime_error naming the file (and `what` it should be: "plan",
/// "test spec") when it cannot be read or is not JSON.
OrderedJson read_json_file(const std::string& path, const char* what);

/// The fields of one JSON object, read strictly; messages start with
/// `where` ("plan.json", "plan.json: tests[2]").
class JsonFields {
 public:
  /// Refuses a `j` that is not an object. `path`: the keys above it ("scenario.").
  JsonFields(const OrderedJson& j, std::string where, std::string path = {});
  const OrderedJson& at(const char* key) const;
  bool has(const char* key) const { return j_.contains(key); }
  std::string string(const char* key) const;
  bool boolean(const char* key) const;
  /// An integer in [lo, hi]: a JSON number without fraction or exponent.
  std::int64_t integer(const char* key, std::int64_t lo, std::int64_t hi) const;
  std::uint64_t unsigned_integer(const char* key) const;
  /// A finite number in [lo, hi]; `null_is_nan`: null (how NaN is written) reads as NaN.
  double number(const char* key, double lo, double hi, bool null_is_nan = false) const;
  double number(const char* key, bool null_is_nan = false) const;
  JsonFields sub(const char* key) const;
  const std::string& where() const { return where_; }
  [[noreturn]] void fail(const char* key, const std::string& why) const;

 private:
  const OrderedJson& j_;
  std::string where_, path_;
};

}  // namespace breccia
