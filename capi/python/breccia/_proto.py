"""ctypes mirror of include/breccia/breccia.h: constants, structs, and the
prototype of every function. No library is loaded here, so the drift check
(capi/tools/check_api.py) can compare this table with the header."""
import ctypes as C

ABI_VERSION = 2

# brc_status
OK = 0
INVALID_ARGUMENT = 1
OUT_OF_RANGE = 2
BUFFER_TOO_SMALL = 3
INVALID_HANDLE = 4
FILE_ERROR = 5
STATE_ERROR = 6
REPLAY_MISMATCH = 7
OUT_OF_MEMORY = 8
INTERNAL_ERROR = 9

SIMD_AUTO, SIMD_SCALAR, SIMD_AVX2, SIMD_AVX512 = 0, 1, 2, 3
LAW_AREA_DEPTH, LAW_ENERGY_CONSERVING = 0, 1
WALL_VELOCITY, WALL_STRESS = 0, 1
BREAK_NONE, BREAK_TENSION, BREAK_COMPRESSION, BREAK_SHEAR = 0, 1, 2, 3
STAGE_COMPACTION, STAGE_SHEAR, STAGE_DONE = 0, 1, 2
SPLIT_NONE, SPLIT_VORONOI, SPLIT_CHORDS = 0, 1, 2
CRUSH_END_NONE, CRUSH_END_FORCE_DROP, CRUSH_END_MAX_DISPLACEMENT, CRUSH_END_SPLIT = 0, 1, 2, 3

i32, i64, u64, f64 = C.c_int32, C.c_int64, C.c_uint64, C.c_double
status = C.c_int  # a C enum
handle = C.c_void_p  # brc_world*, brc_scenario*


def _fields(*spec):
    return list(spec)


class BuildInfo(C.Structure):
    _fields_ = _fields(
        ("abi_version", i32), ("version_major", i32), ("version_minor", i32), ("version_patch", i32),
        ("simd_available", i32), ("simd_selected", i32), ("openmp", i32), ("openmp_max_threads", i32),
        ("fast_math", i32), ("fma_contraction", i32), ("deterministic", i32), ("sizeof_pointer", i32),
        ("sizeof_status", i32), ("sizeof_build_info", i32), ("sizeof_config", i32), ("sizeof_world_def", i32),
        ("sizeof_material_def", i32), ("sizeof_bond_strength_def", i32), ("sizeof_base_particle_def", i32),
        ("sizeof_counts", i32), ("sizeof_step_stats", i32), ("sizeof_time_step_check", i32),
        ("sizeof_break_event", i32), ("sizeof_wall_state", i32), ("sizeof_record_def", i32),
        ("sizeof_replay_result", i32), ("sizeof_scenario_info", i32), ("sizeof_protocol_status", i32),
        ("sizeof_sample", i32), ("reserved", i32), ("compiler", C.c_char * 64))


class Config(C.Structure):
    _fields_ = _fields(
        ("dt", f64), ("damp_t", f64), ("damp_r", f64), ("gravity_x", f64), ("gravity_y", f64), ("skin", f64),
        ("dt_safety", f64), ("contact_law", i32), ("threads", i32), ("simd", i32), ("cookie", i32))


class WorldDef(C.Structure):
    _fields_ = _fields(("config", Config), ("seed", u64), ("refuse_unsafe_dt", i32), ("cookie", i32))


class MaterialDef(C.Structure):
    _fields_ = _fields(("density", f64), ("kn", f64), ("ks", f64), ("mu", f64), ("cookie", i32),
                       ("reserved", i32))


class BondStrengthDef(C.Structure):
    _fields_ = _fields(("sigma_t", f64), ("sigma_c", f64), ("cohesion", f64), ("mu_b", f64), ("cookie", i32),
                       ("reserved", i32))


class BaseParticleDef(C.Structure):
    _fields_ = _fields(("lambda_", f64), ("min_edge_fraction", f64), ("seed", u64), ("material", i32),
                       ("bond_strength", i32), ("split", i32), ("pieces", i32), ("cookie", i32),
                       ("reserved", i32))


class Counts(C.Structure):
    _fields_ = _fields(
        ("step", i64), ("time", f64), ("bodies", i32), ("vertices", i32), ("base_particles", i32), ("bonds", i32),
        ("bonds_intact", i32), ("contacts", i32), ("wall_contacts", i32), ("walls", i32), ("break_events", i32),
        ("materials", i32), ("bond_strengths", i32), ("reserved", i32))


class StepStats(C.Structure):
    _fields_ = _fields(("candidate_pairs", i64), ("bonds_broken", i64), ("max_depth", f64), ("mean_depth", f64),
                       ("max_depth_rel", f64), ("mean_depth_rel", f64), ("rebuilt", i32), ("reserved", i32))


class TimeStepCheck(C.Structure):
    _fields_ = _fields(("dt", f64), ("dt_critical", f64), ("ratio", f64), ("body", i32), ("rotational", i32),
                       ("unsafe", i32), ("warn", i32))


class BreakEvent(C.Structure):
    _fields_ = _fields(("step", i64), ("time", f64), ("bond", i32), ("base", i32), ("i", i32), ("j", i32),
                       ("mode", i32), ("reserved", i32), ("sigma_tension", f64), ("sigma_compression", f64),
                       ("tau", f64), ("sigma_n", f64))


class WallState(C.Structure):
    _fields_ = _fields(
        ("normal_x", f64), ("normal_y", f64), ("offset", f64), ("velocity", f64), ("target_stress", f64),
        ("servo_alpha", f64), ("max_speed", f64), ("mu", f64), ("length", f64), ("force_n", f64),
        ("force_t", f64), ("stress", f64), ("mode", i32), ("material", i32), ("contacts", i32), ("reserved", i32))


class RecordDef(C.Structure):
    _fields_ = _fields(("hash_every", i64), ("checkpoint_every", i64), ("cookie", i32), ("reserved", i32))


class ReplayResult(C.Structure):
    _fields_ = _fields(
        ("identical", i32), ("diverged", i32), ("from_checkpoint", i32), ("reserved", i32),
        ("hashes_checked", i64), ("checkpoints_checked", i64), ("calls_applied", i64), ("start_step", i64),
        ("end_step", i64), ("divergent_step", i64), ("index", i64), ("index_step", i64),
        ("recorded_hash", u64), ("replayed_hash", u64), ("recorded_value", f64), ("replayed_value", f64),
        ("array", C.c_char * 64), ("summary", C.c_char * 512))


class ScenarioInfo(C.Structure):
    _fields_ = _fields(("tests", i32), ("shear", i32), ("checkpoint_every", i64), ("name", C.c_char * 64))


class ProtocolStatus(C.Structure):
    _fields_ = _fields(("stage", i32), ("series", i32), ("shear", i32), ("reserved", i32), ("stage_steps", i64),
                       ("sigma3", f64), ("progress", f64), ("axial_strain", f64), ("unbalanced", f64))


class Sample(C.Structure):
    _fields_ = _fields(
        ("step", i64), ("time", f64), ("stage", i32), ("contacts", i32), ("rattlers", i32), ("fragments", i32),
        ("breaks_tension", i32), ("breaks_compression", i32), ("breaks_shear", i32), ("reserved", i32),
        ("axial_strain", f64), ("volumetric_strain", f64), ("width", f64), ("height", f64), ("area", f64),
        ("sxx_boundary", f64), ("syy_boundary", f64), ("s1_boundary", f64), ("s3_boundary", f64),
        ("sin_phi_boundary", f64), ("sxx", f64), ("syy", f64), ("sxy", f64), ("s1", f64), ("s3", f64),
        ("sin_phi", f64), ("stress_angle", f64), ("z", f64), ("z_no_rattlers", f64), ("fabric_a", f64),
        ("fabric_theta", f64), ("a_n", f64), ("a_t", f64), ("eq7", f64), ("bonds_broken_pct", f64),
        ("particles_broken_pct", f64), ("kinetic_energy", f64), ("max_overlap_rel", f64),
        ("mean_overlap_rel", f64), ("unbalanced", f64))


class CrushDef(C.Structure):
    _fields_ = _fields(
        ("diameter", f64), ("platen_speed", f64), ("speed_fraction", f64), ("platen_friction", f64),
        ("force_drop", f64), ("split_fraction", f64), ("max_displacement", f64), ("dt_fraction", f64),
        ("sample_every", i64), ("size_index", i32), ("grain_index", i32), ("series", i32),
        ("random_orientation", i32), ("cookie", i32), ("reserved", i32))


class CrushStatus(C.Structure):
    _fields_ = _fields(
        ("done", i32), ("end_reason", i32), ("size_index", i32), ("grain_index", i32), ("series", i32),
        ("fragments", i32), ("breaks_tension", i32), ("breaks_compression", i32), ("breaks_shear", i32),
        ("bonds", i32), ("steps", i64), ("peak_step", i64), ("first_break_step", i64), ("diameter", f64),
        ("platen_speed", f64), ("dt", f64), ("gap0", f64), ("force", f64), ("stress", f64), ("displacement", f64),
        ("progress", f64), ("peak_force", f64), ("peak_stress", f64), ("peak_displacement", f64),
        ("first_break_force", f64), ("first_break_displacement", f64), ("largest_fragment", f64))


class OedometerDef(C.Structure):
    _fields_ = _fields(
        ("unload_to", f64), ("tolerance", f64), ("balance", f64), ("min_stage_steps", i64),
        ("max_stage_steps", i64), ("sieves", i32), ("series", i32), ("seed_index", i32), ("cookie", i32))


class OedometerStatus(C.Structure):
    _fields_ = _fields(
        ("done", i32), ("stage", i32), ("stages", i32), ("unloading", i32), ("last_balanced", i32),
        ("stages_capped", i32), ("series", i32), ("seed_index", i32), ("bonds_broken", i32), ("fragments", i32),
        ("stage_steps", i64), ("step", i64), ("target", f64), ("sigma_v", f64), ("sigma_v_bottom", f64),
        ("sigma_h", f64), ("k0", f64), ("void_ratio", f64), ("porosity", f64), ("width", f64), ("height", f64),
        ("unbalanced", f64), ("progress", f64), ("dt", f64))


class OedometerStage(C.Structure):
    _fields_ = _fields(
        ("stage", i32), ("unloading", i32), ("balanced", i32), ("bonds_broken", i32), ("fragments", i32),
        ("reserved", i32), ("stage_steps", i64), ("step", i64), ("target", f64), ("sigma_v", f64),
        ("sigma_v_bottom", f64), ("sigma_h", f64), ("k0", f64), ("void_ratio", f64), ("porosity", f64),
        ("width", f64), ("height", f64), ("hardin_br", f64), ("einav_br", f64), ("fractal_dimension", f64),
        ("unbalanced", f64))


# C struct name -> ctypes class (check_api.py compares the fields).
STRUCTS = {
    "brc_build_info_t": BuildInfo, "brc_config": Config, "brc_world_def": WorldDef,
    "brc_material_def": MaterialDef, "brc_bond_strength_def": BondStrengthDef,
    "brc_base_particle_def": BaseParticleDef, "brc_counts": Counts, "brc_step_stats": StepStats,
    "brc_time_step_check": TimeStepCheck, "brc_break_event": BreakEvent, "brc_wall_state": WallState,
    "brc_record_def": RecordDef, "brc_replay_result": ReplayResult, "brc_scenario_info": ScenarioInfo,
    "brc_protocol_status": ProtocolStatus, "brc_sample": Sample, "brc_crush_def": CrushDef,
    "brc_crush_status": CrushStatus, "brc_oedometer_def": OedometerDef, "brc_oedometer_status": OedometerStatus,
    "brc_oedometer_stage": OedometerStage,
}

P = C.POINTER
pf64, pi32, pi64, pu64 = P(f64), P(i32), P(i64), P(u64)
pu8 = P(C.c_uint8)
phandle = P(handle)
cstr = C.c_char_p  # const char* in
buf = C.c_char_p   # char* out (a create_string_buffer)

# name -> (restype, [argtypes]); every function of the header, in its order.
PROTOTYPES = {
    "brc_abi_version": (i32, []),
    "brc_version_string": (cstr, []),
    "brc_build_info": (status, [P(BuildInfo)]),
    "brc_last_error_message": (cstr, []),
    "brc_status_name": (cstr, [status]),
    "brc_struct_size": (status, [cstr, pi32]),
    "brc_world_def_default": (status, [P(WorldDef)]),
    "brc_material_def_default": (status, [P(MaterialDef)]),
    "brc_bond_strength_def_default": (status, [P(BondStrengthDef)]),
    "brc_base_particle_def_default": (status, [P(BaseParticleDef)]),
    "brc_world_create_abi": (status, [i32, P(WorldDef), phandle]),
    "brc_world_destroy": (status, [handle]),
    "brc_world_is_valid": (i32, [handle]),
    "brc_world_add_material": (status, [handle, P(MaterialDef), pi32]),
    "brc_world_add_bond_strength": (status, [handle, P(BondStrengthDef), pi32]),
    "brc_world_add_polygon": (status, [handle, pf64, i32, i32, pi32]),
    "brc_world_add_base_particle": (status, [handle, pf64, i32, P(BaseParticleDef), pi32, pi32]),
    "brc_world_add_base_particle_parts": (status, [handle, pf64, pi32, i32, P(BaseParticleDef), pi32, pi32]),
    "brc_world_add_bond": (status, [handle, i32, i32, f64, f64, f64, f64, f64, f64, i32, pi32]),
    "brc_world_add_box_walls": (status, [handle, f64, f64, f64, f64, i32, pi32]),
    "brc_world_set_wall": (status, [handle, i32, i32, f64, f64]),
    "brc_world_set_wall_servo": (status, [handle, i32, f64, f64, f64]),
    "brc_world_get_config": (status, [handle, P(Config)]),
    "brc_world_set_config": (status, [handle, P(Config)]),
    "brc_world_check_time_step": (status, [handle, P(TimeStepCheck)]),
    "brc_world_step": (status, [handle, i64]),
    "brc_world_get_counts": (status, [handle, P(Counts)]),
    "brc_world_get_step_stats": (status, [handle, P(StepStats)]),
    "brc_world_get_bodies": (status, [handle, i32] + [pf64] * 9 + [pi32]),
    "brc_world_get_body_properties": (status, [handle, i32, pf64, pf64, pf64, pf64, pi32, pi32, pi32]),
    "brc_world_get_vertex_offsets": (status, [handle, i32, pi32, pi32]),
    "brc_world_get_vertices": (status, [handle, i32, pf64, pi32]),
    "brc_world_get_contacts": (status, [handle, i32, pi32, pi32] + [pf64] * 8 + [pi32]),
    "brc_world_get_wall_contacts": (status, [handle, i32, pi32, pi32] + [pf64] * 8 + [pi32]),
    "brc_world_get_bonds": (status, [handle, i32, pi32, pi32, pi32, pi32, pf64, pf64, pf64, pf64, pi32]),
    "brc_world_get_break_events": (status, [handle, i32, i32, P(BreakEvent), pi32]),
    "brc_world_get_walls": (status, [handle, i32, P(WallState), pi32]),
    "brc_world_get_fragments": (status, [handle, i32, pi32, pi32, pi32]),
    "brc_world_state_hash": (status, [handle, pu64]),
    "brc_world_state_hash_hex": (status, [handle, buf, i32]),
    "brc_world_set_positions": (status, [handle, i32, i32, pf64, pf64, pf64]),
    "brc_world_set_velocities": (status, [handle, i32, i32, pf64, pf64, pf64]),
    "brc_world_save_checkpoint": (status, [handle, cstr]),
    "brc_world_load_checkpoint": (status, [handle, cstr]),
    "brc_world_save_checkpoint_buffer": (status, [handle, pu8, i64, pi64]),
    "brc_world_load_checkpoint_buffer": (status, [handle, pu8, i64]),
    "brc_record_def_default": (status, [P(RecordDef)]),
    "brc_record_start": (status, [handle, cstr, P(RecordDef)]),
    "brc_record_stop": (status, [handle]),
    "brc_record_active": (status, [handle, pi32]),
    "brc_replay": (status, [cstr, i32, P(ReplayResult)]),
    "brc_scenario_load_file": (status, [cstr, phandle]),
    "brc_scenario_load_string": (status, [cstr, phandle]),
    "brc_scenario_paper": (status, [i32, phandle]),
    "brc_scenario_destroy": (status, [handle]),
    "brc_scenario_is_valid": (i32, [handle]),
    "brc_scenario_get_info": (status, [handle, P(ScenarioInfo)]),
    "brc_scenario_get_test": (status, [handle, i32, pi32, pf64]),
    "brc_world_create_test_abi": (status, [i32, handle, i32, i32, phandle]),
    "brc_world_get_protocol_status": (status, [handle, P(ProtocolStatus)]),
    "brc_world_run_stage": (status, [handle, i64, pi64]),
    "brc_world_get_sample": (status, [handle, P(Sample)]),
    "brc_world_get_sample_csv": (status, [handle, buf, i32, pi32]),
    "brc_sample_csv_header": (status, [buf, i32, pi32]),
    "brc_crush_def_default": (status, [P(CrushDef)]),
    "brc_scenario_get_crush_def": (status, [handle, i32, P(CrushDef)]),
    "brc_world_create_crush_abi": (status, [i32, handle, P(CrushDef), i32, phandle]),
    "brc_world_get_crush_status": (status, [handle, P(CrushStatus)]),
    "brc_world_get_crush_curve": (status, [handle, i32, pf64, pf64, pi32]),
    "brc_world_get_fragment_sizes": (status, [handle, i32, pf64, pf64, pi32]),
    "brc_oedometer_def_default": (status, [P(OedometerDef)]),
    "brc_scenario_get_oedometer_def": (status, [handle, i32, P(OedometerDef)]),
    "brc_scenario_get_oedometer_stresses": (status, [handle, i32, pf64, pi32]),
    "brc_world_create_oedometer_abi": (status, [i32, handle, P(OedometerDef), pf64, i32, i32, phandle]),
    "brc_world_get_oedometer_status": (status, [handle, P(OedometerStatus)]),
    "brc_world_get_oedometer_stages": (status, [handle, i32, P(OedometerStage), pi32]),
}
