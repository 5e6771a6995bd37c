#include "format/diff.hpp"

#include <cmath>
#include <cstdio>
#include <cstring>

namespace breccia {

namespace {

double value_at(const ArrayView& v, std::size_t k) {
  const auto* p = static_cast<const unsigned char*>(v.data) + k * v.elem_size();
  switch (v.type) {
    case ElemType::f64: { double x; std::memcpy(&x, p, 8); return x; }
    case ElemType::i32: { std::int32_t x; std::memcpy(&x, p, 4); return static_cast<double>(x); }
    case ElemType::u8: return static_cast<double>(*p);
    case ElemType::u64: { std::uint64_t x; std::memcpy(&x, p, 8); return static_cast<double>(x); }
    case ElemType::i64: { std::int64_t x; std::memcpy(&x, p, 8); return static_cast<double>(x); }
  }
  return 0.0;
}

bool same_bits(const ArrayView& a, const ArrayView& b, std::size_t k) {
  const std::size_t es = a.elem_size();
  return std::memcmp(static_cast<const unsigned char*>(a.data) + k * es,
                     static_cast<const unsigned char*>(b.data) + k * es, es) == 0;
}

ArrayDiff compare(const ArrayView& a, const ArrayView& b) {
  ArrayDiff d;
  d.name = std::string(a.name);
  d.type = a.type;
  d.count_a = a.count;
  d.count_b = b.count;
  const std::size_t n = a.count < b.count ? a.count : b.count;
  for (std::size_t k = 0; k < n; ++k) {
    if (same_bits(a, b, k)) continue;
    const double x = value_at(a, k), y = value_at(b, k);
    if (d.mismatches++ == 0) {
      d.first_index = static_cast<std::int64_t>(k);
      d.first_a = x;
      d.first_b = y;
    }
    const double ad = std::fabs(x - y);
    if (std::isfinite(ad)) {
      if (ad > d.max_abs) d.max_abs = ad;
      const double s = std::fmax(std::fabs(x), std::fabs(y));
      if (s > 0.0 && ad / s > d.max_rel) d.max_rel = ad / s;
    }
  }
  if (a.count != b.count) {
    d.mismatches += a.count > b.count ? a.count - b.count : b.count - a.count;
    if (d.first_index < 0) {
      d.first_index = static_cast<std::int64_t>(n);
      d.first_a = n < a.count ? value_at(a, n) : 0.0;
      d.first_b = n < b.count ? value_at(b, n) : 0.0;
    }
  }
  return d;
}

}  // namespace

bool WorldDiff::identical() const {
  for (const auto& a : arrays)
    if (!a.identical()) return false;
  return true;
}

const ArrayDiff* WorldDiff::first_difference() const {
  for (const auto& a : arrays)
    if (!a.identical()) return &a;
  return nullptr;
}

const ArrayDiff* WorldDiff::find(std::string_view name) const {
  for (const auto& a : arrays)
    if (a.name == name) return &a;
  return nullptr;
}

WorldDiff diff_worlds(const World& a, const World& b) {
  const StateArrays sa = state_arrays(a), sb = state_arrays(b);
  WorldDiff out;
  // Same library on both sides, so the lists match name for name.
  for (std::size_t k = 0; k < sa.arrays.size() && k < sb.arrays.size(); ++k)
    out.arrays.push_back(compare(sa.arrays[k], sb.arrays[k]));
  return out;
}

std::string format_diff(const WorldDiff& d, bool all_arrays) {
  std::string out;
  char line[512];
  std::snprintf(line, sizeof line, "%-24s %10s %10s %10s %12s %12s %12s %24s %24s\n", "array", "count_a", "count_b",
                "mismatches", "first_index", "max_abs", "max_rel", "a[first]", "b[first]");
  out += line;
  for (const auto& a : d.arrays) {
    if (a.identical() && !all_arrays) continue;
    std::snprintf(line, sizeof line, "%-24s %10zu %10zu %10zu %12lld %12.5g %12.5g %24.17g %24.17g\n", a.name.c_str(),
                  a.count_a, a.count_b, a.mismatches, static_cast<long long>(a.first_index), a.max_abs, a.max_rel,
                  a.first_a, a.first_b);
    out += line;
  }
  if (d.identical()) out += "identical\n";
  return out;
}

}  // namespace breccia
