// The journal: every state-changing C API call goes into the open run record
// as a call chunk named after the C function, with its arguments encoded by
// Call (journal.hpp); brc_replay re-executes them through the same functions.
#include <algorithm>
#include <cstring>
#include <string>

#include "internal.hpp"
#include "io/calls.hpp"
#include "io/checkpoint.hpp"

namespace breccia::capi {

struct Recorder {
  RecordWriter writer;
  Recorder(const std::string& path, const World& w, std::int64_t h, std::int64_t c) : writer(path, w, h, c) {}
};

void RecorderDeleter::operator()(Recorder* r) const { delete r; }  // ~RecordWriter closes, never throws

namespace {

/// A write error stops the record: the chunks so far stay readable.
template <class F>
void write_or_stop(brc_world* h, F&& f) {
  try {
    f(h->recorder->writer);
  } catch (const FileError& e) {
    h->recorder.reset();
    throw FileError(std::string(e.what()) + " (the run record was stopped)");
  }
}

std::string as_string(const std::vector<std::uint8_t>& v) { return std::string(v.begin(), v.end()); }

}  // namespace

void journal(brc_world* h, const Call& call, bool affects_dt) {
  if (affects_dt) h->dt_checked = false;
  if (!h->recorder || h->replaying) return;
  write_or_stop(h, [&](RecordWriter& r) { r.record_call(h->world().step, call.name, as_string(call.args)); });
}

void refuse_if_failed(const brc_world* h, const char* what) {
  if (!h->failed.empty())
    fail(BRC_STATE_ERROR, std::string("cannot ") + what + ": the world failed (" + h->failed +
                              "); load a checkpoint or destroy it");
}

void step_or_mark_failed(brc_world* h, const std::function<void()>& body) {
  refuse_if_failed(h, "step");
  std::string why;
  try {
    body();
    // The step checks positions and velocities; a non-finite number anywhere
    // else (a wall's servo, a force) is a divergence too.
    const std::string bad = validate_world(h->world());
    if (bad.empty()) return;
    why = "the state is invalid after stepping to step " + std::to_string(h->world().step) + ": " + bad;
  } catch (const ApiError&) {
    throw;  // refused before stepping: nothing changed
  } catch (const std::exception& e) {
    why = e.what();
  }
  h->failed = why;
  fail(BRC_STATE_ERROR, why + "; the world is marked failed (it can be read, not stepped or saved)");
}

void step_recorded(brc_world* h, std::int64_t steps) {
  World& w = h->world();
  if (h->test) {  // never recorded (brc_record_start refuses protocol worlds)
    BiaxialTest& t = *h->test;
    // Done, or past compaction in a scenario that stops there: nothing to run.
    for (std::int64_t k = 0; k < steps; ++k) {
      const Stage s = t.state().stage;
      if (s == Stage::done || (!h->shear && s != Stage::compaction)) break;
      t.step();
    }
    return;
  }
  if (!h->recorder || h->replaying) {
    step_world(w, steps);
    return;
  }
  write_or_stop(h, [&](RecordWriter& r) { r.record_call(w.step, kCallStep, encode_step_args(steps)); });
  // Segments that end on every multiple of H and C, so the record holds a hash
  // at each one whatever batch sizes the caller steps in.
  const std::int64_t he = h->record_hash_every, ce = h->record_checkpoint_every;
  std::int64_t left = steps;
  while (left > 0) {
    std::int64_t k = left;
    if (he > 0) k = std::min(k, he - w.step % he);
    if (ce > 0) k = std::min(k, ce - w.step % ce);
    step_world(w, k);
    left -= k;
    write_or_stop(h, [&](RecordWriter& r) { r.after_step(w); });
  }
}

void start_record(brc_world* h, const std::string& path, std::int64_t hash_every, std::int64_t checkpoint_every) {
  h->recorder = RecorderPtr(new Recorder(path, h->world(), hash_every, checkpoint_every));
  h->record_hash_every = hash_every;
  h->record_checkpoint_every = checkpoint_every;
}

void close_record(Recorder& r) { r.writer.close(); }

namespace {

/// Lends a replayed World to a registered handle for the duration of one call,
/// and gives it back whatever happens.
class LentHandle {
 public:
  explicit LentHandle(World& w) : w_(w) {
    h_.w = std::move(w);
    h_.replaying = true;
    h_.refuse_unsafe_dt = false;
    try {
      token_ = registry_add(&h_);
    } catch (...) {
      w_ = std::move(h_.w);  // no slot left: the world goes back untouched
      throw;
    }
  }
  ~LentHandle() {
    registry_remove(token_);
    w_ = std::move(h_.w);
  }
  LentHandle(const LentHandle&) = delete;
  LentHandle& operator=(const LentHandle&) = delete;
  brc_world* get() { return token_; }

 private:
  World& w_;
  brc_world h_;
  brc_world* token_ = nullptr;
};

template <class T>
const T* opt(const std::vector<T>& v, bool present) {
  return present ? v.data() : nullptr;
}

void read_base_def(CallReader& r, brc_base_particle_def& d) {
  brc_base_particle_def_default(&d);
  d.lambda = r.f64();
  d.min_edge_fraction = r.f64();
  d.seed = r.u64();
  d.material = r.i32();
  d.bond_strength = r.i32();
  d.split = r.i32();
  d.pieces = r.i32();
}

}  // namespace

void apply_journalled_call(World& w, const CallChunk& chunk) {
  if (chunk.name.rfind("brc_", 0) != 0) {
    apply_builtin_call(w, chunk);  // written by the core's own drivers
    return;
  }
  Call c(chunk.name);
  c.args.assign(chunk.args.begin(), chunk.args.end());
  CallReader r(c);
  LentHandle lent(w);
  brc_world* h = lent.get();
  const std::string& n = chunk.name;
  brc_status s = BRC_INTERNAL_ERROR;
  std::int32_t id = 0, first = 0, count = 0;
  std::vector<double> a, b, e;
  std::vector<std::int32_t> ia;
  std::vector<std::uint8_t> bytes;
  if (n == "brc_world_add_material") {
    brc_material_def d;
    brc_material_def_default(&d);
    d.density = r.f64();
    d.kn = r.f64();
    d.ks = r.f64();
    d.mu = r.f64();
    s = brc_world_add_material(h, &d, &id);
  } else if (n == "brc_world_add_bond_strength") {
    brc_bond_strength_def d;
    brc_bond_strength_def_default(&d);
    d.sigma_t = r.f64();
    d.sigma_c = r.f64();
    d.cohesion = r.f64();
    d.mu_b = r.f64();
    s = brc_world_add_bond_strength(h, &d, &id);
  } else if (n == "brc_world_add_polygon") {
    const bool p = r.array(a);
    const std::int32_t nv = r.i32(), mat = r.i32();
    if (!p || a.size() != 2 * static_cast<std::size_t>(nv)) throw FileError("journal: " + n + ": bad vertex array");
    s = brc_world_add_polygon(h, a.data(), nv, mat, &id);
  } else if (n == "brc_world_add_base_particle") {
    const bool p = r.array(a);
    const std::int32_t nv = r.i32();
    if (!p || a.size() != 2 * static_cast<std::size_t>(nv)) throw FileError("journal: " + n + ": bad vertex array");
    brc_base_particle_def d;
    read_base_def(r, d);
    s = brc_world_add_base_particle(h, a.data(), nv, &d, &first, &count);
  } else if (n == "brc_world_add_base_particle_parts") {
    const bool p = r.array(a), q = r.array(ia);
    const std::int32_t parts = r.i32();
    if (!p || !q || ia.size() != static_cast<std::size_t>(parts) + 1 || ia.back() < 0 ||
        a.size() != 2 * static_cast<std::size_t>(ia.back()))
      throw FileError("journal: " + n + ": bad part arrays");
    brc_base_particle_def d;
    read_base_def(r, d);
    s = brc_world_add_base_particle_parts(h, a.data(), ia.data(), parts, &d, &first, &count);
  } else if (n == "brc_world_add_bond") {
    const std::int32_t i = r.i32(), j = r.i32();
    const double x0 = r.f64(), y0 = r.f64(), x1 = r.f64(), y1 = r.f64(), kn = r.f64(), ks = r.f64();
    const std::int32_t st = r.i32();
    s = brc_world_add_bond(h, i, j, x0, y0, x1, y1, kn, ks, st, &id);
  } else if (n == "brc_world_add_box_walls") {
    const double x0 = r.f64(), y0 = r.f64(), x1 = r.f64(), y1 = r.f64();
    const std::int32_t mat = r.i32();
    s = brc_world_add_box_walls(h, x0, y0, x1, y1, mat, &id);
  } else if (n == "brc_world_set_wall") {
    const std::int32_t wall = r.i32(), mode = r.i32();
    const double v = r.f64(), t = r.f64();
    s = brc_world_set_wall(h, wall, mode, v, t);
  } else if (n == "brc_world_set_wall_servo") {
    const std::int32_t wall = r.i32();
    const double al = r.f64(), ms = r.f64(), mu = r.f64();
    s = brc_world_set_wall_servo(h, wall, al, ms, mu);
  } else if (n == "brc_world_set_config") {
    brc_config cfg;
    brc_world_get_config(h, &cfg);
    cfg.dt = r.f64();
    cfg.damp_t = r.f64();
    cfg.damp_r = r.f64();
    cfg.gravity_x = r.f64();
    cfg.gravity_y = r.f64();
    cfg.skin = r.f64();
    cfg.dt_safety = r.f64();
    cfg.contact_law = r.i32();
    cfg.threads = r.i32();
    cfg.simd = r.i32();
    s = brc_world_set_config(h, &cfg);
  } else if (n == "brc_world_set_positions" || n == "brc_world_set_velocities") {
    first = r.i32();
    count = r.i32();
    const bool pa = r.array(a), pb = r.array(b), pe = r.array(e);
    for (const auto* v : {&a, &b, &e})
      if (!v->empty() && v->size() != static_cast<std::size_t>(count)) throw FileError("journal: " + n + ": bad array");
    s = n == "brc_world_set_positions"
            ? brc_world_set_positions(h, first, count, opt(a, pa), opt(b, pb), opt(e, pe))
            : brc_world_set_velocities(h, first, count, opt(a, pa), opt(b, pb), opt(e, pe));
  } else if (n == "brc_world_load_checkpoint_buffer") {
    if (!r.array(bytes)) throw FileError("journal: " + n + ": no image");
    s = brc_world_load_checkpoint_buffer(h, bytes.data(), static_cast<std::int64_t>(bytes.size()));
  } else {
    throw FileError("journal: unknown call \"" + n + "\" (written by a newer library?)");
  }
  if (!r.done()) throw FileError("journal: call " + n + " has trailing bytes");
  if (s != BRC_OK) throw std::invalid_argument("replaying " + n + " failed: " + brc_last_error_message());
}

}  // namespace breccia::capi

std::string brc_world::recorder_path() const { return recorder ? recorder->writer.path() : std::string(); }
