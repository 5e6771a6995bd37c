// What every subcommand shares: option checks whose messages a user can read,
// the closest command to a mistyped one, and the build --version describes.
#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "collide/narrow_kernel.hpp"
#include "collide/narrowphase.hpp"
#include "commands.hpp"
#include "breccia/breccia.h"

namespace breccia::cli {

CLI::Validator positive_number(const std::string& unit) {
  return CLI::Validator(
      [unit](std::string& s) -> std::string {
        char* end = nullptr;
        const double v = std::strtod(s.c_str(), &end);
        if (end == s.c_str() || *end != '\0' || !(v > 0.0) || v > 1e300)
          return "'" + s + "' is not a positive number" + (unit.empty() ? "" : " (" + unit + ")");
        return {};
      },
      unit.empty() ? "NUMBER > 0" : "NUMBER > 0 (" + unit + ")");
}

CLI::Validator non_negative_integer() {
  return CLI::Validator(
      [](std::string& s) -> std::string {
        char* end = nullptr;
        const long long v = std::strtoll(s.c_str(), &end, 10);
        if (end == s.c_str() || *end != '\0' || v < 0) return "'" + s + "' is not a whole number >= 0";
        return {};
      },
      "INTEGER >= 0");
}

void require_parent_folder(const std::string& path, const std::string& option, const std::string& created) {
  namespace fs = std::filesystem;
  if (path.empty()) return;
  const fs::path parent = fs::path(path).parent_path();
  std::error_code ec;
  // The folder the command makes before it writes `path` is as good as one
  // that exists (e.g. --record OUT/run.brr with --out OUT).
  auto same = [](const fs::path& a, const fs::path& b) {
    std::error_code e1, e2;
    const fs::path ca = fs::weakly_canonical(a, e1), cb = fs::weakly_canonical(b, e2);
    return !e1 && !e2 && (ca / "").lexically_normal() == (cb / "").lexically_normal();
  };
  if (!created.empty() && same(parent.empty() ? fs::path(".") : parent, created)) return;
  if (!parent.empty() && !fs::is_directory(parent, ec))
    throw CLI::ValidationError(option, "cannot write " + path + ": the folder " + parent.string() +
                                           " does not exist (create it first)");
}

namespace {
std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> d(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) d[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diag = d[0];
    d[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = d[j];
      d[j] = std::min({d[j] + 1, d[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diag = up;
    }
  }
  return d[b.size()];
}
}  // namespace

std::string closest_command(const CLI::App& app, const std::string& word) {
  std::string best;
  std::size_t best_d = 3;  // further than 2 edits is no suggestion
  for (const CLI::App* sub : app.get_subcommands([](const CLI::App*) { return true; })) {
    const std::size_t d = edit_distance(word, sub->get_name());
    if (d < best_d) {
      best_d = d;
      best = sub->get_name();
    }
  }
  return best;
}

std::string build_description() {
#if defined(__clang__)
  const std::string compiler = "clang " __clang_version__;
#elif defined(__GNUC__)
  const std::string compiler = "g++ " __VERSION__;
#else
  const std::string compiler = "unknown";
#endif
#ifdef _OPENMP
  const std::string omp = "OpenMP " + std::to_string(_OPENMP);
#else
  const std::string omp = "no OpenMP";
#endif
  std::string compiled = "scalar";
  if (narrow_kernel_has_avx2()) compiled += " avx2";
  if (narrow_kernel_has_avx512()) compiled += " avx512";
  return std::string("breccia ") + BRECCIA_VERSION_STRING + "\n" + "compiler:  " + compiler + "\n" +
         "SIMD:      compiled " + compiled + "; this CPU runs " + simd_name(resolve_simd(SimdLevel::automatic)) +
         "\n" + "threads:   " + omp + "\n" + "C API ABI: " + std::to_string(BRC_ABI_VERSION);
}

}  // namespace breccia::cli
