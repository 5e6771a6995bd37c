/*
 * breccia: 2D discrete-element simulation of breakable convex polygons.
 * The stable C API (C99). This is the only public header of the library;
 * docs/c-api.md is the tour, the rules below are the contract.
 *
 * Conventions (docs/c-api.md, "Rules"):
 *  - Every function returns a brc_status, except the few queries that cannot
 *    fail (brc_abi_version, brc_version_string, brc_status_name,
 *    brc_last_error_message, brc_world_is_valid, brc_scenario_is_valid),
 *    which return their value.
 *  - Handles are index + generation, not addresses: a destroyed handle is
 *    refused with BRC_INVALID_HANDLE always, even when a newer object took
 *    its memory (brc_world_is_valid asks without an error).
 *  - The creating calls (brc_world_create, brc_world_create_test,
 *    brc_world_create_crush, brc_world_create_oedometer) are inline
 *    wrappers passing the BRC_ABI_VERSION the caller was compiled with: a
 *    library of another ABI refuses them with BRC_INVALID_ARGUMENT.
 *  - On failure the message is kept per thread: brc_last_error_message().
 *    Each call that returns a status clears it on entry, so after a failure it
 *    describes that failure. No C++ exception, assert or abort crosses the API.
 *  - A function that fails changes nothing (world, outputs and journal are
 *    untouched), except where its comment says otherwise.
 *  - Real inputs must be finite and at most 1e100 in magnitude; positive
 *    quantities (densities, stiffnesses) at least 1e-100; dt in [1e-12, 1] s,
 *    |gravity| at most 1e6 m/s^2, vertex coordinates at most 1e15 m, and a
 *    body's mass and moment of inertia must be ordinary (normal) doubles.
 *  - Units are SI: m, s, kg, N (per unit thickness: the model is 2D with unit
 *    thickness, so a "force" is N/m and a stress is N/m^2 = Pa), rad.
 *  - Ids are 0-based int32_t; reals are double; booleans are int32_t 0/1.
 *  - Arrays are caller-allocated. A getter takes a capacity (elements, or
 *    vertices for interleaved x,y arrays) and returns the required count in
 *    *count: capacity < count gives BRC_BUFFER_TOO_SMALL and writes nothing
 *    else. Output array pointers may be NULL to skip that array; with every
 *    array NULL the call only reports *count (a size query).
 *  - Versions: a minor version adds functions, structs and enum values
 *    (0.2: single-grain crushing and oedometer compression), never changing what exists; the ABI
 *    version moves only when something existing changes (BRC_ABI_VERSION).
 *  - Def structs must be filled by their brc_*_def_default() function, which
 *    stamps a cookie that the consuming call checks: a def that was never
 *    initialised is refused with BRC_INVALID_ARGUMENT.
 *  - A brc_world is used by one thread at a time; different worlds may be
 *    used from different threads at once.
 */
#ifndef BRECCIA_BRECCIA_H
#define BRECCIA_BRECCIA_H

#include <stddef.h>
#include <stdint.h>

#if defined(_WIN32)
#define BRC_API
#elif defined(__GNUC__) || defined(__clang__)
#define BRC_API __attribute__((visibility("default")))
#else
#define BRC_API
#endif

#ifdef __cplusplus
extern "C" {
#endif

/* ---- versions -------------------------------------------------------------- */

/** Library version (semantic versioning). */
#define BRC_VERSION_MAJOR 0
#define BRC_VERSION_MINOR 2
#define BRC_VERSION_PATCH 0
/** ABI version: raised whenever a prototype, struct layout or enum value
 *  changes incompatibly (2: handles became index + generation tokens and the
 *  creators take the caller's ABI version; docs/c-api.md). It is also the
 *  SONAME suffix policy's witness. C and C++ callers are checked at their
 *  first world creation (the inline brc_world_create passes it); a binding
 *  compares it with brc_abi_version() at load and passes it to the _abi
 *  creators. */
#define BRC_ABI_VERSION 2

/* ---- status codes ---------------------------------------------------------- */

typedef enum brc_status {
  BRC_OK = 0,
  BRC_INVALID_ARGUMENT = 1, /**< a NULL pointer, NaN/inf, negative size, bad enum, invalid def or geometry */
  BRC_OUT_OF_RANGE = 2,     /**< an id (body, wall, material, ...) or index outside its range */
  BRC_BUFFER_TOO_SMALL = 3, /**< capacity below the required count (reported in *count) */
  BRC_INVALID_HANDLE = 4,   /**< the world pointer is NULL, destroyed, or was never created */
  BRC_FILE_ERROR = 5,       /**< a file could not be opened, read, written, or was rejected */
  BRC_STATE_ERROR = 6,      /**< the call is not valid in the current state (e.g. unsafe dt) */
  BRC_REPLAY_MISMATCH = 7,  /**< a replay diverged from its record */
  BRC_OUT_OF_MEMORY = 8,    /**< an allocation failed */
  BRC_INTERNAL_ERROR = 9    /**< a bug in breccia: please report the message */
} brc_status;

/* ---- enumerations (passed as int32_t) ------------------------------------------ */

/** SIMD level of the narrow phase; the bits of a run never depend on it. */
enum { BRC_SIMD_AUTO = 0, BRC_SIMD_SCALAR = 1, BRC_SIMD_AVX2 = 2, BRC_SIMD_AVX512 = 3 };
/** Contact force law (docs/model.md section 2). */
enum { BRC_LAW_AREA_DEPTH = 0, BRC_LAW_ENERGY_CONSERVING = 1 };
/** Wall control: prescribed velocity, or a servo towards a target stress. */
enum { BRC_WALL_VELOCITY = 0, BRC_WALL_STRESS = 1 };
/** Failure mode of a bond; BRC_BREAK_NONE while it is intact. */
enum { BRC_BREAK_NONE = 0, BRC_BREAK_TENSION = 1, BRC_BREAK_COMPRESSION = 2, BRC_BREAK_SHEAR = 3 };
/** Stage of a protocol world (a biaxial test: docs/model.md section 5). */
enum { BRC_STAGE_COMPACTION = 0, BRC_STAGE_SHEAR = 1, BRC_STAGE_DONE = 2 };
/** How brc_world_add_base_particle splits its polygon into bonded pieces. */
enum { BRC_SPLIT_NONE = 0, BRC_SPLIT_VORONOI = 1, BRC_SPLIT_CHORDS = 2 };
/** Why a crush ended (docs/model.md section 9); BRC_CRUSH_END_NONE while loading. */
enum { BRC_CRUSH_END_NONE = 0, BRC_CRUSH_END_FORCE_DROP = 1, BRC_CRUSH_END_MAX_DISPLACEMENT = 2, BRC_CRUSH_END_SPLIT = 3 };

/* ---- opaque handle ---------------------------------------------------------- */

/** A simulation world: bodies, bonds, contacts, walls, configuration, and an
 *  optional run record. Created by brc_world_create, freed by brc_world_destroy. */
typedef struct brc_world brc_world;

/** A parsed scenario: a campaign of biaxial tests, of crushes
 *  (test = "crush") or of oedometer tests (test = "oedometer"; docs/scenario.md).
 *  Created by brc_scenario_load_file/_string or brc_scenario_paper, freed by
 *  brc_scenario_destroy. Read-only once made: it may be shared by threads. */
typedef struct brc_scenario brc_scenario;

/* ---- structs ------------------------------------------------------------------
 * Layouts are part of the ABI: fields are only appended when BRC_ABI_VERSION
 * changes. `cookie` fields are stamped by the _default() functions; leave them. */

/** What the library was built with; filled by brc_build_info. */
typedef struct brc_build_info_t {
  int32_t abi_version;          /**< same as brc_abi_version() */
  int32_t version_major, version_minor, version_patch;
  int32_t simd_available;       /**< highest BRC_SIMD_* level that runs on this CPU */
  int32_t simd_selected;        /**< the level BRC_SIMD_AUTO resolves to */
  int32_t openmp;               /**< 1 when built with OpenMP threads */
  int32_t openmp_max_threads;   /**< omp_get_max_threads() (1 without OpenMP) */
  int32_t fast_math;            /**< 1 if built with fast-math (breaks determinism) */
  int32_t fma_contraction;      /**< 1 if a*b+c was observed fused at run time */
  int32_t deterministic;        /**< 1 when neither of the two above: bits are reproducible */
  int32_t sizeof_pointer;       /**< sizes in bytes, for bindings to check their layouts */
  int32_t sizeof_status;
  int32_t sizeof_build_info;
  int32_t sizeof_config;
  int32_t sizeof_world_def;
  int32_t sizeof_material_def;
  int32_t sizeof_bond_strength_def;
  int32_t sizeof_base_particle_def;
  int32_t sizeof_counts;
  int32_t sizeof_step_stats;
  int32_t sizeof_time_step_check;
  int32_t sizeof_break_event;
  int32_t sizeof_wall_state;
  int32_t sizeof_record_def;
  int32_t sizeof_replay_result;
  int32_t sizeof_scenario_info;
  int32_t sizeof_protocol_status;
  int32_t sizeof_sample;
  int32_t reserved;
  char compiler[64];            /**< compiler name and version, NUL-terminated */
} brc_build_info_t;

/** Settings of the time step (docs/model.md section 4). Part of the state:
 *  a checkpoint restores them. */
typedef struct brc_config {
  double dt;          /**< time step, s; in [1e-12, 1] (the one range of every entry) */
  double damp_t;      /**< translational mass-proportional damping, 1/s; >= 0 */
  double damp_r;      /**< rotational damping, 1/s; >= 0 */
  double gravity_x;   /**< m/s^2 */
  double gravity_y;   /**< m/s^2 */
  double skin;        /**< broad-phase skin, m; 0 = 0.2 x mean bounding radius */
  double dt_safety;   /**< dt above this fraction of the critical step warns; (0, 1] */
  int32_t contact_law;  /**< BRC_LAW_* */
  int32_t threads;      /**< OpenMP threads, 1..1024 (never changes the bits) */
  int32_t simd;         /**< BRC_SIMD_* (never changes the bits) */
  int32_t cookie;       /**< stamped by brc_world_def_default / brc_world_get_config */
} brc_config;

/** Parameters of a new world. */
typedef struct brc_world_def {
  brc_config config;
  uint64_t seed;            /**< seed of the world's random stream */
  int32_t refuse_unsafe_dt; /**< 1 (default): brc_world_step fails with BRC_STATE_ERROR
                                 when dt exceeds the critical time step */
  int32_t cookie;
} brc_world_def;

/** A contact material (docs/model.md section 2). */
typedef struct brc_material_def {
  double density;  /**< kg/m^3 (per unit thickness: mass = density x area); > 0 */
  double kn;       /**< normal contact stiffness, N/m; > 0 */
  double ks;       /**< shear contact stiffness, N/m; > 0 */
  double mu;       /**< Coulomb friction coefficient; >= 0 */
  int32_t cookie;
  int32_t reserved;
} brc_material_def;

/** Strength of the bond material (docs/model.md section 3), Pa. */
typedef struct brc_bond_strength_def {
  double sigma_t;   /**< tensile strength, Pa; > 0 */
  double sigma_c;   /**< compressive strength, Pa; > 0 */
  double cohesion;  /**< Coulomb intercept c, Pa; >= 0 */
  double mu_b;      /**< Coulomb coefficient; >= 0 */
  int32_t cookie;
  int32_t reserved;
} brc_bond_strength_def;

/** A breakable base particle: its pieces are bonded along every shared edge. */
typedef struct brc_base_particle_def {
  double lambda;             /**< bond-to-contact stiffness ratio: bond kn = lambda x material kn; > 0 */
  double min_edge_fraction;  /**< shared edges shorter than this x base diameter get no bond; [0, 1) */
  uint64_t seed;             /**< seed of the split (the same seed gives the same pieces) */
  int32_t material;          /**< material id */
  int32_t bond_strength;     /**< bond strength id */
  int32_t split;             /**< BRC_SPLIT_* (ignored by brc_world_add_base_particle_parts) */
  int32_t pieces;            /**< pieces wanted, 1..64 (fewer may result: see the function) */
  int32_t cookie;
  int32_t reserved;
} brc_base_particle_def;

/** Sizes of the state. */
typedef struct brc_counts {
  int64_t step;            /**< steps taken */
  double time;             /**< simulated time, s */
  int32_t bodies;          /**< rigid sub-particles */
  int32_t vertices;        /**< polygon vertices of all bodies */
  int32_t base_particles;  /**< base particles (a lone polygon is one) */
  int32_t bonds;           /**< bonds, intact or broken */
  int32_t bonds_intact;
  int32_t contacts;        /**< body-body contacts */
  int32_t wall_contacts;   /**< body-wall contacts */
  int32_t walls;
  int32_t break_events;
  int32_t materials;
  int32_t bond_strengths;
  int32_t reserved;
} brc_counts;

/** Diagnostics of the last step (not state). */
typedef struct brc_step_stats {
  int64_t candidate_pairs;
  int64_t bonds_broken;     /**< in the last step */
  double max_depth;         /**< m */
  double mean_depth;        /**< m, over touching contacts */
  double max_depth_rel;     /**< depth / equivalent diameter of the smaller body */
  double mean_depth_rel;
  int32_t rebuilt;          /**< 1 if the broad phase was rebuilt */
  int32_t reserved;
} brc_step_stats;

/** The critical time step of the current world (docs/model.md section 4). */
typedef struct brc_time_step_check {
  double dt;            /**< the configured step, s */
  double dt_critical;   /**< s (0 for an empty world) */
  double ratio;         /**< dt / dt_critical */
  int32_t body;         /**< the limiting body, -1 if none */
  int32_t rotational;   /**< 1 if limited by rotation */
  int32_t unsafe;       /**< 1 if ratio > 1: unstable */
  int32_t warn;         /**< 1 if ratio > dt_safety */
} brc_time_step_check;

/** One bond failure. */
typedef struct brc_break_event {
  int64_t step;
  double time;                 /**< s */
  int32_t bond, base, i, j;    /**< bond id, base particle id, its two bodies */
  int32_t mode;                /**< BRC_BREAK_* */
  int32_t reserved;
  double sigma_tension;        /**< max tensile stress at failure, Pa */
  double sigma_compression;    /**< max compressive stress, Pa */
  double tau;                  /**< shear stress, Pa */
  double sigma_n;              /**< mean normal stress (compression +), Pa */
} brc_break_event;

/** A wall: the half-plane dot(p, normal) <= offset is solid. */
typedef struct brc_wall_state {
  double normal_x, normal_y;  /**< unit, into the domain */
  double offset;              /**< m */
  double velocity;            /**< m/s along the normal (+ moves into the domain) */
  double target_stress;       /**< Pa (compression +), used in BRC_WALL_STRESS */
  double servo_alpha;         /**< fraction of the stress error closed per step */
  double max_speed;           /**< servo speed limit, m/s */
  double mu;                  /**< wall friction */
  double length;              /**< the length its stress is computed over, m */
  double force_n;             /**< normal force of the last step, N */
  double force_t;             /**< tangential force of the last step, N */
  double stress;              /**< force_n / length, Pa (compression +) */
  int32_t mode;               /**< BRC_WALL_* */
  int32_t material;
  int32_t contacts;           /**< bodies touching it in the last step */
  int32_t reserved;
} brc_wall_state;

/** Parameters of a run record (docs/file-formats.md, "Run record"). */
typedef struct brc_record_def {
  int64_t hash_every;        /**< steps between state-hash chunks; 0: none (default 100) */
  int64_t checkpoint_every;  /**< steps between full checkpoints; 0: none (default 10000) */
  int32_t cookie;
  int32_t reserved;
} brc_record_def;

/** What brc_replay found. */
typedef struct brc_replay_result {
  int32_t identical;            /**< 1: every recorded hash and checkpoint of a closed record
                                     reproduced, its final hash too (0 with diverged = 0 and
                                     BRC_OK: the record was not closed, or an old one was closed
                                     without a final hash; what it holds reproduced, see summary) */
  int32_t diverged;             /**< 1: a state differed (see divergent_step, array) */
  int32_t from_checkpoint;      /**< the embedded checkpoint replay started from */
  int32_t reserved;
  int64_t hashes_checked;       /**< hash and checkpoint chunks compared */
  int64_t checkpoints_checked;
  int64_t calls_applied;        /**< journalled calls re-executed */
  int64_t start_step, end_step;
  int64_t divergent_step;       /**< first recorded step whose state differs, -1 if none */
  int64_t index;                /**< first differing element of `array`, -1 if unknown */
  int64_t index_step;           /**< the step `index` was found at */
  uint64_t recorded_hash, replayed_hash;  /**< state hashes at divergent_step */
  double recorded_value, replayed_value;  /**< the element at `index` */
  char array[64];               /**< first state array whose hash differs ("bodies.x"...) */
  char summary[512];            /**< one line, as `breccia replay` prints it */
} brc_replay_result;

/** A scenario's campaign. */
typedef struct brc_scenario_info {
  int32_t tests;             /**< tests in the campaign: series x confining pressures
                                  (a crush campaign: sizes x grains; an oedometer
                                  campaign: series x samples) */
  int32_t shear;             /**< 1: the tests go on past compaction */
  int64_t checkpoint_every;  /**< steps between checkpoints the CLI writes (0: final only) */
  char name[64];             /**< the scenario's name, NUL-terminated (cut at 63 bytes) */
} brc_scenario_info;

/** Where a protocol world stands. */
typedef struct brc_protocol_status {
  int32_t stage;         /**< BRC_STAGE_* */
  int32_t series;        /**< 'A', 'B' or 'I' (B-inf): an ASCII code */
  int32_t shear;         /**< 1: the test goes on past compaction (else it ends there) */
  int32_t reserved;
  int64_t stage_steps;   /**< steps taken in the current stage */
  double sigma3;         /**< confining pressure, Pa */
  double progress;       /**< of the current stage, 0..1 */
  double axial_strain;   /**< compression + */
  double unbalanced;     /**< mean |net force| / mean contact force, last step */
} brc_protocol_status;

/** The measurements of a protocol world now: one row of the curves.csv the
 *  CLI writes (docs/model.md section 6; stresses compression +). */
typedef struct brc_sample {
  int64_t step;
  double time;                 /**< s */
  int32_t stage;               /**< BRC_STAGE_* */
  int32_t contacts;            /**< force-carrying contacts between fragments */
  int32_t rattlers;
  int32_t fragments;
  int32_t breaks_tension, breaks_compression, breaks_shear;
  int32_t reserved;
  double axial_strain;         /**< compression + */
  double volumetric_strain;    /**< compression +, dilation - */
  double width, height;        /**< m */
  double area;                 /**< m^2 */
  double sxx_boundary, syy_boundary;  /**< boundary stresses, Pa */
  double s1_boundary, s3_boundary;    /**< Pa */
  double sin_phi_boundary;     /**< mobilised friction from the boundary stresses */
  double sxx, syy, sxy;        /**< average stress from contacts, bonds and walls, Pa */
  double s1, s3;               /**< its principal values, Pa */
  double sin_phi;
  double stress_angle;         /**< major principal direction, rad */
  double z, z_no_rattlers;     /**< coordination numbers */
  double fabric_a, fabric_theta;  /**< contact-normal anisotropy and its direction, rad */
  double a_n, a_t;             /**< normal and tangential force anisotropies */
  double eq7;                  /**< stress-force-fabric estimate of sin phi */
  double bonds_broken_pct, particles_broken_pct;
  double kinetic_energy;       /**< J per m of thickness */
  double max_overlap_rel, mean_overlap_rel;
  double unbalanced;           /**< mean |net force| / mean contact force */
} brc_sample;

/** A single-grain crush (docs/model.md section 9, the [crush] keys of
 *  docs/scenario.md): which grain, and how the platens squeeze it. The
 *  grain's material, bonds, strengths (and their Weibull law), cells and
 *  generation seed are the series' of the scenario it is made from. Since
 *  version 0.2. */
typedef struct brc_crush_def {
  double diameter;          /**< the grain's equivalent diameter d, m; [1e-4, 1e3] */
  double platen_speed;      /**< each platen's speed, m/s; [0, 1e3]; 0: the quasi-static rule
                                 v = speed_fraction sigma_t / sqrt(rho lambda kn) */
  double speed_fraction;    /**< the rule's impact stress over sigma_t; [1e-6, 1] */
  double platen_friction;   /**< platen / grain friction coefficient; [0, 10] */
  double force_drop;        /**< the end: the force this fraction below its peak once a bond
                                 has broken; [0.01, 0.99] */
  double split_fraction;    /**< or the largest fragment under this fraction of the grain's
                                 area; [0.01, 1] */
  double max_displacement;  /**< or the platens closed by this fraction of d; [1e-4, 0.9] */
  double dt_fraction;       /**< dt = this fraction of the grain's critical step; [1e-3, 1] */
  int64_t sample_every;     /**< steps between curve points; >= 0; 0: a closure of d / 5000 */
  int32_t size_index;       /**< which size of a campaign, >= 0 (with grain_index and the
                                 scenario's generation seed, it picks the grain's shape) */
  int32_t grain_index;      /**< which grain of that size, >= 0 */
  int32_t series;           /**< the series the grain is made of: 'B' (an ASCII code; 'A' has no
                                 breakage and B-inf's bonds never break, so both are refused);
                                 0: the scenario's [crush] series */
  int32_t random_orientation; /**< 0: the grain rests on its longest edge; 1: a random turn */
  int32_t cookie;
  int32_t reserved;
} brc_crush_def;

/** Where a crush world stands (brc_world_get_crush_status). Forces are per
 *  metre of thickness (N/m), so sigma = F / d is a stress (Pa). Since 0.2. */
typedef struct brc_crush_status {
  int32_t done;             /**< 1 once the test has ended */
  int32_t end_reason;       /**< why it ended: BRC_CRUSH_END_* */
  int32_t size_index, grain_index;
  int32_t series;           /**< 'B' (an ASCII code) */
  int32_t fragments;        /**< fragments now (1: the grain is whole) */
  int32_t breaks_tension, breaks_compression, breaks_shear;  /**< broken bonds by failure mode */
  int32_t bonds;            /**< bonds of the grain, intact or broken */
  int64_t steps;            /**< steps of loading so far */
  int64_t peak_step;        /**< the step of the peak force */
  int64_t first_break_step; /**< -1 while no bond has broken */
  double diameter;          /**< d, m */
  double platen_speed;      /**< each platen's speed, m/s */
  double dt;                /**< s */
  double gap0;              /**< the platens' gap at the start, m */
  double force;             /**< the mean of the two platens' forces now, N/m */
  double stress;            /**< force / d now, Pa */
  double displacement;      /**< how far the platens have closed, m */
  double progress;          /**< displacement over the largest one, 0..1 (1 once done) */
  double peak_force;        /**< the largest force so far, N/m */
  double peak_stress;       /**< sigma = peak_force / d, Pa: the grain's characteristic stress */
  double peak_displacement; /**< the displacement at the peak, m */
  double first_break_force; /**< N/m, when the first bond broke (0 before) */
  double first_break_displacement; /**< m */
  double largest_fragment;  /**< the largest fragment's share of the grain's area, 0..1 */
} brc_crush_status;

/** An oedometer test (docs/model.md section 10, the [oedometer] keys of
 *  docs/scenario.md): which sample, and how its stages end. The stages'
 *  stresses are passed beside it (brc_world_create_oedometer); the
 *  sample's material, bonds, generation, box ([boundary]) and compaction
 *  are the series' of the scenario it is made from. Since version 0.2. */
typedef struct brc_oedometer_def {
  double unload_to;         /**< unloading ends at this stress, Pa; 0: the first stage's, else in
                                 [first, last) of the stresses */
  double tolerance;         /**< a stage ends when |sigma_v - target| / target is within this
                                 (and the sample balanced); (0, 0.5] */
  double balance;           /**< ... and the unbalanced ratio is within this; (0, 1] */
  int64_t min_stage_steps;  /**< steps before a stage may end; >= 0 */
  int64_t max_stage_steps;  /**< a stage's cap (it ends there unbalanced); >= max(1, min_stage_steps) */
  int32_t sieves;           /**< grading sieves; [4, 200] */
  int32_t series;           /**< 'A', 'B' or 'I' (B-inf), an ASCII code */
  int32_t seed_index;       /**< which sample: the series' generation seed + seed_index; >= 0 */
  int32_t cookie;
} brc_oedometer_def;

/** Where an oedometer world stands (brc_world_get_oedometer_status): its
 *  stage and the sample now, measured as a stage's end would record it
 *  (stresses compression +, Pa). Since 0.2. */
typedef struct brc_oedometer_status {
  int32_t done;             /**< 1 once the last stage has ended */
  int32_t stage;            /**< the current stage: 0 the compaction, then loading and unloading
                                 stages in order; == stages once done */
  int32_t stages;           /**< stages in all (the compaction included) */
  int32_t unloading;        /**< 1: the current stage unloads */
  int32_t last_balanced;    /**< the last finished stage: 1 balanced, 0 capped; -1 none yet */
  int32_t stages_capped;    /**< finished stages that hit their cap unbalanced */
  int32_t series;           /**< 'A', 'B' or 'I' (an ASCII code) */
  int32_t seed_index;
  int32_t bonds_broken;
  int32_t fragments;
  int64_t stage_steps;      /**< steps of the current stage so far */
  int64_t step;             /**< the world's step */
  double target;            /**< the current stage's target sigma_v, Pa (the last one's once done) */
  double sigma_v;           /**< the top platen's stress, Pa */
  double sigma_v_bottom;    /**< the bottom wall's, Pa */
  double sigma_h;           /**< the mean of the lateral walls', Pa */
  double k0;                /**< sigma_h / sigma_v (0 while sigma_v <= 0) */
  double void_ratio;        /**< e = box area / cells' area - 1 */
  double porosity;          /**< n = e / (1 + e) */
  double width, height;     /**< the box's inside, m */
  double unbalanced;        /**< mean |net force| / mean contact force, last step */
  double progress;          /**< of the whole test, 0..1 */
  double dt;                /**< s */
} brc_oedometer_status;

/** One finished stage of an oedometer test: a row of the stages.csv the CLI
 *  writes (docs/outputs.md). Since 0.2. */
typedef struct brc_oedometer_stage {
  int32_t stage;            /**< 0: the compaction; then the loading and unloading stages */
  int32_t unloading;        /**< 1: an unloading stage */
  int32_t balanced;         /**< 1: balanced at its stress; 0: it hit its cap */
  int32_t bonds_broken;
  int32_t fragments;
  int32_t reserved;
  int64_t stage_steps;      /**< the stage's steps */
  int64_t step;             /**< the world's step at its end */
  double target;            /**< Pa */
  double sigma_v, sigma_v_bottom, sigma_h;  /**< Pa */
  double k0;
  double void_ratio, porosity;
  double width, height;     /**< m */
  double hardin_br;         /**< Hardin's relative breakage B_r */
  double einav_br;          /**< Einav's B_r* */
  double fractal_dimension; /**< of the fragments' sizes */
  double unbalanced;
} brc_oedometer_stage;

/* ---- versions, build, errors ------------------------------------------------ */

/// The ABI version of the loaded library (compare with BRC_ABI_VERSION). Cannot fail.
BRC_API int32_t brc_abi_version(void);

/// The library version, "MAJOR.MINOR.PATCH". Static storage, never NULL, never freed. Cannot fail.
BRC_API const char* brc_version_string(void);

/// Fills *out with what the library was built with and what this CPU runs.
/// Returns BRC_OK, or BRC_INVALID_ARGUMENT if out is NULL.
BRC_API brc_status brc_build_info(brc_build_info_t* out);

/// The message of the last failed call on this thread ("" if the last call
/// succeeded). Owned by the library; valid until the next API call on this
/// thread. Never NULL. Cannot fail and does not clear the message.
BRC_API const char* brc_last_error_message(void);

/// The name of a status ("BRC_OK", ...; "BRC_UNKNOWN_STATUS" for other values).
/// Static storage. Cannot fail.
BRC_API const char* brc_status_name(brc_status status);

/// sizeof the struct `name` ("brc_crush_def", ...: every struct of this
/// header, by its C name) into *out_size, bytes: how a binding checks the
/// layouts of structs added after brc_build_info_t was fixed. Since 0.2.
/// BRC_OK; BRC_INVALID_ARGUMENT (NULL); BRC_OUT_OF_RANGE (no such struct).
BRC_API brc_status brc_struct_size(const char* name, int32_t* out_size);

/* ---- def defaults -------------------------------------------------------------- */

/// Fills *def with the defaults: dt 1e-4 s, no damping, no gravity, automatic
/// skin, dt_safety 0.5, BRC_LAW_AREA_DEPTH, 1 thread, BRC_SIMD_AUTO, seed 0,
/// refuse_unsafe_dt 1; stamps the cookies. BRC_OK or BRC_INVALID_ARGUMENT (NULL).
BRC_API brc_status brc_world_def_default(brc_world_def* def);

/// Fills *def with the defaults: density 2500 kg/m^3, kn = ks = 2e7 N/m, mu 0.5.
/// BRC_OK or BRC_INVALID_ARGUMENT (NULL).
BRC_API brc_status brc_material_def_default(brc_material_def* def);

/// Fills *def with the defaults: sigma_t 35 MPa, sigma_c 350 MPa, cohesion
/// 75 MPa, mu_b 1.6. BRC_OK or BRC_INVALID_ARGUMENT (NULL).
BRC_API brc_status brc_bond_strength_def_default(brc_bond_strength_def* def);

/// Fills *def with the defaults: lambda 2, min_edge_fraction 0.05, seed 0,
/// material 0, bond_strength 0, BRC_SPLIT_VORONOI into 4 pieces.
/// BRC_OK or BRC_INVALID_ARGUMENT (NULL).
BRC_API brc_status brc_base_particle_def_default(brc_base_particle_def* def);

/* ---- world lifetime ------------------------------------------------------------ */

/// Creates an empty world from *def (every field validated) and stores it in
/// *out_world; the caller owns it and frees it with brc_world_destroy.
/// abi_version: the BRC_ABI_VERSION the caller was compiled with (C and C++
/// callers use the inline brc_world_create below, which passes it).
/// BRC_OK; BRC_INVALID_ARGUMENT (abi_version is not this library's: the
/// message names both; NULL pointer, uninitialised def, a field out of its
/// range: the message names it); BRC_OUT_OF_MEMORY. *out_world is set to
/// NULL on failure.
BRC_API brc_status brc_world_create_abi(int32_t abi_version, const brc_world_def* def, brc_world** out_world);

/* brc_world_create_abi with this header's ABI version: a caller built against
   another header is refused at its first world, without doing anything. */
static inline brc_status brc_world_create(const brc_world_def* def, brc_world** out_world) {
  return brc_world_create_abi(BRC_ABI_VERSION, def, out_world);
}

/// Destroys a world (stopping its run record, if any) and frees its memory.
/// The handle must not be used afterwards: every call with it returns
/// BRC_INVALID_HANDLE, even once a newer world occupies the same memory
/// (handles are index + generation, not addresses).
/// BRC_OK; BRC_INVALID_HANDLE (NULL, destroyed or unknown handle).
BRC_API brc_status brc_world_destroy(brc_world* world);

/// 1 if `world` is a live handle (made by a creating call, not destroyed),
/// else 0: NULL, destroyed (even when a newer world reuses its slot or its
/// memory), or never made. Cannot fail; leaves the error message alone.
BRC_API int32_t brc_world_is_valid(const brc_world* world);

/* ---- building a world ------------------------------------------------------------ */

/// Adds a contact material; its id (0, 1, ...) goes to *out_id.
/// BRC_OK; BRC_INVALID_HANDLE; BRC_INVALID_ARGUMENT (NULL, uninitialised def,
/// a value out of range). Journalled.
BRC_API brc_status brc_world_add_material(brc_world* world, const brc_material_def* def, int32_t* out_id);

/// Adds a bond strength; its id goes to *out_id.
/// BRC_OK; BRC_INVALID_HANDLE; BRC_INVALID_ARGUMENT. Journalled.
BRC_API brc_status brc_world_add_bond_strength(brc_world* world, const brc_bond_strength_def* def,
                                               int32_t* out_id);

/// Adds one rigid polygon body. xy: vertex_count interleaved world-frame
/// coordinates x0, y0, x1, y1, ... (m), counter-clockwise, strictly convex,
/// 3..16 vertices. Its centroid becomes the body position, its angle 0, its
/// velocity 0; it is a base particle of its own. The body id goes to *out_body.
/// BRC_OK; BRC_INVALID_HANDLE; BRC_INVALID_ARGUMENT (NULL, vertex_count out of
/// 3..16, NaN/inf, not convex or clockwise); BRC_OUT_OF_RANGE (material). Journalled.
BRC_API brc_status brc_world_add_polygon(brc_world* world, const double* xy, int32_t vertex_count,
                                         int32_t material, int32_t* out_body);

/// Adds a breakable base particle: the polygon xy (as for brc_world_add_polygon)
/// split by def->split into up to def->pieces convex pieces (drawn from
/// def->seed; a split that cannot make that many pieces gives fewer, at least
/// one), bonded along every shared edge. The bodies get consecutive ids: the
/// first goes to *out_first_body, how many to *out_body_count (either may be NULL).
/// BRC_OK; BRC_INVALID_HANDLE; BRC_INVALID_ARGUMENT; BRC_OUT_OF_RANGE (material,
/// bond strength). Journalled.
BRC_API brc_status brc_world_add_base_particle(brc_world* world, const double* xy, int32_t vertex_count,
                                               const brc_base_particle_def* def, int32_t* out_first_body,
                                               int32_t* out_body_count);

/// Adds a base particle from explicit pieces: piece k has the vertices
/// part_offsets[k] .. part_offsets[k+1]-1 of xy (interleaved x, y, m);
/// part_offsets has part_count + 1 entries, starting at 0, non-decreasing.
/// The pieces must each be valid polygons; they are bonded along shared edges.
/// def->split, pieces and seed are ignored. Outputs as for
/// brc_world_add_base_particle. BRC_OK; BRC_INVALID_HANDLE;
/// BRC_INVALID_ARGUMENT; BRC_OUT_OF_RANGE. Journalled.
BRC_API brc_status brc_world_add_base_particle_parts(brc_world* world, const double* xy,
                                                     const int32_t* part_offsets, int32_t part_count,
                                                     const brc_base_particle_def* def,
                                                     int32_t* out_first_body, int32_t* out_body_count);

/// Adds a bond between bodies i and j (distinct) along the segment
/// (x0, y0)-(x1, y1) (m, world frame, the edge they share); kn, ks: N/m (> 0);
/// the rotational spring is kn Lb^2 / 12. The bond id goes to *out_bond (may be NULL).
/// BRC_OK; BRC_INVALID_HANDLE; BRC_INVALID_ARGUMENT (NaN/inf, i == j, zero
/// length); BRC_OUT_OF_RANGE (i, j, strength). Journalled.
BRC_API brc_status brc_world_add_bond(brc_world* world, int32_t i, int32_t j, double x0, double y0,
                                      double x1, double y1, double kn, double ks, int32_t strength,
                                      int32_t* out_bond);

/// Adds four walls bounding [x0, x1] x [y0, y1] (m), ids first+0 bottom,
/// +1 right, +2 top, +3 left, in velocity mode at rest. The first id goes to
/// *out_first_wall (may be NULL). BRC_OK; BRC_INVALID_HANDLE;
/// BRC_INVALID_ARGUMENT (NaN/inf, x1 <= x0, y1 <= y0); BRC_OUT_OF_RANGE (material). Journalled.
BRC_API brc_status brc_world_add_box_walls(brc_world* world, double x0, double y0, double x1, double y1,
                                           int32_t material, int32_t* out_first_wall);

/// Sets how a wall moves: mode BRC_WALL_VELOCITY moves it at `velocity` (m/s
/// along its normal, + into the domain); BRC_WALL_STRESS servoes it towards
/// `target_stress` (Pa, compression +; the velocity argument is then the
/// starting velocity). BRC_OK; BRC_INVALID_HANDLE; BRC_OUT_OF_RANGE (wall);
/// BRC_INVALID_ARGUMENT (mode, NaN/inf). Journalled.
BRC_API brc_status brc_world_set_wall(brc_world* world, int32_t wall, int32_t mode, double velocity,
                                      double target_stress);

/// Sets a wall's servo gain servo_alpha (fraction of the stress error closed
/// per step, (0, 1]), its speed limit max_speed (m/s, > 0) and its friction
/// mu (>= 0). BRC_OK; BRC_INVALID_HANDLE; BRC_OUT_OF_RANGE; BRC_INVALID_ARGUMENT. Journalled.
BRC_API brc_status brc_world_set_wall_servo(brc_world* world, int32_t wall, double servo_alpha,
                                            double max_speed, double mu);

/// Copies the world's step settings to *out (cookie stamped: edit and pass to
/// brc_world_set_config). BRC_OK; BRC_INVALID_HANDLE; BRC_INVALID_ARGUMENT (NULL).
BRC_API brc_status brc_world_get_config(const brc_world* world, brc_config* out);

/// Replaces the world's step settings (every field validated as for
/// brc_world_create). BRC_OK; BRC_INVALID_HANDLE; BRC_INVALID_ARGUMENT. Journalled.
BRC_API brc_status brc_world_set_config(brc_world* world, const brc_config* config);

/* ---- stepping -------------------------------------------------------------------- */

/// The critical time step of the world as it is now (docs/model.md section 4).
/// BRC_OK; BRC_INVALID_HANDLE; BRC_INVALID_ARGUMENT (NULL).
BRC_API brc_status brc_world_check_time_step(const brc_world* world, brc_time_step_check* out);

/// Advances the world by `steps` steps of dt (0 is allowed and does nothing).
/// With refuse_unsafe_dt, the first step after a change of the world checks the
/// critical time step and fails with BRC_STATE_ERROR (nothing stepped) if dt
/// exceeds it. On a protocol world each step runs the test's controllers (as
/// brc_world_run_stage does, across stage changes; a crush: its peak and end
/// checks; an oedometer: its stages' ends, across them); a finished test
/// does not move. A step that fails part-way (the
/// state diverged: a non-finite position or velocity) cannot be undone: the
/// world stays where it failed
/// and is marked failed, so that it can still be read, but stepping, saving
/// and recording are refused with BRC_STATE_ERROR until a checkpoint is
/// loaded into it. BRC_OK; BRC_INVALID_HANDLE; BRC_INVALID_ARGUMENT
/// (steps < 0); BRC_STATE_ERROR. Journalled.
BRC_API brc_status brc_world_step(brc_world* world, int64_t steps);

/* ---- reading the state -------------------------------------------------------- */

/// Fills *out with the sizes of the state, the step and the time.
/// BRC_OK; BRC_INVALID_HANDLE; BRC_INVALID_ARGUMENT (NULL).
BRC_API brc_status brc_world_get_counts(const brc_world* world, brc_counts* out);

/// Diagnostics of the last step. BRC_OK; BRC_INVALID_HANDLE; BRC_INVALID_ARGUMENT.
BRC_API brc_status brc_world_get_step_stats(const brc_world* world, brc_step_stats* out);

/// Kinematics of every body, one element per body in id order: centroid x, y
/// (m), accumulated angle (rad), velocity vx, vy (m/s, at the last half step),
/// angular velocity omega (rad/s), force fx, fy (N) and torque (N m) of the last
/// step. Each array may be NULL (skipped); capacity is in bodies; *count (not
/// NULL) receives the body count. BRC_OK; BRC_INVALID_HANDLE;
/// BRC_INVALID_ARGUMENT (count NULL, capacity < 0); BRC_BUFFER_TOO_SMALL.
BRC_API brc_status brc_world_get_bodies(const brc_world* world, int32_t capacity, double* x, double* y,
                                        double* angle, double* vx, double* vy, double* omega, double* fx,
                                        double* fy, double* torque, int32_t* count);

/// Constant properties of every body: mass (kg), moment of inertia (kg m^2),
/// area (m^2), bounding radius about the centroid (m), material id, base
/// particle id. Arrays, capacity and statuses as for brc_world_get_bodies.
BRC_API brc_status brc_world_get_body_properties(const brc_world* world, int32_t capacity, double* mass,
                                                 double* inertia, double* area, double* radius,
                                                 int32_t* material, int32_t* base, int32_t* count);

/// Where each body's vertices start in brc_world_get_vertices: body b has the
/// vertices offsets[b] .. offsets[b+1]-1; *count = bodies + 1 (capacity in
/// entries). BRC_OK; BRC_INVALID_HANDLE; BRC_INVALID_ARGUMENT; BRC_BUFFER_TOO_SMALL.
BRC_API brc_status brc_world_get_vertex_offsets(const brc_world* world, int32_t capacity, int32_t* offsets,
                                                int32_t* count);

/// The world-frame vertices of every body at the current positions, body by
/// body, interleaved x, y (m), counter-clockwise; capacity and *count in
/// vertices (xy holds 2 x capacity doubles). BRC_OK; BRC_INVALID_HANDLE;
/// BRC_INVALID_ARGUMENT; BRC_BUFFER_TOO_SMALL.
BRC_API brc_status brc_world_get_vertices(const brc_world* world, int32_t capacity, double* xy,
                                          int32_t* count);

/// Body-body contacts of the last step, sorted by (i, j), i < j: bodies i, j,
/// normal force fn (N, >= 0, on j along n), shear force ft (N, along perp(n)),
/// unit normal nx, ny from i to j, contact point px, py (m), depth (m), overlap
/// area (m^2). Arrays may be NULL; capacity and *count in contacts.
/// BRC_OK; BRC_INVALID_HANDLE; BRC_INVALID_ARGUMENT; BRC_BUFFER_TOO_SMALL.
BRC_API brc_status brc_world_get_contacts(const brc_world* world, int32_t capacity, int32_t* i, int32_t* j,
                                          double* fn, double* ft, double* nx, double* ny, double* px,
                                          double* py, double* depth, double* area, int32_t* count);

/// Body-wall contacts of the last step, sorted by (wall, body); fields as for
/// brc_world_get_contacts, the force being the one on the body.
/// BRC_OK; BRC_INVALID_HANDLE; BRC_INVALID_ARGUMENT; BRC_BUFFER_TOO_SMALL.
BRC_API brc_status brc_world_get_wall_contacts(const brc_world* world, int32_t capacity, int32_t* wall,
                                               int32_t* body, double* fn, double* ft, double* nx, double* ny,
                                               double* px, double* py, double* depth, double* area,
                                               int32_t* count);

/// Every bond in id order: bodies i < j, base particle, mode (BRC_BREAK_NONE
/// while intact, else how it failed), forces of the last step fn (N, tension
/// +), fs (N), moment (N m), and edge length (m). Arrays may be NULL; capacity
/// and *count in bonds. BRC_OK; BRC_INVALID_HANDLE; BRC_INVALID_ARGUMENT;
/// BRC_BUFFER_TOO_SMALL.
BRC_API brc_status brc_world_get_bonds(const brc_world* world, int32_t capacity, int32_t* i, int32_t* j,
                                       int32_t* base, int32_t* mode, double* fn, double* fs, double* moment,
                                       double* length, int32_t* count);

/// The bond failures from event `first` on (0 = all; pass the previous total
/// to read only new ones), oldest first. *count = total - first events;
/// capacity in events; events may be NULL (size query).
/// BRC_OK; BRC_INVALID_HANDLE; BRC_INVALID_ARGUMENT; BRC_OUT_OF_RANGE (first
/// outside 0..total); BRC_BUFFER_TOO_SMALL.
BRC_API brc_status brc_world_get_break_events(const brc_world* world, int32_t first, int32_t capacity,
                                              brc_break_event* events, int32_t* count);

/// Every wall's state in id order. capacity and *count in walls; walls may be
/// NULL. BRC_OK; BRC_INVALID_HANDLE; BRC_INVALID_ARGUMENT; BRC_BUFFER_TOO_SMALL.
BRC_API brc_status brc_world_get_walls(const brc_world* world, int32_t capacity, brc_wall_state* walls,
                                       int32_t* count);

/// Fragments: the connected components of bodies joined by intact bonds,
/// labelled 0..fragments-1 in order of their smallest body id. label (may be
/// NULL) receives each body's fragment, capacity and *count in bodies;
/// *fragment_count (may be NULL) the number of fragments. BRC_OK;
/// BRC_INVALID_HANDLE; BRC_INVALID_ARGUMENT; BRC_BUFFER_TOO_SMALL.
BRC_API brc_status brc_world_get_fragments(const brc_world* world, int32_t capacity, int32_t* label,
                                           int32_t* count, int32_t* fragment_count);

/// The state hash (XXH3-64 over every state array: docs/determinism.md), the
/// witness that two runs are bit-identical. BRC_OK; BRC_INVALID_HANDLE;
/// BRC_INVALID_ARGUMENT (NULL).
BRC_API brc_status brc_world_state_hash(const brc_world* world, uint64_t* out_hash);

/// The state hash as 16 lower-case hex digits and a NUL into buffer (capacity
/// in chars, >= 17). BRC_OK; BRC_INVALID_HANDLE; BRC_INVALID_ARGUMENT (NULL,
/// capacity < 0); BRC_BUFFER_TOO_SMALL (capacity < 17).
BRC_API brc_status brc_world_state_hash_hex(const brc_world* world, char* buffer, int32_t capacity);

/* ---- writing the state ---------------------------------------------------------- */

/// Sets the centroid x, y (m) and angle (rad) of bodies first .. first+count-1
/// from arrays of count elements; any array may be NULL (left as is). Contact
/// histories are kept. BRC_OK; BRC_INVALID_HANDLE; BRC_INVALID_ARGUMENT
/// (count < 0, NaN/inf: nothing is changed); BRC_OUT_OF_RANGE (the range).
/// Journalled.
BRC_API brc_status brc_world_set_positions(brc_world* world, int32_t first, int32_t count, const double* x,
                                           const double* y, const double* angle);

/// Sets the velocity vx, vy (m/s) and angular velocity omega (rad/s) of bodies
/// first .. first+count-1; as brc_world_set_positions. Journalled.
BRC_API brc_status brc_world_set_velocities(brc_world* world, int32_t first, int32_t count, const double* vx,
                                            const double* vy, const double* omega);

/* ---- checkpoints ------------------------------------------------------------------ */

/// Saves the complete state (bodies, bonds, contact histories, walls, breaks,
/// configuration, random stream, step) to the checkpoint file `path` (a
/// NUL-terminated UTF-8 path; docs/file-formats.md). The write is crash-safe:
/// a temporary file is written, synced and renamed over `path`. Not
/// journalled (it changes nothing). BRC_OK; BRC_INVALID_HANDLE;
/// BRC_INVALID_ARGUMENT (NULL or empty path); BRC_FILE_ERROR.
BRC_API brc_status brc_world_save_checkpoint(const brc_world* world, const char* path);

/// Replaces the whole state of the world by the checkpoint file `path`. The
/// file is validated completely (checksums, sizes, structure, state hash)
/// before anything is changed: a rejected file leaves the world unchanged.
/// The world's own settings (refuse_unsafe_dt, an open run record) stay.
/// A checkpoint of a protocol world (a biaxial test, a crush, an oedometer) makes it that
/// protocol world; one of a test this API cannot drive, or whose protocol
/// state does not fit its world, is refused (BRC_FILE_ERROR naming it).
/// BRC_OK; BRC_INVALID_HANDLE; BRC_INVALID_ARGUMENT; BRC_FILE_ERROR (the
/// message says what is wrong and at which byte). Journalled (with the image).
BRC_API brc_status brc_world_load_checkpoint(brc_world* world, const char* path);

/// The checkpoint image of the world (the bytes of a .brc file) into buffer;
/// *size receives its size in bytes. buffer NULL: size query only.
/// BRC_OK; BRC_INVALID_HANDLE; BRC_INVALID_ARGUMENT (size NULL, capacity < 0);
/// BRC_BUFFER_TOO_SMALL (capacity in bytes < *size).
BRC_API brc_status brc_world_save_checkpoint_buffer(const brc_world* world, uint8_t* buffer, int64_t capacity,
                                                    int64_t* size);

/// As brc_world_load_checkpoint, from `size` bytes at buffer (copied; the
/// caller keeps ownership). BRC_OK; BRC_INVALID_HANDLE; BRC_INVALID_ARGUMENT;
/// BRC_FILE_ERROR. Journalled.
BRC_API brc_status brc_world_load_checkpoint_buffer(brc_world* world, const uint8_t* buffer, int64_t size);

/* ---- run records and replay --------------------------------------------------------- */

/// Fills *def with the defaults: a state hash every 100 steps, a checkpoint
/// every 10000. BRC_OK or BRC_INVALID_ARGUMENT (NULL).
BRC_API brc_status brc_record_def_default(brc_record_def* def);

/// Starts a run record (.brr) of the world at `path` (created or truncated):
/// the header and a checkpoint of the world now, then, as the world changes,
/// every state-changing call of this API (each "Journalled" function) as a
/// call chunk, a state hash every def->hash_every steps and a checkpoint every
/// def->checkpoint_every steps (brc_world_step steps in segments to land on
/// them; the bits do not depend on it). Each chunk is flushed as it is
/// written: a crash loses at most the last one. A write error later fails the
/// call that caused it with BRC_FILE_ERROR and stops the record.
/// BRC_OK; BRC_INVALID_HANDLE; BRC_INVALID_ARGUMENT (NULL path or def,
/// uninitialised def, negative intervals); BRC_STATE_ERROR (already
/// recording, or the world failed); BRC_FILE_ERROR. A protocol world is
/// recorded with what its test changes outside the step (stage changes, the
/// flexible boundary), so its record replays like the CLI's `--record`.
BRC_API brc_status brc_record_start(brc_world* world, const char* path, const brc_record_def* def);

/// Ends the world's run record: writes the end chunk, which carries the hash
/// of the final state, syncs and closes the file. BRC_OK; BRC_INVALID_HANDLE;
/// BRC_STATE_ERROR (not recording); BRC_FILE_ERROR (the file is closed
/// anyway, and the record reads as not closed).
BRC_API brc_status brc_record_stop(brc_world* world);

/// *out_active = 1 while the world has an open run record, else 0.
/// BRC_OK; BRC_INVALID_HANDLE; BRC_INVALID_ARGUMENT (NULL).
BRC_API brc_status brc_record_active(const brc_world* world, int32_t* out_active);

/// Replays the run record at `path` from its embedded checkpoint
/// `from_checkpoint` (0 = the initial state): re-executes every journalled
/// call at its step, steps in between, and verifies every recorded state hash
/// and checkpoint. *out (may be NULL) is filled in every case where the file
/// could be read. BRC_OK (bit-identical); BRC_REPLAY_MISMATCH (diverged: the
/// message and out->summary name the first divergent step and array);
/// BRC_INVALID_ARGUMENT (NULL or empty path, from_checkpoint < 0);
/// BRC_FILE_ERROR (unreadable record, no such embedded checkpoint, a chunk or
/// call that cannot be replayed).
BRC_API brc_status brc_replay(const char* path, int32_t from_checkpoint, brc_replay_result* out);

/* ---- high level: scenarios and protocol stages ---------------------------------------- */

/// Parses the scenario file `path` (TOML, docs/scenario.md) into
/// *out_scenario; the caller owns it (brc_scenario_destroy). BRC_OK;
/// BRC_INVALID_ARGUMENT (NULL, empty path, a bad key or value: the message
/// names the file, key and allowed range); BRC_FILE_ERROR (cannot be read).
/// *out_scenario is NULL on failure.
BRC_API brc_status brc_scenario_load_file(const char* path, brc_scenario** out_scenario);

/// As brc_scenario_load_file, from NUL-terminated TOML text.
BRC_API brc_status brc_scenario_load_string(const char* toml, brc_scenario** out_scenario);

/// The paper's calibrated campaign embedded in the library (examples/paper.toml:
/// series A, B and the control B-inf; docs/model.md section 8); with quick = 1
/// the small, short version `breccia run --quick` runs. The literal reading
/// (examples/paper_literal.toml) loads with brc_scenario_load_file.
/// BRC_OK; BRC_INVALID_ARGUMENT (NULL, quick not 0 or 1).
BRC_API brc_status brc_scenario_paper(int32_t quick, brc_scenario** out_scenario);

/// Frees a scenario (worlds made from it stay valid). BRC_OK;
/// BRC_INVALID_HANDLE (NULL, destroyed or unknown handle, as for worlds).
BRC_API brc_status brc_scenario_destroy(brc_scenario* scenario);

/// 1 if `scenario` is a live handle, else 0 (as brc_world_is_valid). Cannot fail.
BRC_API int32_t brc_scenario_is_valid(const brc_scenario* scenario);

/// The scenario's campaign. BRC_OK; BRC_INVALID_HANDLE; BRC_INVALID_ARGUMENT (NULL).
BRC_API brc_status brc_scenario_get_info(const brc_scenario* scenario, brc_scenario_info* out);

/// Test `index` of the campaign (0..tests-1: series, then pressure, then
/// sample, as the CLI runs them): its series ('A', 'B', or 'I' for B-inf, may
/// be NULL) and confining pressure (Pa, may be NULL). BRC_OK;
/// BRC_INVALID_HANDLE; BRC_OUT_OF_RANGE; BRC_STATE_ERROR (a crush scenario:
/// brc_scenario_get_crush_def; an oedometer scenario:
/// brc_scenario_get_oedometer_def).
BRC_API brc_status brc_scenario_get_test(const brc_scenario* scenario, int32_t index, int32_t* out_series,
                                         double* out_sigma3);

/// Creates a protocol world: the assembly of test `index` generated, its
/// boundary set up, at the start of compaction, stepping with `threads`
/// OpenMP threads (1..1024; never changes the bits). Stepping it
/// (brc_world_step, brc_world_run_stage) runs the test's controllers every
/// step, exactly as `breccia run` does: the same scenario gives the same
/// state hashes. Every other world function works on it too. The caller owns
/// *out_world (brc_world_destroy). BRC_OK; BRC_INVALID_HANDLE (scenario);
/// BRC_OUT_OF_RANGE (index); BRC_INVALID_ARGUMENT (NULL, threads, an
/// abi_version that is not this library's); BRC_STATE_ERROR (a crush
/// scenario: brc_world_create_crush; an oedometer scenario:
/// brc_world_create_oedometer). *out_world is NULL on failure.
/// abi_version: as for brc_world_create_abi.
BRC_API brc_status brc_world_create_test_abi(int32_t abi_version, const brc_scenario* scenario, int32_t index,
                                             int32_t threads, brc_world** out_world);

/* brc_world_create_test_abi with this header's ABI version. */
static inline brc_status brc_world_create_test(const brc_scenario* scenario, int32_t index, int32_t threads,
                                               brc_world** out_world) {
  return brc_world_create_test_abi(BRC_ABI_VERSION, scenario, index, threads, out_world);
}

/// Where a protocol world stands. BRC_OK; BRC_INVALID_HANDLE;
/// BRC_INVALID_ARGUMENT (NULL); BRC_STATE_ERROR (not a biaxial protocol
/// world: a crush world has brc_world_get_crush_status, an oedometer world
/// brc_world_get_oedometer_status).
BRC_API brc_status brc_world_get_protocol_status(const brc_world* world, brc_protocol_status* out);

/// Runs the current stage until it ends (the world then stands at the start
/// of the next one) or `max_steps` steps have run; *out_steps (may be NULL)
/// receives the steps run. A test whose scenario stops after compaction is
/// BRC_STAGE_DONE once compaction ends. A crush world has one stage: it runs
/// to the crush's end. An oedometer world runs to the end of its current
/// stage (balanced or capped), or does nothing once done. BRC_OK; BRC_INVALID_HANDLE; BRC_INVALID_ARGUMENT
/// (max_steps < 0); BRC_STATE_ERROR (not a protocol world, or an unsafe time
/// step).
BRC_API brc_status brc_world_run_stage(brc_world* world, int64_t max_steps, int64_t* out_steps);

/// The measurements of a protocol world now (one curves.csv row).
/// BRC_OK; BRC_INVALID_HANDLE; BRC_INVALID_ARGUMENT; BRC_STATE_ERROR.
BRC_API brc_status brc_world_get_sample(const brc_world* world, brc_sample* out);

/// The same row as curves.csv text (no newline, NUL-terminated) into buffer;
/// *length (not NULL) receives its length without the NUL, so capacity must
/// be at least *length + 1. buffer NULL: length query. BRC_OK;
/// BRC_INVALID_HANDLE; BRC_INVALID_ARGUMENT; BRC_BUFFER_TOO_SMALL; BRC_STATE_ERROR.
BRC_API brc_status brc_world_get_sample_csv(const brc_world* world, char* buffer, int32_t capacity,
                                            int32_t* length);

/// The curves.csv header line (column names with units), as for
/// brc_world_get_sample_csv. BRC_OK; BRC_INVALID_ARGUMENT; BRC_BUFFER_TOO_SMALL.
BRC_API brc_status brc_sample_csv_header(char* buffer, int32_t capacity, int32_t* length);

/* ---- single-grain crushing (since 0.2) ------------------------------------------------ */

/// Fills *def with the defaults of the [crush] keys (docs/scenario.md): a
/// 0.2 m grain (size 0, grain 0) resting on its longest edge, the
/// quasi-static speed rule with speed_fraction 0.01, platen friction 0.5,
/// the end at a 30 % force drop, a split below 0.75 of the area or a closure
/// of 0.3 d, dt_fraction 0.25, curve points every d / 5000 of closure, the
/// scenario's series. BRC_OK or BRC_INVALID_ARGUMENT (NULL).
BRC_API brc_status brc_crush_def_default(brc_crush_def* def);

/// The def of grain `index` of a crush scenario (test = "crush"), in the
/// order `breccia plan` lists its units (sizes, then grains: index = size x
/// grains + grain): its diameter, indices, series and the scenario's [crush]
/// settings; a world made from it is the CLI's `run --test` of that unit,
/// state hash for state hash. BRC_OK; BRC_INVALID_HANDLE; BRC_INVALID_ARGUMENT
/// (NULL); BRC_OUT_OF_RANGE (index); BRC_STATE_ERROR (a biaxial scenario).
BRC_API brc_status brc_scenario_get_crush_def(const brc_scenario* scenario, int32_t index, brc_crush_def* out);

/// Creates a crush world: the grain of *def made of the scenario's series
/// (any scenario: its [material], [generation] and series keys), between its
/// two platens (walls 0 bottom, 1 top, closing), dt derived from the grain,
/// stepping with `threads` OpenMP threads (1..1024; never changes the bits).
/// brc_world_step and brc_world_run_stage (to the end) run the test: each
/// step advances the world and then checks the peak and the end, as `breccia
/// run` does. The low-level getters work on it; brc_world_get_protocol_status
/// and brc_world_get_sample do not (BRC_STATE_ERROR). Its checkpoint carries
/// the crush's spec and state, its run record replays. The caller owns
/// *out_world (brc_world_destroy). BRC_OK; BRC_INVALID_HANDLE (scenario);
/// BRC_INVALID_ARGUMENT (NULL, an uninitialised def, a field out of its range
/// or a series that cannot crush: the message names the field; threads; an
/// abi_version that is not this library's). *out_world is NULL on failure.
BRC_API brc_status brc_world_create_crush_abi(int32_t abi_version, const brc_scenario* scenario,
                                              const brc_crush_def* def, int32_t threads, brc_world** out_world);

/* brc_world_create_crush_abi with this header's ABI version. */
static inline brc_status brc_world_create_crush(const brc_scenario* scenario, const brc_crush_def* def,
                                                int32_t threads, brc_world** out_world) {
  return brc_world_create_crush_abi(BRC_ABI_VERSION, scenario, def, threads, out_world);
}

/// Where a crush world stands: its peak, first break, end and fragments.
/// BRC_OK; BRC_INVALID_HANDLE; BRC_INVALID_ARGUMENT (NULL); BRC_STATE_ERROR
/// (not a crush world).
BRC_API brc_status brc_world_get_crush_status(const brc_world* world, brc_crush_status* out);

/// The force-displacement curve: platen closure (m) and mean platen force
/// (N/m) at the points curve.csv has (every def.sample_every steps, after
/// every step that broke a bond, and at the end), of the steps this handle
/// ran since the world was created or its checkpoint loaded (a loaded
/// checkpoint starts a new curve at its step; its peak is in the status).
/// Arrays may be NULL; capacity and *count in points. BRC_OK;
/// BRC_INVALID_HANDLE; BRC_INVALID_ARGUMENT; BRC_BUFFER_TOO_SMALL;
/// BRC_STATE_ERROR (not a crush world).
BRC_API brc_status brc_world_get_crush_curve(const brc_world* world, int32_t capacity, double* displacement,
                                             double* force, int32_t* count);

/// The fragments' sizes, in the labels' order of brc_world_get_fragments:
/// area (m^2) and equivalent diameter sqrt(4 area / pi) (m) of each. Arrays
/// may be NULL; capacity and *count in fragments. Any world. BRC_OK;
/// BRC_INVALID_HANDLE; BRC_INVALID_ARGUMENT; BRC_BUFFER_TOO_SMALL.
BRC_API brc_status brc_world_get_fragment_sizes(const brc_world* world, int32_t capacity, double* area,
                                                double* diameter, int32_t* count);

/* ---- oedometer compression (since 0.2) ------------------------------------------------ */

/// Fills *def with the defaults of the [oedometer] keys (docs/scenario.md):
/// unloaded back to the first stage, tolerance 0.01, balance 0.01, 1000 to
/// 100000 steps a stage, 24 sieves, series 'B', sample 0. The stresses are
/// the caller's (brc_world_create_oedometer). BRC_OK or BRC_INVALID_ARGUMENT (NULL).
BRC_API brc_status brc_oedometer_def_default(brc_oedometer_def* def);

/// The def of unit `index` of an oedometer scenario (test = "oedometer"),
/// in the order `breccia plan` lists its units (series, then samples: index
/// = series x samples + sample): its series, sample and the scenario's
/// [oedometer] settings; a world made from it with the scenario's stresses
/// (stresses NULL) is the CLI's `run --test` of that unit, state hash for
/// state hash. BRC_OK; BRC_INVALID_HANDLE; BRC_INVALID_ARGUMENT (NULL);
/// BRC_OUT_OF_RANGE (index); BRC_STATE_ERROR (not an oedometer scenario).
BRC_API brc_status brc_scenario_get_oedometer_def(const brc_scenario* scenario, int32_t index,
                                                  brc_oedometer_def* out);

/// The loading stages' stresses of an oedometer scenario (Pa, rising; the
/// first is the compaction's). stresses may be NULL (a size query);
/// capacity and *count in stresses. BRC_OK; BRC_INVALID_HANDLE;
/// BRC_INVALID_ARGUMENT; BRC_BUFFER_TOO_SMALL; BRC_STATE_ERROR (not an
/// oedometer scenario).
BRC_API brc_status brc_scenario_get_oedometer_stresses(const brc_scenario* scenario, int32_t capacity,
                                                       double* stresses, int32_t* count);

/// Creates an oedometer world: the sample of *def made of the scenario's
/// series (any scenario whose series fits a box of four rigid walls without
/// gravity), generated and at the start of its compaction to stresses[0],
/// then loaded by the top platen through stresses[1..] and unloaded, each
/// stage held until balanced or capped. stresses: stress_count loading
/// stresses, Pa, strictly rising, each in (0, 1e11]; NULL with stress_count
/// 0: the scenario's [oedometer] list (an oedometer scenario). Threads
/// 1..1024 never change the bits. brc_world_step runs the test across its
/// stages; brc_world_run_stage to the end of the current stage. Its
/// checkpoint carries the test's spec and state (every finished stage), its
/// run record replays. The low-level getters work on it;
/// brc_world_get_protocol_status and brc_world_get_sample do not
/// (BRC_STATE_ERROR). The caller owns *out_world (brc_world_destroy).
/// BRC_OK; BRC_INVALID_HANDLE (scenario); BRC_INVALID_ARGUMENT (NULL, an
/// uninitialised def, a field or stress out of its range, stresses that do
/// not rise, a series that cannot run in the box: the message names the
/// field; threads; an abi_version that is not this library's). *out_world
/// is NULL on failure.
BRC_API brc_status brc_world_create_oedometer_abi(int32_t abi_version, const brc_scenario* scenario,
                                                  const brc_oedometer_def* def, const double* stresses,
                                                  int32_t stress_count, int32_t threads, brc_world** out_world);

/* brc_world_create_oedometer_abi with this header's ABI version. */
static inline brc_status brc_world_create_oedometer(const brc_scenario* scenario, const brc_oedometer_def* def,
                                                    const double* stresses, int32_t stress_count, int32_t threads,
                                                    brc_world** out_world) {
  return brc_world_create_oedometer_abi(BRC_ABI_VERSION, scenario, def, stresses, stress_count, threads, out_world);
}

/// Where an oedometer world stands: its stage and the sample now.
/// BRC_OK; BRC_INVALID_HANDLE; BRC_INVALID_ARGUMENT (NULL); BRC_STATE_ERROR
/// (not an oedometer world).
BRC_API brc_status brc_world_get_oedometer_status(const brc_world* world, brc_oedometer_status* out);

/// The finished stages, in order (stages.csv's rows: the compaction, then
/// each loading and unloading stage), including those a loaded checkpoint
/// brought. stages may be NULL (a size query); capacity and *count in
/// stages. BRC_OK; BRC_INVALID_HANDLE; BRC_INVALID_ARGUMENT;
/// BRC_BUFFER_TOO_SMALL; BRC_STATE_ERROR (not an oedometer world).
BRC_API brc_status brc_world_get_oedometer_stages(const brc_world* world, int32_t capacity,
                                                  brc_oedometer_stage* stages, int32_t* count);

#ifdef __cplusplus
}
#endif

#endif /* BRECCIA_BRECCIA_H */
