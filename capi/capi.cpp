// The C API core: per-thread errors, the exception -> status guard, the
// registry of live handles, versions and build info, def defaults, and world
// creation. Other entry points live in capi/*.cpp by concern.
#include <cmath>
#include <cstdio>
#include <cstring>

#ifdef _OPENMP
#include <omp.h>
#endif

#include "internal.hpp"
#include "handles.hpp"
#include "collide/narrowphase.hpp"
#include "format/file_io.hpp"
#include "step/build.hpp"
#include "step/world.hpp"

namespace breccia::capi {
namespace {

thread_local std::string t_error;

HandleTable<brc_world>& registry() {
  static HandleTable<brc_world> t;
  return t;
}

}  // namespace

void clear_error() { t_error.clear(); }

brc_status set_error(brc_status s, const char* fn, const std::string& msg) {
  try {
    t_error = std::string(fn) + ": " + msg;
  } catch (...) {
    t_error.clear();  // out of memory for the message itself: the status still says it
  }
  return s;
}

brc_status status_from_exception(const char* fn) {
  try {
    throw;
  } catch (const ApiError& e) {
    return set_error(e.status, fn, e.message);
  } catch (const FileError& e) {
    return set_error(BRC_FILE_ERROR, fn, e.what());
  } catch (const std::invalid_argument& e) {
    return set_error(BRC_INVALID_ARGUMENT, fn, e.what());
  } catch (const std::out_of_range& e) {
    return set_error(BRC_OUT_OF_RANGE, fn, e.what());
  } catch (const std::bad_alloc&) {
    return set_error(BRC_OUT_OF_MEMORY, fn, "out of memory");
  } catch (const std::length_error& e) {
    return set_error(BRC_OUT_OF_MEMORY, fn, std::string("size too large: ") + e.what());
  } catch (const std::exception& e) {
    return set_error(BRC_INTERNAL_ERROR, fn, std::string("internal error: ") + e.what());
  } catch (...) {
    return set_error(BRC_INTERNAL_ERROR, fn, "internal error: unknown exception");
  }
}

brc_world* registry_add(brc_world* h) { return static_cast<brc_world*>(registry().add(h)); }
void registry_remove(const brc_world* token) { registry().remove(token); }

void abi_ok(std::int32_t caller) {
  if (caller != BRC_ABI_VERSION)
    fail(BRC_INVALID_ARGUMENT, "ABI mismatch: the caller was compiled against breccia.h of ABI version " +
                                   std::to_string(caller) + ", this library has ABI version " +
                                   std::to_string(BRC_ABI_VERSION) +
                                   " (rebuild the caller against this library's header)");
}

brc_world* live(const brc_world* token) {
  if (token == nullptr) fail(BRC_INVALID_HANDLE, "world is NULL");
  brc_world* h = registry().find(token);
  if (h == nullptr)
    fail(BRC_INVALID_HANDLE, "world is not a live handle (destroyed, or not made by brc_world_create)");
  if (h->magic != brc_world::kLiveMagic) fail(BRC_INVALID_HANDLE, "world handle is corrupt");
  return h;
}

std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}
// Physical inputs are ordinary numbers: a magnitude beyond 1e100, or a
// positive quantity (a density, a stiffness, dt) below 1e-100, is a mistake
// that would overflow or underflow in the first products the step forms.
constexpr double kAbsurdMagnitude = 1e100;
void magnitude_ok(double v, const char* name, bool positive = false) {
  const double a = std::fabs(v);
  if (a > kAbsurdMagnitude || (positive && a < 1.0 / kAbsurdMagnitude))
    fail(BRC_INVALID_ARGUMENT, std::string(name) + " = " + num(v) + " is outside the accepted magnitudes (" +
                                   (positive ? "1e-100 to 1e100)" : "at most 1e100)"));
}
void finite(double v, const char* name) {
  if (!std::isfinite(v)) fail(BRC_INVALID_ARGUMENT, std::string(name) + " must be finite (got " + num(v) + ")");
  magnitude_ok(v, name);
}
void positive(double v, const char* name) {
  if (!std::isfinite(v) || v <= 0.0)
    fail(BRC_INVALID_ARGUMENT, std::string(name) + " must be finite and > 0 (got " + num(v) + ")");
  magnitude_ok(v, name, true);
}
void nonnegative(double v, const char* name) {
  if (!std::isfinite(v) || v < 0.0)
    fail(BRC_INVALID_ARGUMENT, std::string(name) + " must be finite and >= 0 (got " + num(v) + ")");
  magnitude_ok(v, name);
}
void capacity_ok(std::int32_t capacity, const char* name) {
  if (capacity < 0)
    fail(BRC_INVALID_ARGUMENT, std::string(name) + " must be >= 0 (got " + std::to_string(capacity) + ")");
}
bool sized(std::int64_t required, std::int32_t capacity, bool any_out, std::int32_t* count, const char* what) {
  need(count, "count");
  capacity_ok(capacity);
  *count = static_cast<std::int32_t>(required);
  if (!any_out) return false;
  if (capacity < required)
    fail(BRC_BUFFER_TOO_SMALL, std::string(what) + ": capacity " + std::to_string(capacity) + " < required " +
                                   std::to_string(required) + " (the required count is in *count)");
  return true;
}
void id_ok(std::int64_t id, std::int64_t n, const char* what) {
  if (id < 0 || id >= n)
    fail(BRC_OUT_OF_RANGE,
         std::string(what) + " " + std::to_string(id) + " out of range [0, " + std::to_string(n) + ")");
}

StepConfig to_step_config(const brc_config& c) {
  if (c.cookie != kCookieConfig)
    fail(BRC_INVALID_ARGUMENT,
         "config not initialised (fill it with brc_world_def_default or brc_world_get_config first)");
  nonnegative(c.damp_t, "config.damp_t (1/s)");
  nonnegative(c.damp_r, "config.damp_r (1/s)");
  finite(c.gravity_x, "config.gravity_x (m/s^2)");
  finite(c.gravity_y, "config.gravity_y (m/s^2)");
  nonnegative(c.skin, "config.skin (m)");
  // Gravity beyond 1e6 m/s^2 (1e5 g) is no granular simulation; it would
  // also overflow positions within a step.
  if (std::hypot(c.gravity_x, c.gravity_y) > 1e6)
    fail(BRC_INVALID_ARGUMENT, "config.gravity (m/s^2) must have magnitude <= 1e6 (got " + num(c.gravity_x) +
                                   ", " + num(c.gravity_y) + ")");
  // The enums are checked as ints before the casts below can wrap them.
  if (c.contact_law != BRC_LAW_AREA_DEPTH && c.contact_law != BRC_LAW_ENERGY_CONSERVING)
    fail(BRC_INVALID_ARGUMENT, "config.contact_law must be a BRC_LAW_* value (got " +
                                   std::to_string(c.contact_law) + ")");
  if (c.simd < BRC_SIMD_AUTO || c.simd > BRC_SIMD_AVX512)
    fail(BRC_INVALID_ARGUMENT, "config.simd must be a BRC_SIMD_* value (got " + std::to_string(c.simd) + ")");
  StepConfig s;
  s.dt = c.dt;
  s.damp_t = c.damp_t;
  s.damp_r = c.damp_r;
  s.gravity = {c.gravity_x, c.gravity_y};
  s.skin = c.skin;
  s.dt_safety = c.dt_safety;
  s.law = static_cast<ContactLaw>(c.contact_law);
  s.threads = c.threads;
  s.simd = static_cast<SimdLevel>(c.simd);
  // dt's one range, and the rest of the physics and run options, as every
  // other entry (scenario, checkpoint) checks them.
  if (std::string e = physics_error(s); !e.empty()) fail(BRC_INVALID_ARGUMENT, "config." + e);
  if (std::string e = run_options_error(s); !e.empty()) fail(BRC_INVALID_ARGUMENT, "config." + e);
  return s;
}

void from_step_config(const StepConfig& s, brc_config& c) {
  c.dt = s.dt;
  c.damp_t = s.damp_t;
  c.damp_r = s.damp_r;
  c.gravity_x = s.gravity.x;
  c.gravity_y = s.gravity.y;
  c.skin = s.skin;
  c.dt_safety = s.dt_safety;
  c.contact_law = static_cast<std::int32_t>(s.law);
  c.threads = s.threads;
  c.simd = static_cast<std::int32_t>(s.simd);
  c.cookie = kCookieConfig;
}

}  // namespace breccia::capi

using namespace breccia;
using namespace breccia::capi;

namespace {

// Whether the compiler fused a*b + c here: 1 + 2^-29 + 2^-60 rounds to 1 + 2^-29
// when the product is rounded first (result 0), and not when it is fused.
int fma_observed() {
  volatile double va = 1.0 + 0x1p-30, vc = -(1.0 + 0x1p-29);
  const double a = va, c = vc;
  return (a * a + c) != 0.0 ? 1 : 0;
}

}  // namespace

extern "C" {

int32_t brc_abi_version(void) { return BRC_ABI_VERSION; }

const char* brc_version_string(void) { return BRECCIA_VERSION_STRING; }

const char* brc_last_error_message(void) { return t_error.c_str(); }

const char* brc_status_name(brc_status s) {
  // Read the bytes, not the enum: a C caller may pass any int, and loading an
  // enum outside its values is undefined in C++.
  int v;
  std::memcpy(&v, &s, sizeof v);
  switch (v) {
    case BRC_OK: return "BRC_OK";
    case BRC_INVALID_ARGUMENT: return "BRC_INVALID_ARGUMENT";
    case BRC_OUT_OF_RANGE: return "BRC_OUT_OF_RANGE";
    case BRC_BUFFER_TOO_SMALL: return "BRC_BUFFER_TOO_SMALL";
    case BRC_INVALID_HANDLE: return "BRC_INVALID_HANDLE";
    case BRC_FILE_ERROR: return "BRC_FILE_ERROR";
    case BRC_STATE_ERROR: return "BRC_STATE_ERROR";
    case BRC_REPLAY_MISMATCH: return "BRC_REPLAY_MISMATCH";
    case BRC_OUT_OF_MEMORY: return "BRC_OUT_OF_MEMORY";
    case BRC_INTERNAL_ERROR: return "BRC_INTERNAL_ERROR";
  }
  return "BRC_UNKNOWN_STATUS";
}

brc_status brc_struct_size(const char* name, int32_t* out_size) {
  const char* const api = __func__;
  return guarded(api, [&] {
    need(name, "name");
    need(out_size, "out_size");
#define BRC_SIZE(s) {#s, static_cast<int32_t>(sizeof(s))}
    static const std::pair<const char*, int32_t> sizes[] = {
        BRC_SIZE(brc_build_info_t), BRC_SIZE(brc_config),         BRC_SIZE(brc_world_def),
        BRC_SIZE(brc_material_def), BRC_SIZE(brc_bond_strength_def), BRC_SIZE(brc_base_particle_def),
        BRC_SIZE(brc_counts),       BRC_SIZE(brc_step_stats),     BRC_SIZE(brc_time_step_check),
        BRC_SIZE(brc_break_event),  BRC_SIZE(brc_wall_state),     BRC_SIZE(brc_record_def),
        BRC_SIZE(brc_replay_result), BRC_SIZE(brc_scenario_info), BRC_SIZE(brc_protocol_status),
        BRC_SIZE(brc_sample),       BRC_SIZE(brc_crush_def),      BRC_SIZE(brc_crush_status),
        BRC_SIZE(brc_oedometer_def), BRC_SIZE(brc_oedometer_status), BRC_SIZE(brc_oedometer_stage)};
#undef BRC_SIZE
    for (const auto& [n, size] : sizes)
      if (std::strcmp(n, name) == 0) {
        *out_size = size;
        return;
      }
    fail(BRC_OUT_OF_RANGE, "no struct named \"" + std::string(name, strnlen(name, 64)) + "\" in breccia.h");
  });
}

brc_status brc_build_info(brc_build_info_t* out) {
  const char* const api = __func__;
  return guarded(api, [&] {
    need(out, "out");
    brc_build_info_t b;
    std::memset(&b, 0, sizeof b);
    b.abi_version = BRC_ABI_VERSION;
    b.version_major = BRC_VERSION_MAJOR;
    b.version_minor = BRC_VERSION_MINOR;
    b.version_patch = BRC_VERSION_PATCH;
    b.simd_available = static_cast<int32_t>(resolve_simd(SimdLevel::avx512));
    b.simd_selected = static_cast<int32_t>(resolve_simd(SimdLevel::automatic));
#ifdef _OPENMP
    b.openmp = 1;
    b.openmp_max_threads = omp_get_max_threads();
#else
    b.openmp = 0;
    b.openmp_max_threads = 1;
#endif
#ifdef __FAST_MATH__
    b.fast_math = 1;
#endif
    b.fma_contraction = fma_observed();
    b.deterministic = (b.fast_math == 0 && b.fma_contraction == 0) ? 1 : 0;
    b.sizeof_pointer = sizeof(void*);
    b.sizeof_status = sizeof(brc_status);
    b.sizeof_build_info = sizeof(brc_build_info_t);
    b.sizeof_config = sizeof(brc_config);
    b.sizeof_world_def = sizeof(brc_world_def);
    b.sizeof_material_def = sizeof(brc_material_def);
    b.sizeof_bond_strength_def = sizeof(brc_bond_strength_def);
    b.sizeof_base_particle_def = sizeof(brc_base_particle_def);
    b.sizeof_counts = sizeof(brc_counts);
    b.sizeof_step_stats = sizeof(brc_step_stats);
    b.sizeof_time_step_check = sizeof(brc_time_step_check);
    b.sizeof_break_event = sizeof(brc_break_event);
    b.sizeof_wall_state = sizeof(brc_wall_state);
    b.sizeof_record_def = sizeof(brc_record_def);
    b.sizeof_replay_result = sizeof(brc_replay_result);
    b.sizeof_scenario_info = sizeof(brc_scenario_info);
    b.sizeof_protocol_status = sizeof(brc_protocol_status);
    b.sizeof_sample = sizeof(brc_sample);
#if defined(__clang__)
    std::snprintf(b.compiler, sizeof b.compiler, "clang %s", __clang_version__);
#elif defined(__GNUC__)
    std::snprintf(b.compiler, sizeof b.compiler, "gcc %s", __VERSION__);
#else
    std::snprintf(b.compiler, sizeof b.compiler, "unknown");
#endif
    *out = b;
  });
}

brc_status brc_world_def_default(brc_world_def* def) {
  const char* const api = __func__;
  return guarded(api, [&] {
    need(def, "def");
    std::memset(def, 0, sizeof *def);
    from_step_config(StepConfig{}, def->config);
    def->seed = 0;
    def->refuse_unsafe_dt = 1;
    def->cookie = kCookieWorldDef;
  });
}

brc_status brc_material_def_default(brc_material_def* def) {
  const char* const api = __func__;
  return guarded(api, [&] {
    need(def, "def");
    std::memset(def, 0, sizeof *def);
    const Material m;
    def->density = m.density;
    def->kn = m.kn;
    def->ks = m.ks;
    def->mu = m.mu;
    def->cookie = kCookieMaterial;
  });
}

brc_status brc_bond_strength_def_default(brc_bond_strength_def* def) {
  const char* const api = __func__;
  return guarded(api, [&] {
    need(def, "def");
    std::memset(def, 0, sizeof *def);
    const BondStrength s;
    def->sigma_t = s.sigma_t;
    def->sigma_c = s.sigma_c;
    def->cohesion = s.cohesion;
    def->mu_b = s.mu_b;
    def->cookie = kCookieBondStrength;
  });
}

brc_status brc_base_particle_def_default(brc_base_particle_def* def) {
  const char* const api = __func__;
  return guarded(api, [&] {
    need(def, "def");
    std::memset(def, 0, sizeof *def);
    const BondSpec s;
    def->lambda = s.lambda;
    def->min_edge_fraction = s.min_edge_fraction;
    def->seed = 0;
    def->material = 0;
    def->bond_strength = 0;
    def->split = BRC_SPLIT_VORONOI;
    def->pieces = 4;
    def->cookie = kCookieBaseParticle;
  });
}

brc_status brc_world_create_abi(int32_t abi_version, const brc_world_def* def, brc_world** out_world) {
  const char* const api = "brc_world_create";  // the name callers write (the inline wrapper)
  return guarded(api, [&] {
    need(out_world, "out_world");
    *out_world = nullptr;
    abi_ok(abi_version);
    need(def, "def");
    if (def->cookie != kCookieWorldDef)
      fail(BRC_INVALID_ARGUMENT, "def not initialised (fill it with brc_world_def_default first)");
    const StepConfig cfg = to_step_config(def->config);
    if (def->refuse_unsafe_dt != 0 && def->refuse_unsafe_dt != 1)
      fail(BRC_INVALID_ARGUMENT, "def.refuse_unsafe_dt must be 0 or 1");
    auto h = std::make_unique<brc_world>();
    h->world().config = cfg;
    h->world().rng.seed = def->seed;
    h->refuse_unsafe_dt = def->refuse_unsafe_dt == 1;
    *out_world = registry_add(h.get());
    h.release();
  });
}

brc_status brc_world_destroy(brc_world* world) {
  const char* const api = __func__;
  return guarded(api, [&] {
    brc_world* h = live(world);
    registry_remove(world);
    h->magic = 0;
    if (h->recorder) {
      // Closed as brc_record_stop does; a write error leaves it not closed
      // (its reader says so), and the world is destroyed all the same.
      try {
        close_record(*h->recorder, h->world());
      } catch (const std::exception&) {
      }
    }
    delete h;
  });
}

int32_t brc_world_is_valid(const brc_world* world) {
  return world != nullptr && registry().find(world) != nullptr ? 1 : 0;
}

}  // extern "C"
