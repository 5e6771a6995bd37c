// The journal of C API calls: every state-changing call is encoded as its name
// and arguments (little-endian, fixed width) so that a run record can hold it
// and brc_replay can make the same call again (journal.cpp dispatches).
#pragma once
#include <cstdint>
#include <cstring>
#include <memory>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

namespace breccia::capi {

struct Call {
  std::string name;               // the C function, e.g. "brc_world_add_polygon"
  std::vector<std::uint8_t> args; // the encoded arguments

  explicit Call(std::string n) : name(std::move(n)) {}
  template <class T>
  Call& put(T v) {
    static_assert(std::is_trivially_copyable_v<T>);
    append(&v, sizeof v);
    return *this;
  }
  Call& i32(std::int32_t v) { return put(v); }
  Call& i64(std::int64_t v) { return put(v); }
  Call& u64(std::uint64_t v) { return put(v); }
  Call& f64(double v) { return put(v); }
  /// An optional array: a presence flag, the count, then the elements.
  template <class T>
  Call& array(const T* p, std::int64_t n) {
    put<std::uint8_t>(p != nullptr);
    if (!p) return *this;
    put<std::int64_t>(n);
    append(p, static_cast<std::size_t>(n) * sizeof(T));
    return *this;
  }

 private:
  // resize + memcpy rather than insert: g++ 12 warns falsely on the latter.
  void append(const void* p, std::size_t n) {
    if (n == 0) return;
    const std::size_t at = args.size();
    args.resize(at + n);
    std::memcpy(args.data() + at, p, n);
  }
};

/// Reads a Call's arguments back in the order they were put.
class CallReader {
 public:
  explicit CallReader(const Call& c) : c_(c) {}
  template <class T>
  T get() {
    T v;
    take(&v, sizeof v);
    return v;
  }
  std::int32_t i32() { return get<std::int32_t>(); }
  std::int64_t i64() { return get<std::int64_t>(); }
  std::uint64_t u64() { return get<std::uint64_t>(); }
  double f64() { return get<double>(); }
  /// Returns false for an absent array.
  template <class T>
  bool array(std::vector<T>& out) {
    if (!get<std::uint8_t>()) return false;
    const auto n = get<std::int64_t>();
    if (n < 0 || static_cast<std::uint64_t>(n) > (c_.args.size() - pos_) / sizeof(T))
      throw std::runtime_error("journal: call " + c_.name + " has a corrupt array length");
    out.resize(static_cast<std::size_t>(n));
    take(out.data(), out.size() * sizeof(T));
    return true;
  }
  bool done() const { return pos_ == c_.args.size(); }

 private:
  void take(void* dst, std::size_t n) {
    if (c_.args.size() - pos_ < n) throw std::runtime_error("journal: call " + c_.name + " is truncated");
    if (n) std::memcpy(dst, c_.args.data() + pos_, n);
    pos_ += n;
  }
  const Call& c_;
  std::size_t pos_ = 0;
};

/// An open run record (files.cpp). Deleting it closes the file.
struct Recorder;
struct RecorderDeleter {
  void operator()(Recorder* r) const;
};
using RecorderPtr = std::unique_ptr<Recorder, RecorderDeleter>;

}  // namespace breccia::capi
