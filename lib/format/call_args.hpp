// The one codec of journalled call arguments: fixed-width little-endian values
// written byte by byte (format/file_io.hpp's ByteWriter and ByteReader), so a
// record reads the same on any host. An array is a presence byte (0: NULL),
// an i64 count, then its elements; a blob is a u64 length and its bytes.
// Every call of the journal (format/call_registry.hpp) is encoded with it: the
// CLI's, the protocol's and the C API's.
#pragma once
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "format/file_io.hpp"

namespace breccia {

class CallArgs {
 public:
  CallArgs& u8(std::uint8_t v) { w_.u8(v); return *this; }
  CallArgs& i32(std::int32_t v) { w_.i32(v); return *this; }
  CallArgs& u32(std::uint32_t v) { w_.u32(v); return *this; }
  CallArgs& i64(std::int64_t v) { w_.i64(v); return *this; }
  CallArgs& u64(std::uint64_t v) { w_.u64(v); return *this; }
  CallArgs& f64(double v) { w_.f64(v); return *this; }
  /// An optional array (p == nullptr: absent) of n elements.
  CallArgs& array(const double* p, std::int64_t n);
  CallArgs& array(const std::int32_t* p, std::int64_t n);
  CallArgs& array(const std::uint8_t* p, std::int64_t n);
  CallArgs& blob(std::string_view bytes);
  std::string str() const { return std::string(w_.bytes.begin(), w_.bytes.end()); }

 private:
  template <class T, class Put>
  CallArgs& put_array(const T* p, std::int64_t n, Put put);
  ByteWriter w_;
};

/// Reads a call's arguments in the order they were written; a short read, a
/// corrupt array length or (done()) bytes left over throw FileError naming
/// the call and the argument.
class CallArgsReader {
 public:
  CallArgsReader(std::string_view call, std::string_view args);
  std::uint8_t u8(const char* what);
  std::int32_t i32(const char* what);
  std::uint32_t u32(const char* what);
  std::int64_t i64(const char* what);
  std::uint64_t u64(const char* what);
  double f64(const char* what);
  /// False for an absent array (out is cleared).
  bool array(std::vector<double>& out, const char* what);
  bool array(std::vector<std::int32_t>& out, const char* what);
  bool array(std::vector<std::uint8_t>& out, const char* what);
  std::string blob(const char* what);
  /// Every byte not read yet.
  std::string rest();
  std::size_t remaining() const { return r_.remaining(); }
  /// Throws unless every byte was read.
  void done() const;

 private:
  template <class T, class Get>
  bool get_array(std::vector<T>& out, std::size_t width, const char* what, Get get);
  template <class F>
  auto guard(F&& f) -> decltype(f());
  std::string call_;
  std::string args_;
  ByteReader r_;
};

}  // namespace breccia
