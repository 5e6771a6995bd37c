// The journal of C API calls: every state-changing call is encoded as its name
// and arguments (format/call_args.hpp: little-endian, fixed width) so that a run
// record can hold it; journal.cpp registers each one in the registry of
// journalled calls (format/call_registry.hpp), through which both replays make the
// same call again.
#pragma once
#include <cstdint>
#include <memory>
#include <string>

#include "format/call_args.hpp"

namespace breccia::capi {

struct Call {
  std::string name;  // the C function, e.g. "brc_world_add_polygon"
  CallArgs args;     // the encoded arguments (format/call_args.hpp: little-endian)

  explicit Call(std::string n) : name(std::move(n)) {}
  Call& u8(std::uint8_t v) { args.u8(v); return *this; }
  Call& i32(std::int32_t v) { args.i32(v); return *this; }
  Call& i64(std::int64_t v) { args.i64(v); return *this; }
  Call& u64(std::uint64_t v) { args.u64(v); return *this; }
  Call& f64(double v) { args.f64(v); return *this; }
  /// An optional array: a presence flag, the count, then the elements.
  template <class T>
  Call& array(const T* p, std::int64_t n) { args.array(p, n); return *this; }
};

/// An open run record (opened by record_api.cpp). Deleting it closes the file.
struct Recorder;
struct RecorderDeleter {
  void operator()(Recorder* r) const;
};
using RecorderPtr = std::unique_ptr<Recorder, RecorderDeleter>;

}  // namespace breccia::capi
