#include "format/call_registry.hpp"

#include <algorithm>
#include <map>
#include <mutex>
#include <stdexcept>

#include "format/calls.hpp"
#include "format/protocol_calls.hpp"

namespace breccia {
namespace {

struct Registry {
  std::mutex m;
  std::map<std::string, CallSpec, std::less<>> calls;
};

// The core's own calls are there from the first use, whatever the order of
// static initialisation in the programs that add theirs.
Registry& registry() {
  static Registry* r = [] {
    auto* reg = new Registry;  // never destroyed: lookups may run during exit
    for (auto* list : {&builtin_calls, &protocol_calls})
      for (CallSpec& s : (*list)()) reg->calls.emplace(s.name, std::move(s));
    return reg;
  }();
  return *r;
}

}  // namespace

const char* arg_type_name(ArgType t) {
  switch (t) {
    case ArgType::u8: return "u8";
    case ArgType::i32: return "i32";
    case ArgType::u32: return "u32";
    case ArgType::i64: return "i64";
    case ArgType::u64: return "u64";
    case ArgType::f64: return "f64";
    case ArgType::f64_array: return "f64[]";
    case ArgType::i32_array: return "i32[]";
    case ArgType::u8_array: return "u8[]";
    case ArgType::blob: return "bytes";
    case ArgType::rest: return "rest";
  }
  return "?";
}

void register_call(CallSpec spec) {
  Registry& r = registry();
  std::lock_guard<std::mutex> lock(r.m);
  const std::string name = spec.name;
  if (!r.calls.emplace(name, std::move(spec)).second)
    throw std::invalid_argument("journalled call \"" + name + "\" registered twice");
}

const CallSpec* find_call(std::string_view name) {
  Registry& r = registry();
  std::lock_guard<std::mutex> lock(r.m);
  const auto it = r.calls.find(name);
  return it == r.calls.end() ? nullptr : &it->second;  // map nodes never move
}

std::vector<std::string> call_names() {
  Registry& r = registry();
  std::lock_guard<std::mutex> lock(r.m);
  std::vector<std::string> out;
  for (const auto& [n, s] : r.calls) out.push_back(n);
  return out;
}

void check_call_args(const CallSpec& spec, std::string_view args) {
  CallArgsReader r(spec.name, args);
  std::vector<double> f;
  std::vector<std::int32_t> i;
  std::vector<std::uint8_t> b;
  for (const ArgSpec& a : spec.args) {
    switch (a.type) {
      case ArgType::u8: r.u8(a.name); break;
      case ArgType::i32: r.i32(a.name); break;
      case ArgType::u32: r.u32(a.name); break;
      case ArgType::i64: r.i64(a.name); break;
      case ArgType::u64: r.u64(a.name); break;
      case ArgType::f64: r.f64(a.name); break;
      case ArgType::f64_array: r.array(f, a.name); break;
      case ArgType::i32_array: r.array(i, a.name); break;
      case ArgType::u8_array: r.array(b, a.name); break;
      case ArgType::blob: r.blob(a.name); break;
      case ArgType::rest: return;
    }
  }
  r.done();
}

void apply_call(World& w, const CallChunk& call) {
  const CallSpec* spec = find_call(call.name);
  if (!spec) {
    std::string known;
    for (const std::string& n : call_names()) known += (known.empty() ? "" : ", ") + n;
    throw std::invalid_argument("unknown call \"" + call.name + "\" at step " + std::to_string(call.step) +
                                " (this library journals: " + known + ")");
  }
  check_call_args(*spec, call.args);
  CallArgsReader r(call.name, call.args);
  spec->apply(w, r, call);
  r.done();
}

}  // namespace breccia
