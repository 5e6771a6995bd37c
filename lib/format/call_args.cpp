#include "format/call_args.hpp"

namespace breccia {

template <class T, class Put>
CallArgs& CallArgs::put_array(const T* p, std::int64_t n, Put put) {
  w_.u8(p != nullptr ? 1 : 0);
  if (!p) return *this;
  w_.i64(n);
  for (std::int64_t k = 0; k < n; ++k) put(p[k]);
  return *this;
}

CallArgs& CallArgs::array(const double* p, std::int64_t n) {
  return put_array(p, n, [&](double v) { w_.f64(v); });
}
CallArgs& CallArgs::array(const std::int32_t* p, std::int64_t n) {
  return put_array(p, n, [&](std::int32_t v) { w_.i32(v); });
}
CallArgs& CallArgs::array(const std::uint8_t* p, std::int64_t n) {
  w_.u8(p != nullptr ? 1 : 0);
  if (!p) return *this;
  w_.i64(n);
  w_.raw(p, static_cast<std::size_t>(n));
  return *this;
}

CallArgs& CallArgs::blob(std::string_view bytes) {
  w_.u64(bytes.size());
  w_.raw(bytes);
  return *this;
}

// args_ holds a copy, so the reader never outlives the bytes it reads.
CallArgsReader::CallArgsReader(std::string_view call, std::string_view args)
    : call_(call), args_(args), r_({reinterpret_cast<const std::uint8_t*>(args_.data()), args_.size()}) {}

template <class F>
auto CallArgsReader::guard(F&& f) -> decltype(f()) {
  try {
    return f();
  } catch (const FileError& e) {
    throw FileError("call \"" + call_ + "\": " + e.detail());
  }
}

std::uint8_t CallArgsReader::u8(const char* what) { return guard([&] { return r_.u8(what); }); }
std::int32_t CallArgsReader::i32(const char* what) { return guard([&] { return r_.i32(what); }); }
std::uint32_t CallArgsReader::u32(const char* what) { return guard([&] { return r_.u32(what); }); }
std::int64_t CallArgsReader::i64(const char* what) { return guard([&] { return r_.i64(what); }); }
std::uint64_t CallArgsReader::u64(const char* what) { return guard([&] { return r_.u64(what); }); }
double CallArgsReader::f64(const char* what) { return guard([&] { return r_.f64(what); }); }

template <class T, class Get>
bool CallArgsReader::get_array(std::vector<T>& out, std::size_t width, const char* what, Get get) {
  out.clear();
  if (!u8(what)) return false;
  const std::int64_t n = i64(what);
  if (n < 0 || static_cast<std::uint64_t>(n) > r_.remaining() / width)
    throw FileError("call \"" + call_ + "\": " + what + ": array length " + std::to_string(n) + " exceeds the " +
                    std::to_string(r_.remaining()) + " bytes left");
  out.resize(static_cast<std::size_t>(n));
  for (auto& v : out) v = get();
  return true;
}

bool CallArgsReader::array(std::vector<double>& out, const char* what) {
  return get_array(out, 8, what, [&] { return f64(what); });
}
bool CallArgsReader::array(std::vector<std::int32_t>& out, const char* what) {
  return get_array(out, 4, what, [&] { return i32(what); });
}
bool CallArgsReader::array(std::vector<std::uint8_t>& out, const char* what) {
  return get_array(out, 1, what, [&] { return u8(what); });
}

std::string CallArgsReader::blob(const char* what) {
  const std::uint64_t n = u64(what);
  return guard([&] { return r_.string(n, what); });
}

std::string CallArgsReader::rest() {
  return guard([&] { return r_.string(r_.remaining(), "the rest"); });
}

void CallArgsReader::done() const {
  if (r_.remaining() != 0)
    throw FileError("call \"" + call_ + "\": " + std::to_string(r_.remaining()) +
                    " unexpected bytes after its arguments");
}

}  // namespace breccia
