// The journal: every state-changing C API call goes into the open run record
// as a call chunk named after the C function, with its arguments encoded by
// Call (journal.hpp). Each one is an entry of the registry of journalled calls
// (format/call_registry.hpp) whose apply function re-executes it through the same
// C function, so brc_replay and `breccia replay` (which links these objects)
// replay C API records, CLI records and protocol records alike.
#include <algorithm>
#include <cstring>
#include <limits>
#include <string>

#include "boundary/advance.hpp"
#include "internal.hpp"
#include "format/call_registry.hpp"
#include "format/calls.hpp"
#include "format/checkpoint.hpp"
#include "format/protocol_calls.hpp"

namespace breccia::capi {

struct Recorder {
  RecordWriter writer;
  Recorder(const std::string& path, const World& w, std::int64_t h, std::int64_t c, const std::string& blob)
      : writer(path, w, h, c, blob) {}
};

// Without close_record, ~RecordWriter leaves the record not closed: it has no final state to hash.
void RecorderDeleter::operator()(Recorder* r) const { delete r; }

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

}  // namespace

void journal(brc_world* h, const Call& call, bool affects_dt) {
  if (affects_dt) h->dt_checked = false;
  if (!h->recorder || h->replaying) return;
  write_or_stop(h, [&](RecordWriter& r) { r.record_call(h->world().step, call.name, call.args.str()); });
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

std::int64_t step_recorded(brc_world* h, std::int64_t steps, bool one_stage) {
  World& w = h->world();
  const bool recording = h->recorder && !h->replaying;
  // The count as far as a step number can go: "run to the end" (INT64_MAX
  // from a later step) would read as a corrupt record's step past the end.
  const std::int64_t most = std::min(steps, std::numeric_limits<std::int64_t>::max() - w.step);
  if (recording) write_or_stop(h, [&](RecordWriter& r) { r.record_call(w.step, kCallStep, encode_step_args(most)); });
  if (h->test) {
    BiaxialTest& t = *h->test;
    const Stage first = t.state().stage;
    std::int64_t k = 0;
    for (; k < steps; ++k) {
      const Stage s = t.state().stage;
      // Done, or past compaction in a scenario that stops there: nothing to run.
      if (s == Stage::done || (!h->shear && s != Stage::compaction) || (one_stage && s != first)) break;
      t.step();
      // What the protocol changes outside the recorded step, journalled as the CLI does.
      if (recording) write_or_stop(h, [&](RecordWriter& r) { journal_protocol_step(r, w, t.state().stage != s); });
    }
    return k;
  }
  if (h->crush) {
    // A crush changes nothing outside the step (its platens move in it), as
    // run_crush_test records it: the step's hash and checkpoint chunks only.
    std::int64_t k = 0;
    for (; k < steps && !h->crush->done(); ++k) {
      crush_step(h);
      if (recording) write_or_stop(h, [&](RecordWriter& r) { journal_protocol_step(r, w, false); });
    }
    return k;
  }
  if (h->oedo) {
    // The stage changes set the walls (protocol_state), as run_oedometer_test records them.
    OedometerTest& t = *h->oedo;
    const int first = t.state().stage;
    std::int64_t k = 0;
    for (; k < steps && !t.done() && !(one_stage && t.state().stage != first); ++k) {
      const int s = t.state().stage;
      t.step();
      if (recording) write_or_stop(h, [&](RecordWriter& r) { journal_protocol_step(r, w, t.state().stage != s); });
    }
    return k;
  }
  if (!recording) {
    advance(w, steps);
    return steps;
  }
  // Segments that end on every multiple of H and C, so the record holds a hash
  // at each one whatever batch sizes the caller steps in.
  const std::int64_t he = h->record_hash_every, ce = h->record_checkpoint_every;
  std::int64_t left = steps;
  while (left > 0) {
    std::int64_t k = left;
    if (he > 0) k = std::min(k, he - w.step % he);
    if (ce > 0) k = std::min(k, ce - w.step % ce);
    advance(w, k);
    left -= k;
    write_or_stop(h, [&](RecordWriter& r) { r.after_step(w); });
  }
  return steps;
}

void start_record(brc_world* h, const std::string& path, std::int64_t hash_every, std::int64_t checkpoint_every) {
  h->recorder = RecorderPtr(new Recorder(path, h->world(), hash_every, checkpoint_every, protocol_blob(h)));
  if (h->test || h->oedo) journal_protocol_start(h->recorder->writer, h->world());
  h->record_hash_every = hash_every;
  h->record_checkpoint_every = checkpoint_every;
}

void close_record(Recorder& r, const World& w) { r.writer.close(w); }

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
    w_ = std::move(h_.world());  // a loaded protocol checkpoint made it a protocol world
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

void read_base_def(CallArgsReader& r, brc_base_particle_def& d) {
  brc_base_particle_def_default(&d);
  d.lambda = r.f64("def.lambda");
  d.min_edge_fraction = r.f64("def.min_edge_fraction");
  d.seed = r.u64("def.seed");
  d.material = r.i32("def.material");
  d.bond_strength = r.i32("def.bond_strength");
  d.split = r.i32("def.split");
  d.pieces = r.i32("def.pieces");
}

const std::vector<ArgSpec> kBaseDefArgs = {{ArgType::f64, "def.lambda"}, {ArgType::f64, "def.min_edge_fraction"},
                                           {ArgType::u64, "def.seed"},   {ArgType::i32, "def.material"},
                                           {ArgType::i32, "def.bond_strength"}, {ArgType::i32, "def.split"},
                                           {ArgType::i32, "def.pieces"}};

std::vector<ArgSpec> cat(std::vector<ArgSpec> a, const std::vector<ArgSpec>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

/// Re-executes the C function on the replayed world, lent to a live handle.
using CallBody = brc_status (*)(brc_world*, CallArgsReader&, const std::string& name);

void add(const char* name, std::vector<ArgSpec> args, CallBody body) {
  register_call({name, std::move(args), [body](World& w, CallArgsReader& r, const CallChunk& c) {
                   LentHandle lent(w);
                   const brc_status s = body(lent.get(), r, c.name);
                   if (s != BRC_OK) throw std::invalid_argument("replaying " + c.name + " failed: " + brc_last_error_message());
                 }});
}

[[noreturn]] void bad(const std::string& name, const char* what) { throw FileError("call \"" + name + "\": " + what); }

void register_capi_calls() {
  add("brc_world_add_material",
      {{ArgType::f64, "density"}, {ArgType::f64, "kn"}, {ArgType::f64, "ks"}, {ArgType::f64, "mu"}},
      [](brc_world* h, CallArgsReader& r, const std::string&) {
        brc_material_def d;
        brc_material_def_default(&d);
        d.density = r.f64("density");
        d.kn = r.f64("kn");
        d.ks = r.f64("ks");
        d.mu = r.f64("mu");
        std::int32_t id = 0;
        return brc_world_add_material(h, &d, &id);
      });
  add("brc_world_add_bond_strength",
      {{ArgType::f64, "sigma_t"}, {ArgType::f64, "sigma_c"}, {ArgType::f64, "cohesion"}, {ArgType::f64, "mu_b"}},
      [](brc_world* h, CallArgsReader& r, const std::string&) {
        brc_bond_strength_def d;
        brc_bond_strength_def_default(&d);
        d.sigma_t = r.f64("sigma_t");
        d.sigma_c = r.f64("sigma_c");
        d.cohesion = r.f64("cohesion");
        d.mu_b = r.f64("mu_b");
        std::int32_t id = 0;
        return brc_world_add_bond_strength(h, &d, &id);
      });
  add("brc_world_add_polygon",
      {{ArgType::f64_array, "xy"}, {ArgType::i32, "vertex_count"}, {ArgType::i32, "material"}},
      [](brc_world* h, CallArgsReader& r, const std::string& n) {
        std::vector<double> a;
        const bool p = r.array(a, "xy");
        const std::int32_t nv = r.i32("vertex_count"), mat = r.i32("material");
        if (!p || a.size() != 2 * static_cast<std::size_t>(nv)) bad(n, "bad vertex array");
        std::int32_t id = 0;
        return brc_world_add_polygon(h, a.data(), nv, mat, &id);
      });
  add("brc_world_add_base_particle", cat({{ArgType::f64_array, "xy"}, {ArgType::i32, "vertex_count"}}, kBaseDefArgs),
      [](brc_world* h, CallArgsReader& r, const std::string& n) {
        std::vector<double> a;
        const bool p = r.array(a, "xy");
        const std::int32_t nv = r.i32("vertex_count");
        if (!p || a.size() != 2 * static_cast<std::size_t>(nv)) bad(n, "bad vertex array");
        brc_base_particle_def d;
        read_base_def(r, d);
        std::int32_t first = 0, count = 0;
        return brc_world_add_base_particle(h, a.data(), nv, &d, &first, &count);
      });
  add("brc_world_add_base_particle_parts",
      cat({{ArgType::f64_array, "xy"}, {ArgType::i32_array, "part_offsets"}, {ArgType::i32, "part_count"}},
          kBaseDefArgs),
      [](brc_world* h, CallArgsReader& r, const std::string& n) {
        std::vector<double> a;
        std::vector<std::int32_t> ia;
        const bool p = r.array(a, "xy"), q = r.array(ia, "part_offsets");
        const std::int32_t parts = r.i32("part_count");
        if (!p || !q || parts < 0 || ia.size() != static_cast<std::size_t>(parts) + 1 || ia.back() < 0 ||
            a.size() != 2 * static_cast<std::size_t>(ia.back()))
          bad(n, "bad part arrays");
        brc_base_particle_def d;
        read_base_def(r, d);
        std::int32_t first = 0, count = 0;
        return brc_world_add_base_particle_parts(h, a.data(), ia.data(), parts, &d, &first, &count);
      });
  add("brc_world_add_bond",
      {{ArgType::i32, "i"}, {ArgType::i32, "j"}, {ArgType::f64, "x0"}, {ArgType::f64, "y0"}, {ArgType::f64, "x1"},
       {ArgType::f64, "y1"}, {ArgType::f64, "kn"}, {ArgType::f64, "ks"}, {ArgType::i32, "strength"}},
      [](brc_world* h, CallArgsReader& r, const std::string&) {
        const std::int32_t i = r.i32("i"), j = r.i32("j");
        const double x0 = r.f64("x0"), y0 = r.f64("y0"), x1 = r.f64("x1"), y1 = r.f64("y1"), kn = r.f64("kn"),
                     ks = r.f64("ks");
        const std::int32_t st = r.i32("strength");
        std::int32_t id = 0;
        return brc_world_add_bond(h, i, j, x0, y0, x1, y1, kn, ks, st, &id);
      });
  add("brc_world_add_box_walls",
      {{ArgType::f64, "x0"}, {ArgType::f64, "y0"}, {ArgType::f64, "x1"}, {ArgType::f64, "y1"},
       {ArgType::i32, "material"}},
      [](brc_world* h, CallArgsReader& r, const std::string&) {
        const double x0 = r.f64("x0"), y0 = r.f64("y0"), x1 = r.f64("x1"), y1 = r.f64("y1");
        const std::int32_t mat = r.i32("material");
        std::int32_t id = 0;
        return brc_world_add_box_walls(h, x0, y0, x1, y1, mat, &id);
      });
  add("brc_world_set_wall",
      {{ArgType::i32, "wall"}, {ArgType::i32, "mode"}, {ArgType::f64, "velocity"}, {ArgType::f64, "target_stress"}},
      [](brc_world* h, CallArgsReader& r, const std::string&) {
        const std::int32_t wall = r.i32("wall"), mode = r.i32("mode");
        const double v = r.f64("velocity"), t = r.f64("target_stress");
        return brc_world_set_wall(h, wall, mode, v, t);
      });
  add("brc_world_set_wall_servo",
      {{ArgType::i32, "wall"}, {ArgType::f64, "servo_alpha"}, {ArgType::f64, "max_speed"}, {ArgType::f64, "mu"}},
      [](brc_world* h, CallArgsReader& r, const std::string&) {
        const std::int32_t wall = r.i32("wall");
        const double al = r.f64("servo_alpha"), ms = r.f64("max_speed"), mu = r.f64("mu");
        return brc_world_set_wall_servo(h, wall, al, ms, mu);
      });
  add("brc_world_set_config",
      {{ArgType::f64, "dt"}, {ArgType::f64, "damp_t"}, {ArgType::f64, "damp_r"}, {ArgType::f64, "gravity_x"},
       {ArgType::f64, "gravity_y"}, {ArgType::f64, "skin"}, {ArgType::f64, "dt_safety"},
       {ArgType::i32, "contact_law"}, {ArgType::i32, "threads"}, {ArgType::i32, "simd"}},
      [](brc_world* h, CallArgsReader& r, const std::string&) {
        brc_config cfg;
        brc_world_get_config(h, &cfg);
        cfg.dt = r.f64("dt");
        cfg.damp_t = r.f64("damp_t");
        cfg.damp_r = r.f64("damp_r");
        cfg.gravity_x = r.f64("gravity_x");
        cfg.gravity_y = r.f64("gravity_y");
        cfg.skin = r.f64("skin");
        cfg.dt_safety = r.f64("dt_safety");
        cfg.contact_law = r.i32("contact_law");
        cfg.threads = r.i32("threads");
        cfg.simd = r.i32("simd");
        return brc_world_set_config(h, &cfg);
      });
  for (const char* name : {"brc_world_set_positions", "brc_world_set_velocities"})
    add(name,
        {{ArgType::i32, "first"}, {ArgType::i32, "count"}, {ArgType::f64_array, "a"}, {ArgType::f64_array, "b"},
         {ArgType::f64_array, "c"}},
        [](brc_world* h, CallArgsReader& r, const std::string& n) {
          const std::int32_t first = r.i32("first"), count = r.i32("count");
          std::vector<double> a, b, e;
          const bool pa = r.array(a, "a"), pb = r.array(b, "b"), pe = r.array(e, "c");
          for (const auto* v : {&a, &b, &e})
            if (!v->empty() && v->size() != static_cast<std::size_t>(count)) bad(n, "bad array length");
          return n == "brc_world_set_positions"
                     ? brc_world_set_positions(h, first, count, opt(a, pa), opt(b, pb), opt(e, pe))
                     : brc_world_set_velocities(h, first, count, opt(a, pa), opt(b, pb), opt(e, pe));
        });
  add("brc_world_load_checkpoint_buffer", {{ArgType::u8_array, "image"}},
      [](brc_world* h, CallArgsReader& r, const std::string& n) {
        std::vector<std::uint8_t> bytes;
        if (!r.array(bytes, "image")) bad(n, "no image");
        return brc_world_load_checkpoint_buffer(h, bytes.data(), static_cast<std::int64_t>(bytes.size()));
      });
}

// Registered when the library (or a program linking these objects, the CLI)
// is loaded: before any replay can run.
const bool registered = (register_capi_calls(), true);

}  // namespace

void apply_journalled_call(World& w, const CallChunk& chunk) {
  (void)registered;
  apply_call(w, chunk);
}

}  // namespace breccia::capi

std::string brc_world::recorder_path() const { return recorder ? recorder->writer.path() : std::string(); }
