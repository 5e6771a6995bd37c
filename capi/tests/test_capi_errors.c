/* Every C API function called with bad arguments: NULL pointers, NaN and
 * infinite values, negative sizes, out-of-range ids, too-small buffers, an
 * uninitialised def, a destroyed handle. Each must return the documented
 * status with a message, change nothing, and never crash (the suite also runs
 * under ASan/UBSan). Compiled as C99. capi/tools/check_api.py checks that every
 * function of the header is called here. */
#include <math.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <breccia/breccia.h>

static int g_failures = 0;
static int g_checks = 0;

/* The call must return `want`; a failure must leave a message naming the
 * function, a success must leave none. */
#define EXPECT(want, call)                                                                          \
  do {                                                                                              \
    brc_status got_ = (call);                                                                       \
    const char* msg_ = brc_last_error_message();                                                    \
    ++g_checks;                                                                                     \
    if (got_ != (want)) {                                                                           \
      fprintf(stderr, "%s:%d: %s returned %s, expected %s (%s)\n", __FILE__, __LINE__, #call,       \
              brc_status_name(got_), brc_status_name(want), msg_);                                  \
      ++g_failures;                                                                                 \
    } else if ((want) != BRC_OK && (msg_ == NULL || strncmp(msg_, "brc_", 4) != 0)) {              \
      fprintf(stderr, "%s:%d: %s: no message\n", __FILE__, __LINE__, #call);                        \
      ++g_failures;                                                                                 \
    } else if ((want) == BRC_OK && msg_[0] != '\0') {                                               \
      fprintf(stderr, "%s:%d: %s: message left after success: %s\n", __FILE__, __LINE__, #call, msg_); \
      ++g_failures;                                                                                 \
    }                                                                                               \
  } while (0)

#define TRUE_(cond)                                                              \
  do {                                                                           \
    ++g_checks;                                                                  \
    if (!(cond)) {                                                               \
      fprintf(stderr, "%s:%d: expected %s\n", __FILE__, __LINE__, #cond);        \
      ++g_failures;                                                              \
    }                                                                            \
  } while (0)

/* Rewrites the first n bytes of a file (C99 has no truncate). */
static int truncate_file(const char* path, long n) {
  FILE* f = fopen(path, "rb");
  char* buf;
  size_t got;
  if (!f) return -1;
  buf = (char*)malloc((size_t)n);
  got = fread(buf, 1, (size_t)n, f);
  fclose(f);
  f = fopen(path, "wb");
  if (!f || got != (size_t)n) {
    free(buf);
    if (f) fclose(f);
    return -1;
  }
  fwrite(buf, 1, (size_t)n, f);
  fclose(f);
  free(buf);
  return 0;
}

static const double kSquare[8] = {0.0, 0.0, 0.1, 0.0, 0.1, 0.1, 0.0, 0.1};

static uint64_t hash_of(const brc_world* w) {
  uint64_t h = 0;
  EXPECT(BRC_OK, brc_world_state_hash(w, &h));
  return h;
}

/* A small world: one material, one strength, box walls, two squares, one
 * base particle. */
static brc_world* make_world(void) {
  brc_world_def def;
  brc_world* w = NULL;
  brc_material_def m;
  brc_bond_strength_def s;
  brc_base_particle_def b;
  int32_t id, first, n;
  double sq2[8];
  int k;
  EXPECT(BRC_OK, brc_world_def_default(&def));
  def.config.gravity_y = -9.81;
  def.config.dt = 1e-5;
  EXPECT(BRC_OK, brc_world_create(&def, &w));
  EXPECT(BRC_OK, brc_material_def_default(&m));
  EXPECT(BRC_OK, brc_world_add_material(w, &m, &id));
  TRUE_(id == 0);
  EXPECT(BRC_OK, brc_bond_strength_def_default(&s));
  EXPECT(BRC_OK, brc_world_add_bond_strength(w, &s, &id));
  TRUE_(id == 0);
  EXPECT(BRC_OK, brc_world_add_box_walls(w, -1.0, -1.0, 1.0, 1.0, 0, &id));
  TRUE_(id == 0);
  EXPECT(BRC_OK, brc_world_add_polygon(w, kSquare, 4, 0, &id));
  TRUE_(id == 0);
  for (k = 0; k < 8; ++k) sq2[k] = kSquare[k] + (k % 2 == 0 ? 0.2 : 0.0);
  EXPECT(BRC_OK, brc_world_add_polygon(w, sq2, 4, 0, &id));
  TRUE_(id == 1);
  EXPECT(BRC_OK, brc_base_particle_def_default(&b));
  for (k = 0; k < 8; ++k) sq2[k] = 2.0 * kSquare[k] + (k % 2 == 0 ? -0.5 : 0.3);
  EXPECT(BRC_OK, brc_world_add_base_particle(w, sq2, 4, &b, &first, &n));
  TRUE_(first == 2 && n >= 1);
  return w;
}

static void test_versions(void) {
  brc_build_info_t info;
  TRUE_(brc_abi_version() == BRC_ABI_VERSION);
  TRUE_(brc_version_string() != NULL && strlen(brc_version_string()) >= 5);
  {
    /* the header's version is the library's (a minor bump edits both) */
    char v[32];
    snprintf(v, sizeof v, "%d.%d.%d", BRC_VERSION_MAJOR, BRC_VERSION_MINOR, BRC_VERSION_PATCH);
    TRUE_(strcmp(brc_version_string(), v) == 0);
  }
  EXPECT(BRC_INVALID_ARGUMENT, brc_build_info(NULL));
  EXPECT(BRC_OK, brc_build_info(&info));
  TRUE_(info.abi_version == BRC_ABI_VERSION);
  TRUE_(info.sizeof_build_info == (int32_t)sizeof(brc_build_info_t));
  TRUE_(info.sizeof_config == (int32_t)sizeof(brc_config));
  TRUE_(info.sizeof_world_def == (int32_t)sizeof(brc_world_def));
  TRUE_(info.sizeof_material_def == (int32_t)sizeof(brc_material_def));
  TRUE_(info.sizeof_bond_strength_def == (int32_t)sizeof(brc_bond_strength_def));
  TRUE_(info.sizeof_base_particle_def == (int32_t)sizeof(brc_base_particle_def));
  TRUE_(info.sizeof_counts == (int32_t)sizeof(brc_counts));
  TRUE_(info.sizeof_step_stats == (int32_t)sizeof(brc_step_stats));
  TRUE_(info.sizeof_time_step_check == (int32_t)sizeof(brc_time_step_check));
  TRUE_(info.sizeof_break_event == (int32_t)sizeof(brc_break_event));
  TRUE_(info.sizeof_wall_state == (int32_t)sizeof(brc_wall_state));
  TRUE_(info.sizeof_status == (int32_t)sizeof(brc_status));
  TRUE_(info.deterministic == 1);
  TRUE_(info.simd_selected >= BRC_SIMD_SCALAR && info.simd_selected <= BRC_SIMD_AVX512);
  TRUE_(strcmp(brc_status_name(BRC_OK), "BRC_OK") == 0);
  TRUE_(strcmp(brc_status_name(BRC_BUFFER_TOO_SMALL), "BRC_BUFFER_TOO_SMALL") == 0);
  TRUE_(strcmp(brc_status_name((brc_status)12345), "BRC_UNKNOWN_STATUS") == 0);
  {
    int32_t size = -1;
    EXPECT(BRC_OK, brc_struct_size("brc_crush_status", &size));
    TRUE_(size == (int32_t)sizeof(brc_crush_status));
    EXPECT(BRC_OK, brc_struct_size("brc_oedometer_stage", &size));
    TRUE_(size == (int32_t)sizeof(brc_oedometer_stage));
    EXPECT(BRC_OK, brc_struct_size("brc_sample", &size));
    TRUE_(size == (int32_t)sizeof(brc_sample));
    EXPECT(BRC_OUT_OF_RANGE, brc_struct_size("brc_no_such_struct", &size));
    EXPECT(BRC_INVALID_ARGUMENT, brc_struct_size(NULL, &size));
    EXPECT(BRC_INVALID_ARGUMENT, brc_struct_size("brc_sample", NULL));
  }
}

static void test_defs(void) {
  brc_world_def def;
  brc_world* w = (brc_world*)&def; /* must be overwritten with NULL on failure */
  EXPECT(BRC_INVALID_ARGUMENT, brc_world_def_default(NULL));
  EXPECT(BRC_INVALID_ARGUMENT, brc_material_def_default(NULL));
  EXPECT(BRC_INVALID_ARGUMENT, brc_bond_strength_def_default(NULL));
  EXPECT(BRC_INVALID_ARGUMENT, brc_base_particle_def_default(NULL));
  /* An uninitialised def (its cookie is not the stamp). */
  memset(&def, 0xA5, sizeof def);
  EXPECT(BRC_INVALID_ARGUMENT, brc_world_create(&def, &w));
  TRUE_(w == NULL);
  EXPECT(BRC_INVALID_ARGUMENT, brc_world_create(NULL, &w));
  EXPECT(BRC_OK, brc_world_def_default(&def));
  EXPECT(BRC_INVALID_ARGUMENT, brc_world_create(&def, NULL));
  /* Every field checked. */
  def.config.dt = NAN;
  EXPECT(BRC_INVALID_ARGUMENT, brc_world_create(&def, &w));
  TRUE_(strstr(brc_last_error_message(), "dt") != NULL);
  def.config.dt = -1.0;
  EXPECT(BRC_INVALID_ARGUMENT, brc_world_create(&def, &w));
  def.config.dt = 1e-4;
  def.config.damp_t = INFINITY;
  EXPECT(BRC_INVALID_ARGUMENT, brc_world_create(&def, &w));
  def.config.damp_t = 0.0;
  def.config.damp_r = -1.0;
  EXPECT(BRC_INVALID_ARGUMENT, brc_world_create(&def, &w));
  def.config.damp_r = 0.0;
  def.config.gravity_x = NAN;
  EXPECT(BRC_INVALID_ARGUMENT, brc_world_create(&def, &w));
  def.config.gravity_x = 0.0;
  def.config.gravity_y = -INFINITY;
  EXPECT(BRC_INVALID_ARGUMENT, brc_world_create(&def, &w));
  def.config.gravity_y = 0.0;
  def.config.skin = -0.1;
  EXPECT(BRC_INVALID_ARGUMENT, brc_world_create(&def, &w));
  def.config.skin = 0.0;
  def.config.dt_safety = 2.0;
  EXPECT(BRC_INVALID_ARGUMENT, brc_world_create(&def, &w));
  def.config.dt_safety = 0.5;
  def.config.contact_law = 7;
  EXPECT(BRC_INVALID_ARGUMENT, brc_world_create(&def, &w));
  def.config.contact_law = BRC_LAW_AREA_DEPTH;
  def.config.threads = 0;
  EXPECT(BRC_INVALID_ARGUMENT, brc_world_create(&def, &w));
  def.config.threads = 1;
  def.config.simd = -1;
  EXPECT(BRC_INVALID_ARGUMENT, brc_world_create(&def, &w));
  def.config.simd = BRC_SIMD_AUTO;
  def.refuse_unsafe_dt = 3;
  EXPECT(BRC_INVALID_ARGUMENT, brc_world_create(&def, &w));
  def.refuse_unsafe_dt = 1;
  def.config.cookie = 0;
  EXPECT(BRC_INVALID_ARGUMENT, brc_world_create(&def, &w));
  TRUE_(w == NULL);
}

static void test_handles(void) {
  brc_world* w = make_world();
  brc_world* bogus = (brc_world*)&g_checks; /* never created */
  brc_counts c;
  int32_t n;
  uint64_t h;
  char hex[17];
  EXPECT(BRC_INVALID_HANDLE, brc_world_destroy(NULL));
  EXPECT(BRC_INVALID_HANDLE, brc_world_destroy(bogus));
  EXPECT(BRC_INVALID_HANDLE, brc_world_get_counts(bogus, &c));
  EXPECT(BRC_INVALID_HANDLE, brc_world_get_counts(NULL, &c));
  EXPECT(BRC_OK, brc_world_destroy(w));
  /* The destroyed handle: detected (no world has reused the address yet). */
  EXPECT(BRC_INVALID_HANDLE, brc_world_destroy(w));
  EXPECT(BRC_INVALID_HANDLE, brc_world_get_counts(w, &c));
  EXPECT(BRC_INVALID_HANDLE, brc_world_step(w, 1));
  EXPECT(BRC_INVALID_HANDLE, brc_world_state_hash(w, &h));
  EXPECT(BRC_INVALID_HANDLE, brc_world_state_hash_hex(w, hex, 17));
  EXPECT(BRC_INVALID_HANDLE, brc_world_get_bodies(w, 0, NULL, NULL, NULL, NULL, NULL, NULL, NULL, NULL, NULL, &n));
  EXPECT(BRC_INVALID_HANDLE, brc_world_add_polygon(w, kSquare, 4, 0, &n));
  EXPECT(BRC_INVALID_HANDLE, brc_world_save_checkpoint(w, "x.brc"));
  /* A new world (which may sit at the freed address): the old handle stays dead. */
  {
    brc_world* again = make_world();
    brc_world* other = NULL;
    brc_world_def def;
    TRUE_(again != w);
    TRUE_(brc_world_is_valid(again) == 1);
    TRUE_(brc_world_is_valid(w) == 0);
    TRUE_(brc_world_is_valid(NULL) == 0);
    TRUE_(brc_world_is_valid(bogus) == 0);
    EXPECT(BRC_INVALID_HANDLE, brc_world_get_counts(w, &c));
    EXPECT(BRC_OK, brc_world_get_counts(again, &c));
    /* A caller compiled against another header (the inline brc_world_create passes its own). */
    EXPECT(BRC_OK, brc_world_def_default(&def));
    EXPECT(BRC_INVALID_ARGUMENT, brc_world_create_abi(BRC_ABI_VERSION + 1, &def, &other));
    TRUE_(other == NULL && strstr(brc_last_error_message(), "ABI mismatch") != NULL);
    EXPECT(BRC_OK, brc_world_create_abi(BRC_ABI_VERSION, &def, &other));
    EXPECT(BRC_OK, brc_world_destroy(other));
    EXPECT(BRC_OK, brc_world_destroy(again));
  }
}

static void test_build(void) {
  brc_world* w = make_world();
  brc_material_def m, bad_m;
  brc_bond_strength_def s;
  brc_base_particle_def b;
  int32_t id = -7, first = -7, count = -7;
  double xy[8];
  int32_t offsets[3] = {0, 4, 8};
  double parts[16] = {0.5, 0.5, 0.6, 0.5, 0.6, 0.6, 0.5, 0.6, 0.6, 0.5, 0.7, 0.5, 0.7, 0.6, 0.6, 0.6};
  const double cw[8] = {0.0, 0.0, 0.0, 0.1, 0.1, 0.1, 0.1, 0.0}; /* clockwise */
  uint64_t h0 = hash_of(w);
  brc_counts c0, c1;
  EXPECT(BRC_OK, brc_world_get_counts(w, &c0));

  /* materials */
  EXPECT(BRC_OK, brc_material_def_default(&m));
  memset(&bad_m, 0, sizeof bad_m);
  EXPECT(BRC_INVALID_ARGUMENT, brc_world_add_material(w, &bad_m, &id)); /* uninitialised */
  EXPECT(BRC_INVALID_ARGUMENT, brc_world_add_material(w, NULL, &id));
  EXPECT(BRC_INVALID_ARGUMENT, brc_world_add_material(w, &m, NULL));
  EXPECT(BRC_INVALID_HANDLE, brc_world_add_material(NULL, &m, &id));
  m.density = NAN;
  EXPECT(BRC_INVALID_ARGUMENT, brc_world_add_material(w, &m, &id));
  m.density = 2500.0;
  m.kn = -1.0;
  EXPECT(BRC_INVALID_ARGUMENT, brc_world_add_material(w, &m, &id));
  m.kn = 1e7;
  m.ks = INFINITY;
  EXPECT(BRC_INVALID_ARGUMENT, brc_world_add_material(w, &m, &id));
  m.ks = 1e7;
  m.mu = -0.1;
  EXPECT(BRC_INVALID_ARGUMENT, brc_world_add_material(w, &m, &id));
  TRUE_(id == -7);

  /* bond strengths */
  EXPECT(BRC_OK, brc_bond_strength_def_default(&s));
  EXPECT(BRC_INVALID_ARGUMENT, brc_world_add_bond_strength(w, NULL, &id));
  EXPECT(BRC_INVALID_ARGUMENT, brc_world_add_bond_strength(w, &s, NULL));
  EXPECT(BRC_INVALID_HANDLE, brc_world_add_bond_strength(NULL, &s, &id));
  s.sigma_t = 0.0;
  EXPECT(BRC_INVALID_ARGUMENT, brc_world_add_bond_strength(w, &s, &id));
  s.sigma_t = 1e6;
  s.sigma_c = NAN;
  EXPECT(BRC_INVALID_ARGUMENT, brc_world_add_bond_strength(w, &s, &id));
  s.sigma_c = 1e7;
  s.cohesion = -1.0;
  EXPECT(BRC_INVALID_ARGUMENT, brc_world_add_bond_strength(w, &s, &id));
  s.cohesion = 0.0;
  s.mu_b = INFINITY;
  EXPECT(BRC_INVALID_ARGUMENT, brc_world_add_bond_strength(w, &s, &id));
  s.cookie = 0;
  s.mu_b = 1.0;
  EXPECT(BRC_INVALID_ARGUMENT, brc_world_add_bond_strength(w, &s, &id));

  /* polygons */
  EXPECT(BRC_INVALID_ARGUMENT, brc_world_add_polygon(w, NULL, 4, 0, &id));
  EXPECT(BRC_INVALID_ARGUMENT, brc_world_add_polygon(w, kSquare, 4, 0, NULL));
  EXPECT(BRC_INVALID_ARGUMENT, brc_world_add_polygon(w, kSquare, -4, 0, &id));
  EXPECT(BRC_INVALID_ARGUMENT, brc_world_add_polygon(w, kSquare, 2, 0, &id));
  EXPECT(BRC_INVALID_ARGUMENT, brc_world_add_polygon(w, kSquare, 17, 0, &id));
  EXPECT(BRC_OUT_OF_RANGE, brc_world_add_polygon(w, kSquare, 4, 1, &id));
  EXPECT(BRC_OUT_OF_RANGE, brc_world_add_polygon(w, kSquare, 4, -1, &id));
  EXPECT(BRC_INVALID_ARGUMENT, brc_world_add_polygon(w, cw, 4, 0, &id));
  memcpy(xy, kSquare, sizeof xy);
  xy[3] = NAN;
  EXPECT(BRC_INVALID_ARGUMENT, brc_world_add_polygon(w, xy, 4, 0, &id));
  xy[3] = INFINITY;
  EXPECT(BRC_INVALID_ARGUMENT, brc_world_add_polygon(w, xy, 4, 0, &id));
  EXPECT(BRC_INVALID_HANDLE, brc_world_add_polygon(NULL, kSquare, 4, 0, &id));

  /* base particles */
  EXPECT(BRC_OK, brc_base_particle_def_default(&b));
  EXPECT(BRC_INVALID_ARGUMENT, brc_world_add_base_particle(w, NULL, 4, &b, &first, &count));
  EXPECT(BRC_INVALID_ARGUMENT, brc_world_add_base_particle(w, kSquare, 4, NULL, &first, &count));
  EXPECT(BRC_INVALID_ARGUMENT, brc_world_add_base_particle(w, kSquare, -1, &b, &first, &count));
  EXPECT(BRC_INVALID_ARGUMENT, brc_world_add_base_particle(w, cw, 4, &b, &first, &count));
  EXPECT(BRC_INVALID_HANDLE, brc_world_add_base_particle(NULL, kSquare, 4, &b, &first, &count));
  b.material = 3;
  EXPECT(BRC_OUT_OF_RANGE, brc_world_add_base_particle(w, kSquare, 4, &b, &first, &count));
  b.material = 0;
  b.bond_strength = 9;
  EXPECT(BRC_OUT_OF_RANGE, brc_world_add_base_particle(w, kSquare, 4, &b, &first, &count));
  b.bond_strength = 0;
  b.lambda = NAN;
  EXPECT(BRC_INVALID_ARGUMENT, brc_world_add_base_particle(w, kSquare, 4, &b, &first, &count));
  b.lambda = 2.0;
  b.min_edge_fraction = -1.0;
  EXPECT(BRC_INVALID_ARGUMENT, brc_world_add_base_particle(w, kSquare, 4, &b, &first, &count));
  b.min_edge_fraction = 0.05;
  b.split = 9;
  EXPECT(BRC_INVALID_ARGUMENT, brc_world_add_base_particle(w, kSquare, 4, &b, &first, &count));
  b.split = BRC_SPLIT_CHORDS;
  b.pieces = 0;
  EXPECT(BRC_INVALID_ARGUMENT, brc_world_add_base_particle(w, kSquare, 4, &b, &first, &count));
  b.pieces = 1000;
  EXPECT(BRC_INVALID_ARGUMENT, brc_world_add_base_particle(w, kSquare, 4, &b, &first, &count));
  b.pieces = 3;
  b.cookie = 1;
  EXPECT(BRC_INVALID_ARGUMENT, brc_world_add_base_particle(w, kSquare, 4, &b, &first, &count));
  EXPECT(BRC_OK, brc_base_particle_def_default(&b));
  EXPECT(BRC_INVALID_ARGUMENT, brc_world_add_base_particle_parts(w, NULL, offsets, 2, &b, &first, &count));
  EXPECT(BRC_INVALID_ARGUMENT, brc_world_add_base_particle_parts(w, parts, NULL, 2, &b, &first, &count));
  EXPECT(BRC_INVALID_ARGUMENT, brc_world_add_base_particle_parts(w, parts, offsets, 0, &b, &first, &count));
  EXPECT(BRC_INVALID_ARGUMENT, brc_world_add_base_particle_parts(w, parts, offsets, -2, &b, &first, &count));
  EXPECT(BRC_INVALID_ARGUMENT, brc_world_add_base_particle_parts(w, parts, offsets, 2, NULL, &first, &count));
  EXPECT(BRC_INVALID_HANDLE, brc_world_add_base_particle_parts(NULL, parts, offsets, 2, &b, &first, &count));
  offsets[1] = 2; /* a 2-vertex part */
  EXPECT(BRC_INVALID_ARGUMENT, brc_world_add_base_particle_parts(w, parts, offsets, 2, &b, &first, &count));
  offsets[1] = 4;
  offsets[0] = 1;
  EXPECT(BRC_INVALID_ARGUMENT, brc_world_add_base_particle_parts(w, parts, offsets, 2, &b, &first, &count));
  offsets[0] = 0;
  parts[5] = NAN;
  EXPECT(BRC_INVALID_ARGUMENT, brc_world_add_base_particle_parts(w, parts, offsets, 2, &b, &first, &count));
  parts[5] = 0.6;
  b.material = 5;
  EXPECT(BRC_OUT_OF_RANGE, brc_world_add_base_particle_parts(w, parts, offsets, 2, &b, &first, &count));
  b.material = 0;

  /* bonds */
  EXPECT(BRC_OUT_OF_RANGE, brc_world_add_bond(w, 0, 99, 0.1, 0.0, 0.1, 0.1, 1e7, 1e7, 0, &id));
  EXPECT(BRC_OUT_OF_RANGE, brc_world_add_bond(w, -1, 1, 0.1, 0.0, 0.1, 0.1, 1e7, 1e7, 0, &id));
  EXPECT(BRC_OUT_OF_RANGE, brc_world_add_bond(w, 0, 1, 0.1, 0.0, 0.1, 0.1, 1e7, 1e7, 4, &id));
  EXPECT(BRC_INVALID_ARGUMENT, brc_world_add_bond(w, 1, 1, 0.1, 0.0, 0.1, 0.1, 1e7, 1e7, 0, &id));
  EXPECT(BRC_INVALID_ARGUMENT, brc_world_add_bond(w, 0, 1, NAN, 0.0, 0.1, 0.1, 1e7, 1e7, 0, &id));
  EXPECT(BRC_INVALID_ARGUMENT, brc_world_add_bond(w, 0, 1, 0.1, INFINITY, 0.1, 0.1, 1e7, 1e7, 0, &id));
  EXPECT(BRC_INVALID_ARGUMENT, brc_world_add_bond(w, 0, 1, 0.1, 0.0, 0.1, 0.1, -1e7, 1e7, 0, &id));
  EXPECT(BRC_INVALID_ARGUMENT, brc_world_add_bond(w, 0, 1, 0.1, 0.0, 0.1, 0.1, 1e7, NAN, 0, &id));
  EXPECT(BRC_INVALID_ARGUMENT, brc_world_add_bond(w, 0, 1, 0.1, 0.1, 0.1, 0.1, 1e7, 1e7, 0, &id)); /* zero length */
  EXPECT(BRC_INVALID_HANDLE, brc_world_add_bond(NULL, 0, 1, 0.1, 0.0, 0.1, 0.1, 1e7, 1e7, 0, &id));

  /* walls */
  EXPECT(BRC_INVALID_ARGUMENT, brc_world_add_box_walls(w, 1.0, 0.0, 0.0, 1.0, 0, NULL));
  EXPECT(BRC_INVALID_ARGUMENT, brc_world_add_box_walls(w, 0.0, 0.0, NAN, 1.0, 0, NULL));
  EXPECT(BRC_INVALID_ARGUMENT, brc_world_add_box_walls(w, 0.0, -INFINITY, 1.0, 1.0, 0, NULL));
  EXPECT(BRC_OUT_OF_RANGE, brc_world_add_box_walls(w, 0.0, 0.0, 1.0, 1.0, 2, NULL));
  EXPECT(BRC_INVALID_HANDLE, brc_world_add_box_walls(NULL, 0.0, 0.0, 1.0, 1.0, 0, NULL));
  EXPECT(BRC_OUT_OF_RANGE, brc_world_set_wall(w, 4, BRC_WALL_STRESS, 0.0, 1e5));
  EXPECT(BRC_OUT_OF_RANGE, brc_world_set_wall(w, -1, BRC_WALL_STRESS, 0.0, 1e5));
  EXPECT(BRC_INVALID_ARGUMENT, brc_world_set_wall(w, 0, 5, 0.0, 1e5));
  EXPECT(BRC_INVALID_ARGUMENT, brc_world_set_wall(w, 0, BRC_WALL_STRESS, NAN, 1e5));
  EXPECT(BRC_INVALID_ARGUMENT, brc_world_set_wall(w, 0, BRC_WALL_STRESS, 0.0, INFINITY));
  EXPECT(BRC_INVALID_HANDLE, brc_world_set_wall(NULL, 0, BRC_WALL_STRESS, 0.0, 1e5));
  EXPECT(BRC_OUT_OF_RANGE, brc_world_set_wall_servo(w, 4, 0.1, 1.0, 0.0));
  EXPECT(BRC_INVALID_ARGUMENT, brc_world_set_wall_servo(w, 0, 0.0, 1.0, 0.0));
  EXPECT(BRC_INVALID_ARGUMENT, brc_world_set_wall_servo(w, 0, 1.5, 1.0, 0.0));
  EXPECT(BRC_INVALID_ARGUMENT, brc_world_set_wall_servo(w, 0, 0.1, NAN, 0.0));
  EXPECT(BRC_INVALID_ARGUMENT, brc_world_set_wall_servo(w, 0, 0.1, 1.0, -1.0));
  EXPECT(BRC_INVALID_HANDLE, brc_world_set_wall_servo(NULL, 0, 0.1, 1.0, 0.0));

  /* nothing changed by any of the failures */
  EXPECT(BRC_OK, brc_world_get_counts(w, &c1));
  TRUE_(memcmp(&c0, &c1, sizeof c0) == 0);
  TRUE_(hash_of(w) == h0);

  /* and the successes do change it */
  EXPECT(BRC_OK, brc_world_add_base_particle_parts(w, parts, offsets, 2, &b, &first, &count));
  TRUE_(count == 2 && first == c0.bodies);
  EXPECT(BRC_OK, brc_world_get_counts(w, &c1));
  TRUE_(c1.bonds == c0.bonds + 1 && c1.base_particles == c0.base_particles + 1);
  EXPECT(BRC_OK, brc_world_add_bond(w, 0, 1, 0.1, 0.0, 0.1, 0.1, 1e7, 1e7, 0, &id));
  TRUE_(id == c1.bonds);
  EXPECT(BRC_OK, brc_world_set_wall(w, 2, BRC_WALL_STRESS, 0.0, 1e5));
  EXPECT(BRC_OK, brc_world_set_wall_servo(w, 2, 0.2, 0.5, 0.1));
  TRUE_(hash_of(w) != h0);
  EXPECT(BRC_OK, brc_world_destroy(w));
}

static void test_config_and_step(void) {
  brc_world* w = make_world();
  brc_config c;
  brc_time_step_check t;
  brc_step_stats st;
  uint64_t h0;
  EXPECT(BRC_INVALID_ARGUMENT, brc_world_get_config(w, NULL));
  EXPECT(BRC_INVALID_HANDLE, brc_world_get_config(NULL, &c));
  EXPECT(BRC_OK, brc_world_get_config(w, &c));
  TRUE_(c.dt == 1e-5 && c.gravity_y == -9.81);
  EXPECT(BRC_INVALID_ARGUMENT, brc_world_set_config(w, NULL));
  EXPECT(BRC_INVALID_HANDLE, brc_world_set_config(NULL, &c));
  c.dt = INFINITY;
  EXPECT(BRC_INVALID_ARGUMENT, brc_world_set_config(w, &c));
  c.dt = 1e-5;
  c.threads = -3;
  EXPECT(BRC_INVALID_ARGUMENT, brc_world_set_config(w, &c));
  c.threads = 2;
  c.cookie = 0;
  EXPECT(BRC_INVALID_ARGUMENT, brc_world_set_config(w, &c));
  EXPECT(BRC_OK, brc_world_get_config(w, &c));
  TRUE_(c.threads == 1);

  EXPECT(BRC_INVALID_ARGUMENT, brc_world_check_time_step(w, NULL));
  EXPECT(BRC_INVALID_HANDLE, brc_world_check_time_step(NULL, &t));
  EXPECT(BRC_OK, brc_world_check_time_step(w, &t));
  TRUE_(t.dt_critical > 0.0 && t.unsafe == 0 && t.body >= 0);

  h0 = hash_of(w);
  EXPECT(BRC_INVALID_ARGUMENT, brc_world_step(w, -1));
  EXPECT(BRC_INVALID_HANDLE, brc_world_step(NULL, 1));
  EXPECT(BRC_OK, brc_world_step(w, 0));
  TRUE_(hash_of(w) == h0);
  /* An unstable dt is refused, nothing stepped. */
  c.dt = 10.0 * t.dt_critical;
  EXPECT(BRC_OK, brc_world_set_config(w, &c));
  h0 = hash_of(w);
  EXPECT(BRC_STATE_ERROR, brc_world_step(w, 1));
  TRUE_(strstr(brc_last_error_message(), "critical") != NULL);
  TRUE_(hash_of(w) == h0);
  c.dt = 1e-5;
  EXPECT(BRC_OK, brc_world_set_config(w, &c));
  EXPECT(BRC_OK, brc_world_step(w, 10));
  EXPECT(BRC_INVALID_ARGUMENT, brc_world_get_step_stats(w, NULL));
  EXPECT(BRC_INVALID_HANDLE, brc_world_get_step_stats(NULL, &st));
  EXPECT(BRC_OK, brc_world_get_step_stats(w, &st));
  TRUE_(st.candidate_pairs >= 0);
  EXPECT(BRC_OK, brc_world_destroy(w));
}

static void test_getters(void) {
  brc_world* w = make_world();
  brc_counts c;
  int32_t n = -1, nf = -1;
  double small[1];
  int32_t ismall[1];
  double* xs;
  double* ys;
  int32_t* offs;
  brc_break_event ev[1];
  brc_wall_state walls[4];
  char hex[17];
  uint64_t h;
  EXPECT(BRC_OK, brc_world_step(w, 5));
  EXPECT(BRC_INVALID_ARGUMENT, brc_world_get_counts(w, NULL));
  EXPECT(BRC_OK, brc_world_get_counts(w, &c));
  TRUE_(c.bodies >= 3 && c.walls == 4 && c.step == 5 && c.materials == 1);

  /* bodies: count NULL, negative capacity, too small, size query, fill */
  EXPECT(BRC_INVALID_ARGUMENT, brc_world_get_bodies(w, 1, small, NULL, NULL, NULL, NULL, NULL, NULL, NULL, NULL, NULL));
  EXPECT(BRC_INVALID_ARGUMENT, brc_world_get_bodies(w, -1, small, NULL, NULL, NULL, NULL, NULL, NULL, NULL, NULL, &n));
  EXPECT(BRC_BUFFER_TOO_SMALL, brc_world_get_bodies(w, 1, small, NULL, NULL, NULL, NULL, NULL, NULL, NULL, NULL, &n));
  TRUE_(n == c.bodies);
  n = -1;
  EXPECT(BRC_BUFFER_TOO_SMALL, brc_world_get_bodies(w, 1, NULL, NULL, NULL, NULL, NULL, NULL, NULL, NULL, small, &n));
  TRUE_(n == c.bodies);
  n = -1;
  EXPECT(BRC_OK, brc_world_get_bodies(w, 0, NULL, NULL, NULL, NULL, NULL, NULL, NULL, NULL, NULL, &n));
  TRUE_(n == c.bodies);
  xs = (double*)malloc(sizeof(double) * (size_t)c.bodies);
  ys = (double*)malloc(sizeof(double) * (size_t)c.bodies);
  EXPECT(BRC_OK, brc_world_get_bodies(w, c.bodies, xs, ys, NULL, NULL, NULL, NULL, NULL, NULL, NULL, &n));
  TRUE_(fabs(xs[0] - 0.05) < 1e-3 && ys[0] < 0.05);
  EXPECT(BRC_INVALID_HANDLE, brc_world_get_bodies(NULL, 0, NULL, NULL, NULL, NULL, NULL, NULL, NULL, NULL, NULL, &n));

  EXPECT(BRC_INVALID_ARGUMENT, brc_world_get_body_properties(w, 0, NULL, NULL, NULL, NULL, NULL, NULL, NULL));
  EXPECT(BRC_INVALID_ARGUMENT, brc_world_get_body_properties(w, -5, NULL, NULL, NULL, NULL, NULL, NULL, &n));
  EXPECT(BRC_BUFFER_TOO_SMALL, brc_world_get_body_properties(w, 1, NULL, NULL, NULL, NULL, NULL, ismall, &n));
  EXPECT(BRC_INVALID_HANDLE, brc_world_get_body_properties(NULL, 0, NULL, NULL, NULL, NULL, NULL, NULL, &n));
  EXPECT(BRC_OK, brc_world_get_body_properties(w, c.bodies, xs, NULL, NULL, NULL, NULL, NULL, &n));
  TRUE_(fabs(xs[0] - 2500.0 * 0.01) < 1e-9); /* mass of the 0.1 m square */

  EXPECT(BRC_INVALID_ARGUMENT, brc_world_get_vertex_offsets(w, 0, NULL, NULL));
  EXPECT(BRC_INVALID_ARGUMENT, brc_world_get_vertex_offsets(w, -1, ismall, &n));
  EXPECT(BRC_BUFFER_TOO_SMALL, brc_world_get_vertex_offsets(w, 1, ismall, &n));
  TRUE_(n == c.bodies + 1);
  EXPECT(BRC_INVALID_HANDLE, brc_world_get_vertex_offsets(NULL, 0, NULL, &n));
  offs = (int32_t*)malloc(sizeof(int32_t) * (size_t)(c.bodies + 1));
  EXPECT(BRC_OK, brc_world_get_vertex_offsets(w, c.bodies + 1, offs, &n));
  TRUE_(offs[0] == 0 && offs[1] == 4 && offs[c.bodies] == c.vertices);

  EXPECT(BRC_INVALID_ARGUMENT, brc_world_get_vertices(w, 0, NULL, NULL));
  EXPECT(BRC_INVALID_ARGUMENT, brc_world_get_vertices(w, -2, small, &n));
  EXPECT(BRC_BUFFER_TOO_SMALL, brc_world_get_vertices(w, 0, small, &n));
  TRUE_(n == c.vertices);
  EXPECT(BRC_INVALID_HANDLE, brc_world_get_vertices(NULL, 0, NULL, &n));

  EXPECT(BRC_INVALID_ARGUMENT, brc_world_get_contacts(w, 0, NULL, NULL, NULL, NULL, NULL, NULL, NULL, NULL, NULL, NULL, NULL));
  EXPECT(BRC_INVALID_ARGUMENT, brc_world_get_contacts(w, -1, NULL, NULL, NULL, NULL, NULL, NULL, NULL, NULL, NULL, NULL, &n));
  EXPECT(BRC_INVALID_HANDLE, brc_world_get_contacts(NULL, 0, NULL, NULL, NULL, NULL, NULL, NULL, NULL, NULL, NULL, NULL, &n));
  EXPECT(BRC_OK, brc_world_get_contacts(w, 0, NULL, NULL, NULL, NULL, NULL, NULL, NULL, NULL, NULL, NULL, &n));
  TRUE_(n == c.contacts);

  EXPECT(BRC_INVALID_ARGUMENT, brc_world_get_wall_contacts(w, 0, NULL, NULL, NULL, NULL, NULL, NULL, NULL, NULL, NULL, NULL, NULL));
  EXPECT(BRC_INVALID_ARGUMENT, brc_world_get_wall_contacts(w, -1, NULL, NULL, NULL, NULL, NULL, NULL, NULL, NULL, NULL, NULL, &n));
  EXPECT(BRC_INVALID_HANDLE, brc_world_get_wall_contacts(NULL, 0, NULL, NULL, NULL, NULL, NULL, NULL, NULL, NULL, NULL, NULL, &n));
  EXPECT(BRC_OK, brc_world_get_wall_contacts(w, 0, NULL, NULL, NULL, NULL, NULL, NULL, NULL, NULL, NULL, NULL, &n));
  TRUE_(n == c.wall_contacts);

  EXPECT(BRC_INVALID_ARGUMENT, brc_world_get_bonds(w, 0, NULL, NULL, NULL, NULL, NULL, NULL, NULL, NULL, NULL));
  EXPECT(BRC_INVALID_ARGUMENT, brc_world_get_bonds(w, -1, NULL, NULL, NULL, NULL, NULL, NULL, NULL, NULL, &n));
  EXPECT(BRC_INVALID_HANDLE, brc_world_get_bonds(NULL, 0, NULL, NULL, NULL, NULL, NULL, NULL, NULL, NULL, &n));
  if (c.bonds > 0) {
    EXPECT(BRC_BUFFER_TOO_SMALL, brc_world_get_bonds(w, 0, NULL, NULL, NULL, ismall, NULL, NULL, NULL, NULL, &n));
    TRUE_(n == c.bonds);
  }

  EXPECT(BRC_INVALID_ARGUMENT, brc_world_get_break_events(w, 0, 0, NULL, NULL));
  EXPECT(BRC_INVALID_ARGUMENT, brc_world_get_break_events(w, 0, -1, ev, &n));
  EXPECT(BRC_OUT_OF_RANGE, brc_world_get_break_events(w, -1, 1, ev, &n));
  EXPECT(BRC_OUT_OF_RANGE, brc_world_get_break_events(w, c.break_events + 1, 1, ev, &n));
  EXPECT(BRC_INVALID_HANDLE, brc_world_get_break_events(NULL, 0, 1, ev, &n));
  EXPECT(BRC_OK, brc_world_get_break_events(w, c.break_events, 1, ev, &n));
  TRUE_(n == 0);

  EXPECT(BRC_INVALID_ARGUMENT, brc_world_get_walls(w, 4, walls, NULL));
  EXPECT(BRC_INVALID_ARGUMENT, brc_world_get_walls(w, -4, walls, &n));
  EXPECT(BRC_BUFFER_TOO_SMALL, brc_world_get_walls(w, 3, walls, &n));
  TRUE_(n == 4);
  EXPECT(BRC_INVALID_HANDLE, brc_world_get_walls(NULL, 4, walls, &n));
  EXPECT(BRC_OK, brc_world_get_walls(w, 4, walls, &n));
  TRUE_(walls[0].normal_y == 1.0 && walls[0].offset == -1.0 && walls[0].length == 2.0);

  EXPECT(BRC_INVALID_ARGUMENT, brc_world_get_fragments(w, 0, NULL, NULL, &nf));
  EXPECT(BRC_INVALID_ARGUMENT, brc_world_get_fragments(w, -1, ismall, &n, &nf));
  EXPECT(BRC_BUFFER_TOO_SMALL, brc_world_get_fragments(w, 1, ismall, &n, &nf));
  EXPECT(BRC_INVALID_HANDLE, brc_world_get_fragments(NULL, 0, NULL, &n, &nf));
  EXPECT(BRC_OK, brc_world_get_fragments(w, 0, NULL, &n, &nf));
  TRUE_(n == c.bodies && nf == 3); /* two squares + one intact base particle */

  EXPECT(BRC_INVALID_ARGUMENT, brc_world_state_hash(w, NULL));
  EXPECT(BRC_INVALID_HANDLE, brc_world_state_hash(NULL, &h));
  EXPECT(BRC_INVALID_ARGUMENT, brc_world_state_hash_hex(w, NULL, 17));
  EXPECT(BRC_INVALID_ARGUMENT, brc_world_state_hash_hex(w, hex, -1));
  EXPECT(BRC_BUFFER_TOO_SMALL, brc_world_state_hash_hex(w, hex, 16));
  EXPECT(BRC_INVALID_HANDLE, brc_world_state_hash_hex(NULL, hex, 17));
  EXPECT(BRC_OK, brc_world_state_hash_hex(w, hex, 17));
  EXPECT(BRC_OK, brc_world_state_hash(w, &h));
  {
    char want[17];
    snprintf(want, sizeof want, "%016llx", (unsigned long long)h);
    TRUE_(strcmp(want, hex) == 0);
  }
  free(xs);
  free(ys);
  free(offs);
  EXPECT(BRC_OK, brc_world_destroy(w));
}

static void test_setters(void) {
  brc_world* w = make_world();
  const double x[2] = {0.3, 0.4}, bad[2] = {0.3, NAN}, inf[2] = {INFINITY, 0.0};
  double got[2];
  int32_t n;
  uint64_t h0 = hash_of(w);
  EXPECT(BRC_INVALID_ARGUMENT, brc_world_set_positions(w, 0, -1, x, NULL, NULL));
  EXPECT(BRC_OUT_OF_RANGE, brc_world_set_positions(w, -1, 1, x, NULL, NULL));
  EXPECT(BRC_OUT_OF_RANGE, brc_world_set_positions(w, 0, 1000, x, NULL, NULL));
  EXPECT(BRC_INVALID_ARGUMENT, brc_world_set_positions(w, 0, 2, x, bad, NULL));
  EXPECT(BRC_INVALID_ARGUMENT, brc_world_set_positions(w, 0, 2, NULL, NULL, inf));
  EXPECT(BRC_INVALID_HANDLE, brc_world_set_positions(NULL, 0, 2, x, NULL, NULL));
  EXPECT(BRC_INVALID_ARGUMENT, brc_world_set_velocities(w, 0, -1, x, NULL, NULL));
  EXPECT(BRC_OUT_OF_RANGE, brc_world_set_velocities(w, 2147483000, 1000, x, NULL, NULL));
  EXPECT(BRC_INVALID_ARGUMENT, brc_world_set_velocities(w, 0, 2, bad, NULL, NULL));
  EXPECT(BRC_INVALID_ARGUMENT, brc_world_set_velocities(w, 0, 2, NULL, NULL, inf));
  EXPECT(BRC_INVALID_HANDLE, brc_world_set_velocities(NULL, 0, 2, x, NULL, NULL));
  TRUE_(hash_of(w) == h0);
  EXPECT(BRC_OK, brc_world_set_positions(w, 0, 0, NULL, NULL, NULL));
  EXPECT(BRC_OK, brc_world_set_positions(w, 0, 2, x, NULL, NULL));
  EXPECT(BRC_OK, brc_world_set_velocities(w, 0, 2, NULL, x, NULL));
  EXPECT(BRC_OK, brc_world_get_bodies(w, 2 > 0 ? 100 : 0, NULL, NULL, NULL, NULL, NULL, NULL, NULL, NULL, NULL, &n));
  EXPECT(BRC_BUFFER_TOO_SMALL, brc_world_get_bodies(w, 2, got, NULL, NULL, NULL, NULL, NULL, NULL, NULL, NULL, &n));
  TRUE_(hash_of(w) != h0);
  EXPECT(BRC_OK, brc_world_destroy(w));
}

static void test_checkpoints(void) {
  brc_world* w = make_world();
  brc_world* v = make_world();
  uint64_t saved, h;
  int64_t size = -1;
  uint8_t* image;
  FILE* f;
  const char* path = "capi_errors_test.brc";
  const char* junk = "capi_errors_junk.brc";
  EXPECT(BRC_OK, brc_world_step(w, 20));
  saved = hash_of(w);
  EXPECT(BRC_INVALID_ARGUMENT, brc_world_save_checkpoint(w, NULL));
  EXPECT(BRC_INVALID_ARGUMENT, brc_world_save_checkpoint(w, ""));
  EXPECT(BRC_FILE_ERROR, brc_world_save_checkpoint(w, "/nonexistent-dir/x/y.brc"));
  EXPECT(BRC_INVALID_HANDLE, brc_world_save_checkpoint(NULL, path));
  EXPECT(BRC_OK, brc_world_save_checkpoint(w, path));
  EXPECT(BRC_OK, brc_world_step(w, 20));
  TRUE_(hash_of(w) != saved);
  /* Rejected files leave the world unchanged. */
  h = hash_of(w);
  EXPECT(BRC_INVALID_ARGUMENT, brc_world_load_checkpoint(w, NULL));
  EXPECT(BRC_INVALID_ARGUMENT, brc_world_load_checkpoint(w, ""));
  EXPECT(BRC_FILE_ERROR, brc_world_load_checkpoint(w, "/nonexistent-dir/none.brc"));
  f = fopen(junk, "wb");
  fputs("BRECCIA not a checkpoint at all, just text", f);
  fclose(f);
  EXPECT(BRC_FILE_ERROR, brc_world_load_checkpoint(w, junk));
  TRUE_(strstr(brc_last_error_message(), junk) != NULL);
  EXPECT(BRC_INVALID_HANDLE, brc_world_load_checkpoint(NULL, path));
  TRUE_(hash_of(w) == h);
  /* A good file restores the saved state, into another world too. */
  EXPECT(BRC_OK, brc_world_load_checkpoint(w, path));
  TRUE_(hash_of(w) == saved);
  EXPECT(BRC_OK, brc_world_load_checkpoint(v, path));
  TRUE_(hash_of(v) == saved);
  EXPECT(BRC_OK, brc_world_step(w, 20));
  EXPECT(BRC_OK, brc_world_step(v, 20));
  TRUE_(hash_of(v) == hash_of(w));

  /* buffers */
  EXPECT(BRC_INVALID_ARGUMENT, brc_world_save_checkpoint_buffer(w, NULL, 0, NULL));
  EXPECT(BRC_INVALID_ARGUMENT, brc_world_save_checkpoint_buffer(w, NULL, -1, &size));
  EXPECT(BRC_INVALID_HANDLE, brc_world_save_checkpoint_buffer(NULL, NULL, 0, &size));
  EXPECT(BRC_OK, brc_world_save_checkpoint_buffer(w, NULL, 0, &size));
  TRUE_(size > 128);
  image = (uint8_t*)malloc((size_t)size);
  EXPECT(BRC_BUFFER_TOO_SMALL, brc_world_save_checkpoint_buffer(w, image, size - 1, &size));
  EXPECT(BRC_OK, brc_world_save_checkpoint_buffer(w, image, size, &size));
  saved = hash_of(w);
  EXPECT(BRC_OK, brc_world_step(v, 3));
  h = hash_of(v);
  EXPECT(BRC_INVALID_ARGUMENT, brc_world_load_checkpoint_buffer(v, NULL, size));
  EXPECT(BRC_INVALID_ARGUMENT, brc_world_load_checkpoint_buffer(v, image, -1));
  EXPECT(BRC_FILE_ERROR, brc_world_load_checkpoint_buffer(v, image, size - 1));
  EXPECT(BRC_FILE_ERROR, brc_world_load_checkpoint_buffer(v, image, 0));
  image[size / 2] ^= 0x40; /* corrupt the payload */
  EXPECT(BRC_FILE_ERROR, brc_world_load_checkpoint_buffer(v, image, size));
  image[size / 2] ^= 0x40;
  EXPECT(BRC_INVALID_HANDLE, brc_world_load_checkpoint_buffer(NULL, image, size));
  TRUE_(hash_of(v) == h);
  EXPECT(BRC_OK, brc_world_load_checkpoint_buffer(v, image, size));
  TRUE_(hash_of(v) == saved);
  free(image);
  remove(path);
  remove(junk);
  EXPECT(BRC_OK, brc_world_destroy(w));
  EXPECT(BRC_OK, brc_world_destroy(v));
}

static void test_records(void) {
  brc_world* w = make_world();
  brc_record_def def, bad;
  brc_replay_result res;
  int32_t active = -1, id;
  const char* path = "capi_errors_test.brr";
  const double v[2] = {0.5, -0.25};
  double sq[8];
  int64_t size = 0;
  uint8_t* image;
  int k;
  FILE* f;
  long len;
  EXPECT(BRC_INVALID_ARGUMENT, brc_record_def_default(NULL));
  EXPECT(BRC_OK, brc_record_def_default(&def));
  TRUE_(def.hash_every == 100);
  def.hash_every = 7;
  def.checkpoint_every = 25;
  memset(&bad, 0, sizeof bad);
  EXPECT(BRC_INVALID_HANDLE, brc_record_start(NULL, path, &def));
  EXPECT(BRC_INVALID_ARGUMENT, brc_record_start(w, NULL, &def));
  EXPECT(BRC_INVALID_ARGUMENT, brc_record_start(w, "", &def));
  EXPECT(BRC_INVALID_ARGUMENT, brc_record_start(w, path, NULL));
  EXPECT(BRC_INVALID_ARGUMENT, brc_record_start(w, path, &bad));
  def.hash_every = -1;
  EXPECT(BRC_INVALID_ARGUMENT, brc_record_start(w, path, &def));
  def.hash_every = 7;
  EXPECT(BRC_FILE_ERROR, brc_record_start(w, "/nonexistent-dir/r.brr", &def));
  EXPECT(BRC_INVALID_ARGUMENT, brc_record_active(w, NULL));
  EXPECT(BRC_INVALID_HANDLE, brc_record_active(NULL, &active));
  EXPECT(BRC_OK, brc_record_active(w, &active));
  TRUE_(active == 0);
  EXPECT(BRC_INVALID_HANDLE, brc_record_stop(NULL));
  EXPECT(BRC_STATE_ERROR, brc_record_stop(w));

  EXPECT(BRC_OK, brc_world_save_checkpoint_buffer(w, NULL, 0, &size));
  image = (uint8_t*)malloc((size_t)size);
  EXPECT(BRC_OK, brc_world_save_checkpoint_buffer(w, image, size, &size));
  EXPECT(BRC_OK, brc_record_start(w, path, &def));
  EXPECT(BRC_STATE_ERROR, brc_record_start(w, path, &def));
  EXPECT(BRC_OK, brc_record_active(w, &active));
  TRUE_(active == 1);
  /* Every kind of journalled call, between steps in odd batches. */
  EXPECT(BRC_OK, brc_world_step(w, 3));
  for (k = 0; k < 8; ++k) sq[k] = kSquare[k] + (k % 2 == 0 ? -0.4 : -0.6);
  EXPECT(BRC_OK, brc_world_add_polygon(w, sq, 4, 0, &id));
  EXPECT(BRC_OK, brc_world_set_velocities(w, id, 1, &v[0], &v[1], NULL));
  EXPECT(BRC_OK, brc_world_step(w, 11));
  EXPECT(BRC_OK, brc_world_set_wall(w, 2, BRC_WALL_STRESS, 0.0, 1e4));
  EXPECT(BRC_OK, brc_world_set_wall_servo(w, 2, 0.2, 0.5, 0.1));
  EXPECT(BRC_OK, brc_world_set_positions(w, 0, 1, NULL, NULL, &v[0]));
  EXPECT(BRC_OK, brc_world_step(w, 30));
  {
    brc_material_def m;
    brc_config c;
    brc_bond_strength_def bs;
    brc_base_particle_def b;
    const double parts[16] = {0.5, 0.5, 0.6, 0.5, 0.6, 0.6, 0.5, 0.6, 0.6, 0.5, 0.7, 0.5, 0.7, 0.6, 0.6, 0.6};
    const int32_t offsets[3] = {0, 4, 8};
    int32_t first, count;
    EXPECT(BRC_OK, brc_material_def_default(&m));
    m.kn = 1e7;
    EXPECT(BRC_OK, brc_world_add_material(w, &m, &id));
    EXPECT(BRC_OK, brc_bond_strength_def_default(&bs));
    EXPECT(BRC_OK, brc_world_add_bond_strength(w, &bs, &id));
    EXPECT(BRC_OK, brc_base_particle_def_default(&b));
    EXPECT(BRC_OK, brc_world_add_base_particle_parts(w, parts, offsets, 2, &b, &first, &count));
    EXPECT(BRC_OK, brc_world_add_bond(w, 0, 1, 0.1, 0.0, 0.1, 0.1, 1e7, 1e7, 0, &id));
    EXPECT(BRC_OK, brc_world_get_config(w, &c));
    c.damp_t = 2.0;
    EXPECT(BRC_OK, brc_world_set_config(w, &c));
  }
  EXPECT(BRC_OK, brc_world_step(w, 20));
  /* A record goes forward only: the image of step 0 is refused, one of a later step is journalled. */
  EXPECT(BRC_STATE_ERROR, brc_world_load_checkpoint_buffer(w, image, size));
  free(image);
  {
    brc_world* ahead = make_world();
    EXPECT(BRC_OK, brc_world_step(ahead, 100));
    EXPECT(BRC_OK, brc_world_save_checkpoint_buffer(ahead, NULL, 0, &size));
    image = (uint8_t*)malloc((size_t)size);
    EXPECT(BRC_OK, brc_world_save_checkpoint_buffer(ahead, image, size, &size));
    EXPECT(BRC_OK, brc_world_load_checkpoint_buffer(w, image, size));
    free(image);
    EXPECT(BRC_OK, brc_world_destroy(ahead));
  }
  EXPECT(BRC_OK, brc_world_add_box_walls(w, -2.0, -2.0, 2.0, 2.0, 0, &id));
  EXPECT(BRC_OK, brc_world_step(w, 9));
  EXPECT(BRC_OK, brc_record_stop(w));
  EXPECT(BRC_STATE_ERROR, brc_record_stop(w));

  EXPECT(BRC_INVALID_ARGUMENT, brc_replay(NULL, 0, &res));
  EXPECT(BRC_INVALID_ARGUMENT, brc_replay("", 0, &res));
  EXPECT(BRC_INVALID_ARGUMENT, brc_replay(path, -1, &res));
  EXPECT(BRC_FILE_ERROR, brc_replay("/nonexistent-dir/none.brr", 0, &res));
  EXPECT(BRC_FILE_ERROR, brc_replay(path, 99, &res));
  EXPECT(BRC_OK, brc_replay(path, 0, NULL));
  memset(&res, 0, sizeof res);
  EXPECT(BRC_OK, brc_replay(path, 0, &res));
  TRUE_(res.identical == 1 && res.diverged == 0);
  TRUE_(res.hashes_checked >= 10 && res.calls_applied >= 12 && res.end_step == 109);
  TRUE_(strstr(res.summary, "bit-identical") != NULL);
  EXPECT(BRC_OK, brc_replay(path, 1, &res)); /* from the first embedded checkpoint */
  TRUE_(res.identical == 1 && res.start_step == 25);

  /* A truncated record: the complete chunks are still verified. */
  f = fopen(path, "rb+");
  fseek(f, 0, SEEK_END);
  len = ftell(f);
  fclose(f);
  TRUE_(len > 0);
  TRUE_(truncate_file(path, len - 5) == 0);
  EXPECT(BRC_OK, brc_replay(path, 0, &res));
  TRUE_(strstr(res.summary, "bad tail") != NULL);
  /* ...but it is not the whole run: not identical, and the summary says so. */
  TRUE_(res.identical == 0 && res.diverged == 0);
  TRUE_(strstr(res.summary, "record not closed") != NULL);
  remove(path);
  EXPECT(BRC_OK, brc_world_destroy(w));
}

static const char* kSmallScenario =
    "name = \"tiny\"\n"
    "[campaign]\nseries = [\"A\", \"B\"]\nsigma3_mpa = [1.0, 2.0]\nstages = [\"compaction\", \"shear\"]\n"
    "[generation]\ncount = 12\nseed = 5\n"
    "[compaction]\nmin_steps = 100\nmax_steps = 400\ntolerance = 0.1\nbalance = 0.2\n"
    "[shear]\nstrain_rate = 1.0\nfinal_strain = 0.01\n";

static void test_protocol(const char* scenario_path) {
  brc_scenario* sc = NULL;
  brc_scenario* dead;
  brc_scenario_info info;
  brc_world* t = NULL;
  brc_world* u = NULL;
  brc_world* low = make_world();
  brc_protocol_status st;
  brc_sample smp;
  int32_t series = 0, len = -1;
  double sigma3 = 0.0;
  int64_t steps = -1, size = 0;
  uint8_t* image;
  char line[2048], tiny[4];
  uint64_t h_ref;

  EXPECT(BRC_INVALID_ARGUMENT, brc_scenario_load_string(NULL, &sc));
  EXPECT(BRC_INVALID_ARGUMENT, brc_scenario_load_string(kSmallScenario, NULL));
  EXPECT(BRC_INVALID_ARGUMENT, brc_scenario_load_string("name = 3\n[generation]\ncount = -5\n", &sc));
  TRUE_(sc == NULL);
  EXPECT(BRC_INVALID_ARGUMENT, brc_scenario_load_string("[generation]\nno_such_key = 1\n", &sc));
  TRUE_(strstr(brc_last_error_message(), "no_such_key") != NULL);
  EXPECT(BRC_INVALID_ARGUMENT, brc_scenario_load_string("this is [not toml", &sc));
  EXPECT(BRC_INVALID_ARGUMENT, brc_scenario_load_file(NULL, &sc));
  EXPECT(BRC_INVALID_ARGUMENT, brc_scenario_load_file("", &sc));
  EXPECT(BRC_INVALID_ARGUMENT, brc_scenario_load_file("x.toml", NULL));
  EXPECT(BRC_FILE_ERROR, brc_scenario_load_file("/nonexistent-dir/s.toml", &sc));
  if (scenario_path) {
    EXPECT(BRC_OK, brc_scenario_load_file(scenario_path, &sc));
    EXPECT(BRC_OK, brc_scenario_destroy(sc));
  }
  EXPECT(BRC_INVALID_ARGUMENT, brc_scenario_paper(2, &sc));
  EXPECT(BRC_INVALID_ARGUMENT, brc_scenario_paper(1, NULL));
  EXPECT(BRC_OK, brc_scenario_paper(0, &sc));
  EXPECT(BRC_OK, brc_scenario_get_info(sc, &info));
  TRUE_(info.tests == 12 && info.shear == 1 && strcmp(info.name, "paper") == 0);
  EXPECT(BRC_OK, brc_scenario_destroy(sc));
  dead = sc;
  EXPECT(BRC_INVALID_HANDLE, brc_scenario_destroy(dead));
  TRUE_(brc_scenario_is_valid(dead) == 0 && brc_scenario_is_valid(NULL) == 0);
  EXPECT(BRC_INVALID_HANDLE, brc_scenario_destroy(NULL));
  EXPECT(BRC_INVALID_HANDLE, brc_scenario_get_info(dead, &info));
  EXPECT(BRC_INVALID_HANDLE, brc_scenario_get_test(dead, 0, &series, &sigma3));
  EXPECT(BRC_INVALID_HANDLE, brc_world_create_test(dead, 0, 1, &t));
  TRUE_(t == NULL);

  EXPECT(BRC_OK, brc_scenario_load_string(kSmallScenario, &sc));
  EXPECT(BRC_INVALID_ARGUMENT, brc_scenario_get_info(sc, NULL));
  EXPECT(BRC_OK, brc_scenario_get_info(sc, &info));
  TRUE_(info.tests == 4 && strcmp(info.name, "tiny") == 0);
  EXPECT(BRC_OUT_OF_RANGE, brc_scenario_get_test(sc, 4, &series, &sigma3));
  EXPECT(BRC_OUT_OF_RANGE, brc_scenario_get_test(sc, -1, &series, &sigma3));
  EXPECT(BRC_OK, brc_scenario_get_test(sc, 3, &series, &sigma3));
  TRUE_(series == 'B' && sigma3 == 2.0e6);
  EXPECT(BRC_OK, brc_scenario_get_test(sc, 1, NULL, NULL));
  EXPECT(BRC_INVALID_ARGUMENT, brc_world_create_test(sc, 0, 1, NULL));
  EXPECT(BRC_OUT_OF_RANGE, brc_world_create_test(sc, 9, 1, &t));
  EXPECT(BRC_INVALID_ARGUMENT, brc_world_create_test(sc, 0, 0, &t));
  EXPECT(BRC_INVALID_ARGUMENT, brc_world_create_test(sc, 0, -2, &t));
  EXPECT(BRC_INVALID_ARGUMENT, brc_world_create_test_abi(BRC_ABI_VERSION + 1, sc, 0, 1, &t));
  TRUE_(brc_scenario_is_valid(sc) == 1);
  TRUE_(t == NULL);
  EXPECT(BRC_OK, brc_world_create_test(sc, 2, 1, &t));
  EXPECT(BRC_OK, brc_world_create_test(sc, 2, 2, &u));
  EXPECT(BRC_OK, brc_scenario_destroy(sc));

  /* protocol functions on a low-level world, and bad arguments */
  EXPECT(BRC_STATE_ERROR, brc_world_get_protocol_status(low, &st));
  EXPECT(BRC_STATE_ERROR, brc_world_run_stage(low, 10, &steps));
  EXPECT(BRC_STATE_ERROR, brc_world_get_sample(low, &smp));
  EXPECT(BRC_STATE_ERROR, brc_world_get_sample_csv(low, line, (int32_t)sizeof line, &len));
  EXPECT(BRC_INVALID_ARGUMENT, brc_world_get_protocol_status(t, NULL));
  EXPECT(BRC_INVALID_HANDLE, brc_world_get_protocol_status(NULL, &st));
  EXPECT(BRC_INVALID_ARGUMENT, brc_world_run_stage(t, -1, &steps));
  EXPECT(BRC_INVALID_HANDLE, brc_world_run_stage(NULL, 1, &steps));
  EXPECT(BRC_INVALID_ARGUMENT, brc_world_get_sample(t, NULL));
  EXPECT(BRC_INVALID_HANDLE, brc_world_get_sample(NULL, &smp));
  EXPECT(BRC_INVALID_ARGUMENT, brc_world_get_sample_csv(t, line, (int32_t)sizeof line, NULL));
  EXPECT(BRC_INVALID_ARGUMENT, brc_world_get_sample_csv(t, line, -1, &len));
  EXPECT(BRC_BUFFER_TOO_SMALL, brc_world_get_sample_csv(t, tiny, (int32_t)sizeof tiny, &len));
  TRUE_(len > 20);
  EXPECT(BRC_INVALID_HANDLE, brc_world_get_sample_csv(NULL, line, (int32_t)sizeof line, &len));
  EXPECT(BRC_INVALID_ARGUMENT, brc_sample_csv_header(line, (int32_t)sizeof line, NULL));
  EXPECT(BRC_INVALID_ARGUMENT, brc_sample_csv_header(line, -3, &len));
  EXPECT(BRC_BUFFER_TOO_SMALL, brc_sample_csv_header(tiny, (int32_t)sizeof tiny, &len));
  EXPECT(BRC_OK, brc_sample_csv_header(NULL, 0, &len));
  EXPECT(BRC_OK, brc_sample_csv_header(line, len + 1, &len));
  TRUE_(strncmp(line, "step,time_s,", 12) == 0 && (int32_t)strlen(line) == len);
  {
    brc_record_def rd;
    brc_base_particle_def b;
    int32_t id2;
    EXPECT(BRC_OK, brc_record_def_default(&rd));
    /* a protocol world is recorded like the CLI's --record */
    EXPECT(BRC_OK, brc_record_start(t, "protocol.brr", &rd));
    EXPECT(BRC_STATE_ERROR, brc_record_start(t, "protocol.brr", &rd));
    EXPECT(BRC_OK, brc_record_stop(t));
    EXPECT(BRC_OK, brc_base_particle_def_default(&b));
    EXPECT(BRC_STATE_ERROR, brc_world_add_polygon(t, kSquare, 4, 0, &id2));
    EXPECT(BRC_STATE_ERROR, brc_world_add_base_particle(t, kSquare, 4, &b, &id2, NULL));
    EXPECT(BRC_STATE_ERROR, brc_world_add_bond(t, 0, 1, 0.0, 0.0, 0.1, 0.0, 1e7, 1e7, 0, &id2));
    EXPECT(BRC_STATE_ERROR, brc_world_add_box_walls(t, -5.0, -5.0, 5.0, 5.0, 0, &id2));
  }

  /* stage by stage; the thread count does not change the bits */
  EXPECT(BRC_OK, brc_world_get_protocol_status(t, &st));
  TRUE_(st.stage == BRC_STAGE_COMPACTION && st.series == 'B' && st.sigma3 == 1.0e6 && st.shear == 1);
  EXPECT(BRC_OK, brc_world_run_stage(t, 50, &steps));
  TRUE_(steps == 50);
  EXPECT(BRC_OK, brc_world_step(u, 50));
  TRUE_(hash_of(t) == hash_of(u));
  /* a checkpoint of a protocol world resumes as one, here into a low-level handle */
  EXPECT(BRC_OK, brc_world_save_checkpoint_buffer(t, NULL, 0, &size));
  image = (uint8_t*)malloc((size_t)size);
  EXPECT(BRC_OK, brc_world_save_checkpoint_buffer(t, image, size, &size));
  EXPECT(BRC_OK, brc_world_load_checkpoint_buffer(low, image, size));
  free(image);
  EXPECT(BRC_OK, brc_world_get_protocol_status(low, &st));
  TRUE_(st.stage == BRC_STAGE_COMPACTION && st.stage_steps == 50);
  EXPECT(BRC_OK, brc_world_run_stage(t, 100000, &steps));
  EXPECT(BRC_OK, brc_world_get_protocol_status(t, &st));
  TRUE_(st.stage == BRC_STAGE_SHEAR);
  EXPECT(BRC_OK, brc_world_run_stage(t, 100000, &steps));
  EXPECT(BRC_OK, brc_world_get_protocol_status(t, &st));
  TRUE_(st.stage == BRC_STAGE_DONE && st.progress == 1.0 && st.axial_strain >= 0.01);
  EXPECT(BRC_OK, brc_world_run_stage(t, 10, &steps));
  TRUE_(steps == 0);
  h_ref = hash_of(t);
  EXPECT(BRC_OK, brc_world_step(t, 10)); /* a finished test does not move */
  TRUE_(hash_of(t) == h_ref);
  EXPECT(BRC_OK, brc_world_get_sample(t, &smp));
  TRUE_(smp.stage == BRC_STAGE_DONE || smp.stage == BRC_STAGE_SHEAR);
  TRUE_(smp.step > 0 && smp.axial_strain >= 0.01 && smp.z >= 0.0 && smp.area > 0.0);
  EXPECT(BRC_OK, brc_world_get_sample_csv(t, line, (int32_t)sizeof line, &len));
  TRUE_((int32_t)strlen(line) == len);
  /* the resumed copy, run to the end the same way, reaches the same state */
  EXPECT(BRC_OK, brc_world_run_stage(low, 100000, &steps));
  EXPECT(BRC_OK, brc_world_run_stage(low, 100000, &steps));
  TRUE_(hash_of(low) == h_ref);
  /* a low-level checkpoint turns it back into a low-level world */
  EXPECT(BRC_OK, brc_world_destroy(u));
  u = make_world();
  EXPECT(BRC_OK, brc_world_save_checkpoint_buffer(u, NULL, 0, &size));
  image = (uint8_t*)malloc((size_t)size);
  EXPECT(BRC_OK, brc_world_save_checkpoint_buffer(u, image, size, &size));
  EXPECT(BRC_OK, brc_world_load_checkpoint_buffer(low, image, size));
  free(image);
  EXPECT(BRC_STATE_ERROR, brc_world_get_protocol_status(low, &st));
  TRUE_(hash_of(low) == hash_of(u));
  EXPECT(BRC_OK, brc_world_destroy(t));
  EXPECT(BRC_OK, brc_world_destroy(u));
  EXPECT(BRC_OK, brc_world_destroy(low));
}

/* A crush: bad defs and handles refused, one small grain to its end. */
static const char* kCrushToml =
    "test = \"crush\"\n[crush]\ndiameters_m = [0.05]\ngrains = 2\n[material]\nkn = 2.0e8\nks = 2.0e8\n"
    "[series.B]\nsubparticles = [4, 4]\nlambda = 1.0\nsigma_t_mpa = 3.5\nsigma_c_mpa = 35.0\ncohesion_mpa = 7.5\n";

static void test_crush(void) {
  brc_scenario* sc = NULL;
  brc_crush_def def, raw;
  brc_crush_status st;
  brc_world* w = NULL;
  brc_world* low = make_world();
  double u[4], f[4], area[4];
  int32_t n = -1;
  int64_t steps = 0;
  memset(&raw, 0, sizeof raw);
  EXPECT(BRC_INVALID_ARGUMENT, brc_crush_def_default(NULL));
  EXPECT(BRC_OK, brc_crush_def_default(&def));
  EXPECT(BRC_OK, brc_scenario_load_string(kCrushToml, &sc));
  EXPECT(BRC_INVALID_ARGUMENT, brc_scenario_get_crush_def(sc, 0, NULL));
  EXPECT(BRC_OUT_OF_RANGE, brc_scenario_get_crush_def(sc, 2, &def));
  EXPECT(BRC_INVALID_HANDLE, brc_scenario_get_crush_def(NULL, 0, &def));
  EXPECT(BRC_OK, brc_scenario_get_crush_def(sc, 1, &def));
  TRUE_(def.diameter == 0.05 && def.grain_index == 1 && def.series == 'B');
  EXPECT(BRC_INVALID_ARGUMENT, brc_world_create_crush(sc, &raw, 1, &w));
  TRUE_(w == NULL && strstr(brc_last_error_message(), "brc_crush_def_default") != NULL);
  def.force_drop = NAN;
  EXPECT(BRC_INVALID_ARGUMENT, brc_world_create_crush(sc, &def, 1, &w));
  TRUE_(w == NULL && strstr(brc_last_error_message(), "def.force_drop") != NULL);
  def.force_drop = 0.3;
  def.series = 'A';
  EXPECT(BRC_INVALID_ARGUMENT, brc_world_create_crush(sc, &def, 1, &w));
  TRUE_(w == NULL && strstr(brc_last_error_message(), "breakage") != NULL);
  def.series = 0;
  EXPECT(BRC_INVALID_ARGUMENT, brc_world_create_crush(sc, &def, 1, NULL));
  EXPECT(BRC_INVALID_ARGUMENT, brc_world_create_crush(sc, NULL, 1, &w));
  EXPECT(BRC_INVALID_HANDLE, brc_world_create_crush(NULL, &def, 1, &w));
  EXPECT(BRC_INVALID_ARGUMENT, brc_world_create_crush_abi(BRC_ABI_VERSION + 1, sc, &def, 1, &w));
  EXPECT(BRC_STATE_ERROR, brc_world_get_crush_status(low, &st));
  EXPECT(BRC_STATE_ERROR, brc_world_get_crush_curve(low, 4, u, f, &n));
  EXPECT(BRC_INVALID_HANDLE, brc_world_get_crush_status(NULL, &st));
  EXPECT(BRC_INVALID_HANDLE, brc_world_get_fragment_sizes(NULL, 4, area, NULL, &n));
  EXPECT(BRC_OK, brc_world_get_fragment_sizes(low, 0, NULL, NULL, &n));
  TRUE_(n == 3); /* two lone polygons and the bonded particle */
  EXPECT(BRC_OK, brc_world_create_crush(sc, &def, 1, &w));
  EXPECT(BRC_INVALID_ARGUMENT, brc_world_get_crush_status(w, NULL));
  EXPECT(BRC_INVALID_ARGUMENT, brc_world_get_crush_curve(w, -1, u, f, &n));
  EXPECT(BRC_INVALID_ARGUMENT, brc_world_get_crush_curve(w, 4, u, f, NULL));
  EXPECT(BRC_OK, brc_world_run_stage(w, 100000000, &steps));
  EXPECT(BRC_OK, brc_world_get_crush_status(w, &st));
  TRUE_(st.done == 1 && st.steps == steps && st.peak_force > 0.0 && st.peak_stress == st.peak_force / 0.05);
  EXPECT(BRC_OK, brc_world_get_crush_curve(w, 0, NULL, NULL, &n));
  TRUE_(n > 4);
  EXPECT(BRC_BUFFER_TOO_SMALL, brc_world_get_crush_curve(w, 4, u, f, &n));
  EXPECT(BRC_BUFFER_TOO_SMALL, brc_world_get_fragment_sizes(w, 0, area, NULL, &n));
  TRUE_(n == st.fragments);
  {
    brc_protocol_status ps;
    EXPECT(BRC_STATE_ERROR, brc_world_get_protocol_status(w, &ps)); /* a crush world has its own status */
  }
  EXPECT(BRC_OK, brc_world_destroy(w));
  EXPECT(BRC_OK, brc_world_destroy(low));
  EXPECT(BRC_OK, brc_scenario_destroy(sc));
}

/* An oedometer: bad defs, stresses and handles refused, a few steps of one. */
static const char* kOedometerToml =
    "test = \"oedometer\"\n[campaign]\nseries = [\"B\"]\n[oedometer]\nstresses_mpa = [0.5, 1.0]\n"
    "[material]\nkn = 1.0e8\nks = 1.0e8\n[generation]\ncount = 12\nregion = \"box\"\n"
    "[series.B]\ndt_critical_fraction = 0.2\nsigma_t_mpa = 1.0\nsigma_c_mpa = 10.0\ncohesion_mpa = 2.0\n";

static void test_oedometer(void) {
  brc_scenario* sc = NULL;
  brc_oedometer_def def, raw;
  brc_oedometer_status st;
  brc_oedometer_stage rows[2];
  brc_world* w = NULL;
  brc_world* low = make_world();
  const double falls[2] = {1.0e6, 0.5e6};
  double s[4];
  int32_t n = -1;
  int64_t steps = 0;
  memset(&raw, 0, sizeof raw);
  EXPECT(BRC_INVALID_ARGUMENT, brc_oedometer_def_default(NULL));
  EXPECT(BRC_OK, brc_oedometer_def_default(&def));
  TRUE_(def.series == 'B' && def.tolerance == 0.01 && def.sieves == 24);
  EXPECT(BRC_OK, brc_scenario_load_string(kOedometerToml, &sc));
  EXPECT(BRC_INVALID_ARGUMENT, brc_scenario_get_oedometer_def(sc, 0, NULL));
  EXPECT(BRC_OUT_OF_RANGE, brc_scenario_get_oedometer_def(sc, 1, &def));
  EXPECT(BRC_INVALID_HANDLE, brc_scenario_get_oedometer_def(NULL, 0, &def));
  EXPECT(BRC_OK, brc_scenario_get_oedometer_def(sc, 0, &def));
  TRUE_(def.series == 'B' && def.seed_index == 0);
  EXPECT(BRC_OK, brc_scenario_get_oedometer_stresses(sc, 0, NULL, &n));
  TRUE_(n == 2);
  EXPECT(BRC_BUFFER_TOO_SMALL, brc_scenario_get_oedometer_stresses(sc, 1, s, &n));
  EXPECT(BRC_OK, brc_scenario_get_oedometer_stresses(sc, 4, s, &n));
  TRUE_(s[0] == 0.5e6 && s[1] == 1.0e6);
  EXPECT(BRC_INVALID_ARGUMENT, brc_world_create_oedometer(sc, &raw, NULL, 0, 1, &w));
  TRUE_(w == NULL && strstr(brc_last_error_message(), "brc_oedometer_def_default") != NULL);
  def.tolerance = NAN;
  EXPECT(BRC_INVALID_ARGUMENT, brc_world_create_oedometer(sc, &def, NULL, 0, 1, &w));
  TRUE_(w == NULL && strstr(brc_last_error_message(), "def.tolerance") != NULL);
  def.tolerance = 0.01;
  EXPECT(BRC_INVALID_ARGUMENT, brc_world_create_oedometer(sc, &def, falls, 2, 1, &w));
  TRUE_(w == NULL && strstr(brc_last_error_message(), "stresses must rise") != NULL);
  EXPECT(BRC_INVALID_ARGUMENT, brc_world_create_oedometer(sc, &def, NULL, 2, 1, &w));
  EXPECT(BRC_INVALID_ARGUMENT, brc_world_create_oedometer(sc, &def, NULL, 0, 1, NULL));
  EXPECT(BRC_INVALID_ARGUMENT, brc_world_create_oedometer(sc, NULL, NULL, 0, 1, &w));
  EXPECT(BRC_INVALID_HANDLE, brc_world_create_oedometer(NULL, &def, NULL, 0, 1, &w));
  EXPECT(BRC_INVALID_ARGUMENT, brc_world_create_oedometer_abi(BRC_ABI_VERSION + 1, sc, &def, NULL, 0, 1, &w));
  EXPECT(BRC_STATE_ERROR, brc_world_get_oedometer_status(low, &st));
  EXPECT(BRC_STATE_ERROR, brc_world_get_oedometer_stages(low, 2, rows, &n));
  EXPECT(BRC_INVALID_HANDLE, brc_world_get_oedometer_status(NULL, &st));
  EXPECT(BRC_OK, brc_world_create_oedometer(sc, &def, NULL, 0, 1, &w));
  EXPECT(BRC_INVALID_ARGUMENT, brc_world_get_oedometer_status(w, NULL));
  EXPECT(BRC_INVALID_ARGUMENT, brc_world_get_oedometer_stages(w, -1, rows, &n));
  EXPECT(BRC_INVALID_ARGUMENT, brc_world_get_oedometer_stages(w, 2, rows, NULL));
  EXPECT(BRC_OK, brc_world_run_stage(w, 50, &steps));
  EXPECT(BRC_OK, brc_world_get_oedometer_status(w, &st));
  TRUE_(steps == 50 && st.stage == 0 && st.stage_steps == 50 && st.stages == 3 && st.last_balanced == -1);
  TRUE_(st.target == 0.5e6 && st.void_ratio > 0.0 && st.series == 'B');
  EXPECT(BRC_OK, brc_world_get_oedometer_stages(w, 0, NULL, &n));
  TRUE_(n == 0);
  {
    brc_protocol_status ps;
    EXPECT(BRC_STATE_ERROR, brc_world_get_protocol_status(w, &ps)); /* an oedometer world has its own status */
  }
  EXPECT(BRC_OK, brc_world_destroy(w));
  EXPECT(BRC_OK, brc_world_destroy(low));
  EXPECT(BRC_OK, brc_scenario_destroy(sc));
}

/* The message is per thread: a failure on another thread leaves ours alone. */
static int g_thread_ok = 0;
static void* fail_on_other_thread(void* arg) {
  brc_status s = brc_world_step(NULL, 1);
  (void)arg;
  g_thread_ok = s == BRC_INVALID_HANDLE && strstr(brc_last_error_message(), "brc_world_step") != NULL;
  return NULL;
}

static void test_threads(void) {
  brc_world_def def;
  brc_world* w = NULL;
  pthread_t t;
  EXPECT(BRC_OK, brc_world_def_default(&def));
  def.config.dt = -1.0;
  EXPECT(BRC_INVALID_ARGUMENT, brc_world_create(&def, &w));
  TRUE_(pthread_create(&t, NULL, fail_on_other_thread, NULL) == 0);
  TRUE_(pthread_join(t, NULL) == 0);
  TRUE_(g_thread_ok == 1);
  TRUE_(strstr(brc_last_error_message(), "brc_world_create: config.dt") != NULL);
}

int main(int argc, char** argv) {
  test_versions();
  test_threads();
  test_defs();
  test_handles();
  test_build();
  test_config_and_step();
  test_getters();
  test_setters();
  test_checkpoints();
  test_records();
  test_protocol(argc > 1 ? argv[1] : NULL);
  test_crush();
  test_oedometer();
  printf("%d checks, %d failures\n", g_checks, g_failures);
  return g_failures == 0 ? 0 : 1;
}
