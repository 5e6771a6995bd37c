"""
    Breccia

Julia binding of breccia's C API (include/breccia/breccia.h) over `ccall`.

Two layers:
- `Breccia.LowLevel`-style functions named as in C (`brc_world_create`, ...): one
  `ccall` each, returning the `brc_status` (`Cint`). A ctest
  (capi/tools/check_api.py --julia) parses every `ccall` here and checks its
  name, return type and argument types against the header, and the mirror
  structs against the C structs, so this file cannot drift.
- `World`, `Scenario`: handles with finalizers; getters return fresh Julia
  arrays; a failing call throws `BrcError` with the library's message.

The library is `ENV["BRECCIA_LIBRARY"]` when set (before the package is first
loaded: precompilation keeps it), else `libbreccia` on the loader's path.
Units are SI; ids are 0-based as in C. See docs/bindings-julia.md.
"""
module Breccia

using Libdl

export World, Scenario, BrcError, valid, step!, add_material!, add_bond_strength!, add_polygon!,
       add_base_particle!, add_base_particle_parts!, add_bond!, add_box_walls!, set_wall!, set_wall_servo!,
       config, set_config!, check_time_step, counts, step_stats, bodies, body_properties, vertices, contacts,
       wall_contacts, bonds, break_events, walls, fragments, state_hash, state_hash_hex, set_positions!,
       set_velocities!, save_checkpoint, load_checkpoint!, checkpoint_bytes, load_checkpoint_bytes!,
       record_start!, record_stop!, recording, replay, protocol_status, run_stage!, sample, sample_csv,
       sample_csv_header, build_info, version, abi_version, tests, test_world

const libbreccia = get(ENV, "BRECCIA_LIBRARY", "libbreccia")

# ---- constants (breccia.h) -----------------------------------------------------------
const ABI_VERSION = 2
const BRC_OK = Cint(0)
const BRC_INVALID_ARGUMENT = Cint(1)
const BRC_OUT_OF_RANGE = Cint(2)
const BRC_BUFFER_TOO_SMALL = Cint(3)
const BRC_INVALID_HANDLE = Cint(4)
const BRC_FILE_ERROR = Cint(5)
const BRC_STATE_ERROR = Cint(6)
const BRC_REPLAY_MISMATCH = Cint(7)
const BRC_OUT_OF_MEMORY = Cint(8)
const BRC_INTERNAL_ERROR = Cint(9)
const SIMD = Dict(:auto => Int32(0), :scalar => Int32(1), :avx2 => Int32(2), :avx512 => Int32(3))
const LAW = Dict(:area_depth => Int32(0), :energy_conserving => Int32(1))
const WALL_MODE = Dict(:velocity => Int32(0), :stress => Int32(1))
const SPLIT = Dict(:none => Int32(0), :voronoi => Int32(1), :chords => Int32(2))
const STAGE = Dict(Int32(0) => :compaction, Int32(1) => :shear, Int32(2) => :done)
const CRUSH_END = Dict(Int32(0) => :none, Int32(1) => :force_drop, Int32(2) => :max_displacement, Int32(3) => :split)

# ---- mirror structs (field for field as in breccia.h) ---------------------------------
struct BrcBuildInfo
    abi_version::Int32
    version_major::Int32
    version_minor::Int32
    version_patch::Int32
    simd_available::Int32
    simd_selected::Int32
    openmp::Int32
    openmp_max_threads::Int32
    fast_math::Int32
    fma_contraction::Int32
    deterministic::Int32
    sizeof_pointer::Int32
    sizeof_status::Int32
    sizeof_build_info::Int32
    sizeof_config::Int32
    sizeof_world_def::Int32
    sizeof_material_def::Int32
    sizeof_bond_strength_def::Int32
    sizeof_base_particle_def::Int32
    sizeof_counts::Int32
    sizeof_step_stats::Int32
    sizeof_time_step_check::Int32
    sizeof_break_event::Int32
    sizeof_wall_state::Int32
    sizeof_record_def::Int32
    sizeof_replay_result::Int32
    sizeof_scenario_info::Int32
    sizeof_protocol_status::Int32
    sizeof_sample::Int32
    reserved::Int32
    compiler::NTuple{64,UInt8}
end

struct BrcConfig
    dt::Float64
    damp_t::Float64
    damp_r::Float64
    gravity_x::Float64
    gravity_y::Float64
    skin::Float64
    dt_safety::Float64
    contact_law::Int32
    threads::Int32
    simd::Int32
    cookie::Int32
end

struct BrcWorldDef
    config::BrcConfig
    seed::UInt64
    refuse_unsafe_dt::Int32
    cookie::Int32
end

struct BrcMaterialDef
    density::Float64
    kn::Float64
    ks::Float64
    mu::Float64
    cookie::Int32
    reserved::Int32
end

struct BrcBondStrengthDef
    sigma_t::Float64
    sigma_c::Float64
    cohesion::Float64
    mu_b::Float64
    cookie::Int32
    reserved::Int32
end

struct BrcBaseParticleDef
    lambda::Float64
    min_edge_fraction::Float64
    seed::UInt64
    material::Int32
    bond_strength::Int32
    split::Int32
    pieces::Int32
    cookie::Int32
    reserved::Int32
end

struct BrcCounts
    step::Int64
    time::Float64
    bodies::Int32
    vertices::Int32
    base_particles::Int32
    bonds::Int32
    bonds_intact::Int32
    contacts::Int32
    wall_contacts::Int32
    walls::Int32
    break_events::Int32
    materials::Int32
    bond_strengths::Int32
    reserved::Int32
end

struct BrcStepStats
    candidate_pairs::Int64
    bonds_broken::Int64
    max_depth::Float64
    mean_depth::Float64
    max_depth_rel::Float64
    mean_depth_rel::Float64
    rebuilt::Int32
    reserved::Int32
end

struct BrcTimeStepCheck
    dt::Float64
    dt_critical::Float64
    ratio::Float64
    body::Int32
    rotational::Int32
    unsafe::Int32
    warn::Int32
end

struct BrcBreakEvent
    step::Int64
    time::Float64
    bond::Int32
    base::Int32
    i::Int32
    j::Int32
    mode::Int32
    reserved::Int32
    sigma_tension::Float64
    sigma_compression::Float64
    tau::Float64
    sigma_n::Float64
end

struct BrcWallState
    normal_x::Float64
    normal_y::Float64
    offset::Float64
    velocity::Float64
    target_stress::Float64
    servo_alpha::Float64
    max_speed::Float64
    mu::Float64
    length::Float64
    force_n::Float64
    force_t::Float64
    stress::Float64
    mode::Int32
    material::Int32
    contacts::Int32
    reserved::Int32
end

struct BrcRecordDef
    hash_every::Int64
    checkpoint_every::Int64
    cookie::Int32
    reserved::Int32
end

struct BrcReplayResult
    identical::Int32
    diverged::Int32
    from_checkpoint::Int32
    reserved::Int32
    hashes_checked::Int64
    checkpoints_checked::Int64
    calls_applied::Int64
    start_step::Int64
    end_step::Int64
    divergent_step::Int64
    index::Int64
    index_step::Int64
    recorded_hash::UInt64
    replayed_hash::UInt64
    recorded_value::Float64
    replayed_value::Float64
    array::NTuple{64,UInt8}
    summary::NTuple{512,UInt8}
end

struct BrcScenarioInfo
    tests::Int32
    shear::Int32
    checkpoint_every::Int64
    name::NTuple{64,UInt8}
end

struct BrcProtocolStatus
    stage::Int32
    series::Int32
    shear::Int32
    reserved::Int32
    stage_steps::Int64
    sigma3::Float64
    progress::Float64
    axial_strain::Float64
    unbalanced::Float64
end

struct BrcSample
    step::Int64
    time::Float64
    stage::Int32
    contacts::Int32
    rattlers::Int32
    fragments::Int32
    breaks_tension::Int32
    breaks_compression::Int32
    breaks_shear::Int32
    reserved::Int32
    axial_strain::Float64
    volumetric_strain::Float64
    width::Float64
    height::Float64
    area::Float64
    sxx_boundary::Float64
    syy_boundary::Float64
    s1_boundary::Float64
    s3_boundary::Float64
    sin_phi_boundary::Float64
    sxx::Float64
    syy::Float64
    sxy::Float64
    s1::Float64
    s3::Float64
    sin_phi::Float64
    stress_angle::Float64
    z::Float64
    z_no_rattlers::Float64
    fabric_a::Float64
    fabric_theta::Float64
    a_n::Float64
    a_t::Float64
    eq7::Float64
    bonds_broken_pct::Float64
    particles_broken_pct::Float64
    kinetic_energy::Float64
    max_overlap_rel::Float64
    mean_overlap_rel::Float64
    unbalanced::Float64
end

struct BrcCrushDef
    diameter::Float64
    platen_speed::Float64
    speed_fraction::Float64
    platen_friction::Float64
    force_drop::Float64
    split_fraction::Float64
    max_displacement::Float64
    dt_fraction::Float64
    sample_every::Int64
    size_index::Int32
    grain_index::Int32
    series::Int32
    random_orientation::Int32
    cookie::Int32
    reserved::Int32
end

struct BrcCrushStatus
    done::Int32
    end_reason::Int32
    size_index::Int32
    grain_index::Int32
    series::Int32
    fragments::Int32
    breaks_tension::Int32
    breaks_compression::Int32
    breaks_shear::Int32
    bonds::Int32
    steps::Int64
    peak_step::Int64
    first_break_step::Int64
    diameter::Float64
    platen_speed::Float64
    dt::Float64
    gap0::Float64
    force::Float64
    stress::Float64
    displacement::Float64
    progress::Float64
    peak_force::Float64
    peak_stress::Float64
    peak_displacement::Float64
    first_break_force::Float64
    first_break_displacement::Float64
    largest_fragment::Float64
end

struct BrcOedometerDef
    unload_to::Float64
    tolerance::Float64
    balance::Float64
    min_stage_steps::Int64
    max_stage_steps::Int64
    sieves::Int32
    series::Int32
    seed_index::Int32
    cookie::Int32
end

struct BrcOedometerStatus
    done::Int32
    stage::Int32
    stages::Int32
    unloading::Int32
    last_balanced::Int32
    stages_capped::Int32
    series::Int32
    seed_index::Int32
    bonds_broken::Int32
    fragments::Int32
    stage_steps::Int64
    step::Int64
    target::Float64
    sigma_v::Float64
    sigma_v_bottom::Float64
    sigma_h::Float64
    k0::Float64
    void_ratio::Float64
    porosity::Float64
    width::Float64
    height::Float64
    unbalanced::Float64
    progress::Float64
    dt::Float64
end

struct BrcOedometerStage
    stage::Int32
    unloading::Int32
    balanced::Int32
    bonds_broken::Int32
    fragments::Int32
    reserved::Int32
    stage_steps::Int64
    step::Int64
    target::Float64
    sigma_v::Float64
    sigma_v_bottom::Float64
    sigma_h::Float64
    k0::Float64
    void_ratio::Float64
    porosity::Float64
    width::Float64
    height::Float64
    hardin_br::Float64
    einav_br::Float64
    fractal_dimension::Float64
    unbalanced::Float64
end
# ---- the C API, one ccall per function ---------------------------------------------------
brc_abi_version() =
    ccall((:brc_abi_version, libbreccia), Int32,
          ())
brc_version_string() =
    ccall((:brc_version_string, libbreccia), Cstring,
          ())
brc_build_info(out) =
    ccall((:brc_build_info, libbreccia), Cint,
          (Ref{BrcBuildInfo},),
          out)
brc_last_error_message() =
    ccall((:brc_last_error_message, libbreccia), Cstring,
          ())
brc_status_name(status) =
    ccall((:brc_status_name, libbreccia), Cstring,
          (Cint,),
          status)
brc_struct_size(name, out_size) =
    ccall((:brc_struct_size, libbreccia), Cint,
          (Cstring, Ref{Int32}),
          name, out_size)
brc_world_def_default(def) =
    ccall((:brc_world_def_default, libbreccia), Cint,
          (Ref{BrcWorldDef},),
          def)
brc_material_def_default(def) =
    ccall((:brc_material_def_default, libbreccia), Cint,
          (Ref{BrcMaterialDef},),
          def)
brc_bond_strength_def_default(def) =
    ccall((:brc_bond_strength_def_default, libbreccia), Cint,
          (Ref{BrcBondStrengthDef},),
          def)
brc_base_particle_def_default(def) =
    ccall((:brc_base_particle_def_default, libbreccia), Cint,
          (Ref{BrcBaseParticleDef},),
          def)
brc_world_create_abi(abi_version, def, out_world) =
    ccall((:brc_world_create_abi, libbreccia), Cint,
          (Int32, Ref{BrcWorldDef}, Ref{Ptr{Cvoid}}),
          abi_version, def, out_world)
# As the C header's inline wrapper: the ABI this package was written for.
brc_world_create(def, out_world) = brc_world_create_abi(Int32(ABI_VERSION), def, out_world)
brc_world_destroy(world) =
    ccall((:brc_world_destroy, libbreccia), Cint,
          (Ptr{Cvoid},),
          world)
brc_world_is_valid(world) =
    ccall((:brc_world_is_valid, libbreccia), Int32,
          (Ptr{Cvoid},),
          world)
brc_world_add_material(world, def, out_id) =
    ccall((:brc_world_add_material, libbreccia), Cint,
          (Ptr{Cvoid}, Ref{BrcMaterialDef}, Ref{Int32}),
          world, def, out_id)
brc_world_add_bond_strength(world, def, out_id) =
    ccall((:brc_world_add_bond_strength, libbreccia), Cint,
          (Ptr{Cvoid}, Ref{BrcBondStrengthDef}, Ref{Int32}),
          world, def, out_id)
brc_world_add_polygon(world, xy, vertex_count, material, out_body) =
    ccall((:brc_world_add_polygon, libbreccia), Cint,
          (Ptr{Cvoid}, Ptr{Float64}, Int32, Int32, Ref{Int32}),
          world, xy, vertex_count, material, out_body)
brc_world_add_base_particle(world, xy, vertex_count, def, out_first_body, out_body_count) =
    ccall((:brc_world_add_base_particle, libbreccia), Cint,
          (Ptr{Cvoid}, Ptr{Float64}, Int32, Ref{BrcBaseParticleDef}, Ref{Int32}, Ref{Int32}),
          world, xy, vertex_count, def, out_first_body, out_body_count)
brc_world_add_base_particle_parts(world, xy, part_offsets, part_count, def, out_first_body, out_body_count) =
    ccall((:brc_world_add_base_particle_parts, libbreccia), Cint,
          (Ptr{Cvoid}, Ptr{Float64}, Ptr{Int32}, Int32, Ref{BrcBaseParticleDef}, Ref{Int32}, Ref{Int32}),
          world, xy, part_offsets, part_count, def, out_first_body, out_body_count)
brc_world_add_bond(world, i, j, x0, y0, x1, y1, kn, ks, strength, out_bond) =
    ccall((:brc_world_add_bond, libbreccia), Cint,
          (Ptr{Cvoid}, Int32, Int32, Float64, Float64, Float64, Float64, Float64, Float64, Int32,
           Ref{Int32}),
          world, i, j, x0, y0, x1, y1, kn, ks, strength, out_bond)
brc_world_add_box_walls(world, x0, y0, x1, y1, material, out_first_wall) =
    ccall((:brc_world_add_box_walls, libbreccia), Cint,
          (Ptr{Cvoid}, Float64, Float64, Float64, Float64, Int32, Ref{Int32}),
          world, x0, y0, x1, y1, material, out_first_wall)
brc_world_set_wall(world, wall, mode, velocity, target_stress) =
    ccall((:brc_world_set_wall, libbreccia), Cint,
          (Ptr{Cvoid}, Int32, Int32, Float64, Float64),
          world, wall, mode, velocity, target_stress)
brc_world_set_wall_servo(world, wall, servo_alpha, max_speed, mu) =
    ccall((:brc_world_set_wall_servo, libbreccia), Cint,
          (Ptr{Cvoid}, Int32, Float64, Float64, Float64),
          world, wall, servo_alpha, max_speed, mu)
brc_world_get_config(world, out) =
    ccall((:brc_world_get_config, libbreccia), Cint,
          (Ptr{Cvoid}, Ref{BrcConfig}),
          world, out)
brc_world_set_config(world, config) =
    ccall((:brc_world_set_config, libbreccia), Cint,
          (Ptr{Cvoid}, Ref{BrcConfig}),
          world, config)
brc_world_check_time_step(world, out) =
    ccall((:brc_world_check_time_step, libbreccia), Cint,
          (Ptr{Cvoid}, Ref{BrcTimeStepCheck}),
          world, out)
brc_world_step(world, steps) =
    ccall((:brc_world_step, libbreccia), Cint,
          (Ptr{Cvoid}, Int64),
          world, steps)
brc_world_get_counts(world, out) =
    ccall((:brc_world_get_counts, libbreccia), Cint,
          (Ptr{Cvoid}, Ref{BrcCounts}),
          world, out)
brc_world_get_step_stats(world, out) =
    ccall((:brc_world_get_step_stats, libbreccia), Cint,
          (Ptr{Cvoid}, Ref{BrcStepStats}),
          world, out)
brc_world_get_bodies(world, capacity, x, y, angle, vx, vy, omega, fx, fy, torque, count) =
    ccall((:brc_world_get_bodies, libbreccia), Cint,
          (Ptr{Cvoid}, Int32, Ptr{Float64}, Ptr{Float64}, Ptr{Float64}, Ptr{Float64}, Ptr{Float64},
           Ptr{Float64}, Ptr{Float64}, Ptr{Float64}, Ptr{Float64}, Ref{Int32}),
          world, capacity, x, y, angle, vx, vy, omega, fx, fy, torque, count)
brc_world_get_body_properties(world, capacity, mass, inertia, area, radius, material, base, count) =
    ccall((:brc_world_get_body_properties, libbreccia), Cint,
          (Ptr{Cvoid}, Int32, Ptr{Float64}, Ptr{Float64}, Ptr{Float64}, Ptr{Float64}, Ptr{Int32},
           Ptr{Int32}, Ref{Int32}),
          world, capacity, mass, inertia, area, radius, material, base, count)
brc_world_get_vertex_offsets(world, capacity, offsets, count) =
    ccall((:brc_world_get_vertex_offsets, libbreccia), Cint,
          (Ptr{Cvoid}, Int32, Ptr{Int32}, Ref{Int32}),
          world, capacity, offsets, count)
brc_world_get_vertices(world, capacity, xy, count) =
    ccall((:brc_world_get_vertices, libbreccia), Cint,
          (Ptr{Cvoid}, Int32, Ptr{Float64}, Ref{Int32}),
          world, capacity, xy, count)
brc_world_get_contacts(world, capacity, i, j, fn, ft, nx, ny, px, py, depth, area, count) =
    ccall((:brc_world_get_contacts, libbreccia), Cint,
          (Ptr{Cvoid}, Int32, Ptr{Int32}, Ptr{Int32}, Ptr{Float64}, Ptr{Float64}, Ptr{Float64},
           Ptr{Float64}, Ptr{Float64}, Ptr{Float64}, Ptr{Float64}, Ptr{Float64}, Ref{Int32}),
          world, capacity, i, j, fn, ft, nx, ny, px, py, depth, area, count)
brc_world_get_wall_contacts(world, capacity, wall, body, fn, ft, nx, ny, px, py, depth, area, count) =
    ccall((:brc_world_get_wall_contacts, libbreccia), Cint,
          (Ptr{Cvoid}, Int32, Ptr{Int32}, Ptr{Int32}, Ptr{Float64}, Ptr{Float64}, Ptr{Float64},
           Ptr{Float64}, Ptr{Float64}, Ptr{Float64}, Ptr{Float64}, Ptr{Float64}, Ref{Int32}),
          world, capacity, wall, body, fn, ft, nx, ny, px, py, depth, area, count)
brc_world_get_bonds(world, capacity, i, j, base, mode, fn, fs, moment, length, count) =
    ccall((:brc_world_get_bonds, libbreccia), Cint,
          (Ptr{Cvoid}, Int32, Ptr{Int32}, Ptr{Int32}, Ptr{Int32}, Ptr{Int32}, Ptr{Float64}, Ptr{Float64},
           Ptr{Float64}, Ptr{Float64}, Ref{Int32}),
          world, capacity, i, j, base, mode, fn, fs, moment, length, count)
brc_world_get_break_events(world, first, capacity, events, count) =
    ccall((:brc_world_get_break_events, libbreccia), Cint,
          (Ptr{Cvoid}, Int32, Int32, Ptr{BrcBreakEvent}, Ref{Int32}),
          world, first, capacity, events, count)
brc_world_get_walls(world, capacity, walls, count) =
    ccall((:brc_world_get_walls, libbreccia), Cint,
          (Ptr{Cvoid}, Int32, Ptr{BrcWallState}, Ref{Int32}),
          world, capacity, walls, count)
brc_world_get_fragments(world, capacity, label, count, fragment_count) =
    ccall((:brc_world_get_fragments, libbreccia), Cint,
          (Ptr{Cvoid}, Int32, Ptr{Int32}, Ref{Int32}, Ref{Int32}),
          world, capacity, label, count, fragment_count)
brc_world_state_hash(world, out_hash) =
    ccall((:brc_world_state_hash, libbreccia), Cint,
          (Ptr{Cvoid}, Ref{UInt64}),
          world, out_hash)
brc_world_state_hash_hex(world, buffer, capacity) =
    ccall((:brc_world_state_hash_hex, libbreccia), Cint,
          (Ptr{Cvoid}, Ptr{UInt8}, Int32),
          world, buffer, capacity)
brc_world_set_positions(world, first, count, x, y, angle) =
    ccall((:brc_world_set_positions, libbreccia), Cint,
          (Ptr{Cvoid}, Int32, Int32, Ptr{Float64}, Ptr{Float64}, Ptr{Float64}),
          world, first, count, x, y, angle)
brc_world_set_velocities(world, first, count, vx, vy, omega) =
    ccall((:brc_world_set_velocities, libbreccia), Cint,
          (Ptr{Cvoid}, Int32, Int32, Ptr{Float64}, Ptr{Float64}, Ptr{Float64}),
          world, first, count, vx, vy, omega)
brc_world_save_checkpoint(world, path) =
    ccall((:brc_world_save_checkpoint, libbreccia), Cint,
          (Ptr{Cvoid}, Cstring),
          world, path)
brc_world_load_checkpoint(world, path) =
    ccall((:brc_world_load_checkpoint, libbreccia), Cint,
          (Ptr{Cvoid}, Cstring),
          world, path)
brc_world_save_checkpoint_buffer(world, buffer, capacity, size) =
    ccall((:brc_world_save_checkpoint_buffer, libbreccia), Cint,
          (Ptr{Cvoid}, Ptr{UInt8}, Int64, Ref{Int64}),
          world, buffer, capacity, size)
brc_world_load_checkpoint_buffer(world, buffer, size) =
    ccall((:brc_world_load_checkpoint_buffer, libbreccia), Cint,
          (Ptr{Cvoid}, Ptr{UInt8}, Int64),
          world, buffer, size)
brc_record_def_default(def) =
    ccall((:brc_record_def_default, libbreccia), Cint,
          (Ref{BrcRecordDef},),
          def)
brc_record_start(world, path, def) =
    ccall((:brc_record_start, libbreccia), Cint,
          (Ptr{Cvoid}, Cstring, Ref{BrcRecordDef}),
          world, path, def)
brc_record_stop(world) =
    ccall((:brc_record_stop, libbreccia), Cint,
          (Ptr{Cvoid},),
          world)
brc_record_active(world, out_active) =
    ccall((:brc_record_active, libbreccia), Cint,
          (Ptr{Cvoid}, Ref{Int32}),
          world, out_active)
brc_replay(path, from_checkpoint, out) =
    ccall((:brc_replay, libbreccia), Cint,
          (Cstring, Int32, Ref{BrcReplayResult}),
          path, from_checkpoint, out)
brc_scenario_load_file(path, out_scenario) =
    ccall((:brc_scenario_load_file, libbreccia), Cint,
          (Cstring, Ref{Ptr{Cvoid}}),
          path, out_scenario)
brc_scenario_load_string(toml, out_scenario) =
    ccall((:brc_scenario_load_string, libbreccia), Cint,
          (Cstring, Ref{Ptr{Cvoid}}),
          toml, out_scenario)
brc_scenario_paper(quick, out_scenario) =
    ccall((:brc_scenario_paper, libbreccia), Cint,
          (Int32, Ref{Ptr{Cvoid}}),
          quick, out_scenario)
brc_scenario_destroy(scenario) =
    ccall((:brc_scenario_destroy, libbreccia), Cint,
          (Ptr{Cvoid},),
          scenario)
brc_scenario_is_valid(scenario) =
    ccall((:brc_scenario_is_valid, libbreccia), Int32,
          (Ptr{Cvoid},),
          scenario)
brc_scenario_get_info(scenario, out) =
    ccall((:brc_scenario_get_info, libbreccia), Cint,
          (Ptr{Cvoid}, Ref{BrcScenarioInfo}),
          scenario, out)
brc_scenario_get_test(scenario, index, out_series, out_sigma3) =
    ccall((:brc_scenario_get_test, libbreccia), Cint,
          (Ptr{Cvoid}, Int32, Ref{Int32}, Ref{Float64}),
          scenario, index, out_series, out_sigma3)
brc_world_create_test_abi(abi_version, scenario, index, threads, out_world) =
    ccall((:brc_world_create_test_abi, libbreccia), Cint,
          (Int32, Ptr{Cvoid}, Int32, Int32, Ref{Ptr{Cvoid}}),
          abi_version, scenario, index, threads, out_world)
brc_world_create_test(scenario, index, threads, out_world) =
    brc_world_create_test_abi(Int32(ABI_VERSION), scenario, index, threads, out_world)
brc_world_get_protocol_status(world, out) =
    ccall((:brc_world_get_protocol_status, libbreccia), Cint,
          (Ptr{Cvoid}, Ref{BrcProtocolStatus}),
          world, out)
brc_world_run_stage(world, max_steps, out_steps) =
    ccall((:brc_world_run_stage, libbreccia), Cint,
          (Ptr{Cvoid}, Int64, Ref{Int64}),
          world, max_steps, out_steps)
brc_world_get_sample(world, out) =
    ccall((:brc_world_get_sample, libbreccia), Cint,
          (Ptr{Cvoid}, Ref{BrcSample}),
          world, out)
brc_world_get_sample_csv(world, buffer, capacity, length) =
    ccall((:brc_world_get_sample_csv, libbreccia), Cint,
          (Ptr{Cvoid}, Ptr{UInt8}, Int32, Ref{Int32}),
          world, buffer, capacity, length)
brc_sample_csv_header(buffer, capacity, length) =
    ccall((:brc_sample_csv_header, libbreccia), Cint,
          (Ptr{UInt8}, Int32, Ref{Int32}),
          buffer, capacity, length)
brc_crush_def_default(def) =
    ccall((:brc_crush_def_default, libbreccia), Cint,
          (Ref{BrcCrushDef},),
          def)
brc_scenario_get_crush_def(scenario, index, out) =
    ccall((:brc_scenario_get_crush_def, libbreccia), Cint,
          (Ptr{Cvoid}, Int32, Ref{BrcCrushDef}),
          scenario, index, out)
brc_world_create_crush_abi(abi_version, scenario, def, threads, out_world) =
    ccall((:brc_world_create_crush_abi, libbreccia), Cint,
          (Int32, Ptr{Cvoid}, Ref{BrcCrushDef}, Int32, Ref{Ptr{Cvoid}}),
          abi_version, scenario, def, threads, out_world)
brc_world_create_crush(scenario, def, threads, out_world) =
    brc_world_create_crush_abi(Int32(ABI_VERSION), scenario, def, threads, out_world)
brc_world_get_crush_status(world, out) =
    ccall((:brc_world_get_crush_status, libbreccia), Cint,
          (Ptr{Cvoid}, Ref{BrcCrushStatus}),
          world, out)
brc_world_get_crush_curve(world, capacity, displacement, force, count) =
    ccall((:brc_world_get_crush_curve, libbreccia), Cint,
          (Ptr{Cvoid}, Int32, Ptr{Float64}, Ptr{Float64}, Ref{Int32}),
          world, capacity, displacement, force, count)
brc_world_get_fragment_sizes(world, capacity, area, diameter, count) =
    ccall((:brc_world_get_fragment_sizes, libbreccia), Cint,
          (Ptr{Cvoid}, Int32, Ptr{Float64}, Ptr{Float64}, Ref{Int32}),
          world, capacity, area, diameter, count)

brc_oedometer_def_default(def) =
    ccall((:brc_oedometer_def_default, libbreccia), Cint,
          (Ref{BrcOedometerDef},),
          def)
brc_scenario_get_oedometer_def(scenario, index, out) =
    ccall((:brc_scenario_get_oedometer_def, libbreccia), Cint,
          (Ptr{Cvoid}, Int32, Ref{BrcOedometerDef}),
          scenario, index, out)
brc_scenario_get_oedometer_stresses(scenario, capacity, stresses, count) =
    ccall((:brc_scenario_get_oedometer_stresses, libbreccia), Cint,
          (Ptr{Cvoid}, Int32, Ptr{Float64}, Ref{Int32}),
          scenario, capacity, stresses, count)
brc_world_create_oedometer_abi(abi_version, scenario, def, stresses, stress_count, threads, out_world) =
    ccall((:brc_world_create_oedometer_abi, libbreccia), Cint,
          (Int32, Ptr{Cvoid}, Ref{BrcOedometerDef}, Ptr{Float64}, Int32, Int32, Ref{Ptr{Cvoid}}),
          abi_version, scenario, def, stresses, stress_count, threads, out_world)
brc_world_create_oedometer(scenario, def, stresses, stress_count, threads, out_world) =
    brc_world_create_oedometer_abi(Int32(ABI_VERSION), scenario, def, stresses, stress_count, threads,
                                   out_world)
brc_world_get_oedometer_status(world, out) =
    ccall((:brc_world_get_oedometer_status, libbreccia), Cint,
          (Ptr{Cvoid}, Ref{BrcOedometerStatus}),
          world, out)
brc_world_get_oedometer_stages(world, capacity, stages, count) =
    ccall((:brc_world_get_oedometer_stages, libbreccia), Cint,
          (Ptr{Cvoid}, Int32, Ptr{BrcOedometerStage}, Ref{Int32}),
          world, capacity, stages, count)
# ---- errors ---------------------------------------------------------------------------------

"""A C API call failed: `status` is the brc_status, `msg` the library's message."""
struct BrcError <: Exception
    status::Cint
    msg::String
end
Base.showerror(io::IO, e::BrcError) =
    print(io, "BrcError(", unsafe_string(brc_status_name(e.status)), "): ", e.msg)

last_error() = unsafe_string(brc_last_error_message())
check(status::Cint) = status == BRC_OK ? nothing : throw(BrcError(status, last_error()))

"""A copy of `s` with some fields replaced (the mirror structs are immutable)."""
function setfields(s::T; kw...) where {T}
    T((haskey(kw, f) ? convert(fieldtype(T, f), kw[f]) : getfield(s, f) for f in fieldnames(T))...)
end

function defaults(::Type{T}, f) where {T}
    r = Ref{T}()
    check(f(r))
    r[]
end

chars(t::NTuple{N,UInt8}) where {N} = String(UInt8[c for c in t if c != 0x00])

version() = unsafe_string(brc_version_string())
abi_version() = Int(brc_abi_version())
function build_info()
    r = Ref{BrcBuildInfo}()
    check(brc_build_info(r))
    r[]
end

function __init__()
    a = try
        brc_abi_version()
    catch e
        @warn "Breccia: cannot load $libbreccia (set BRECCIA_LIBRARY)" exception = e
        return
    end
    a == ABI_VERSION || error("Breccia: $libbreccia has ABI $a, this package needs $ABI_VERSION")
    b = build_info()
    for (T, n) in ((BrcConfig, b.sizeof_config), (BrcWorldDef, b.sizeof_world_def),
                   (BrcCounts, b.sizeof_counts), (BrcSample, b.sizeof_sample),
                   (BrcBreakEvent, b.sizeof_break_event), (BrcWallState, b.sizeof_wall_state),
                   (BrcReplayResult, b.sizeof_replay_result), (BrcBuildInfo, b.sizeof_build_info))
        sizeof(T) == n || error("Breccia: sizeof($T) is $(sizeof(T)), the library's is $n")
    end
end

# ---- worlds ---------------------------------------------------------------------------------

"""
    World(; dt, damp_t, damp_r, gravity=(gx, gy), skin, threads, simd=:auto, seed=0)

An empty world (or, from `test_world`, a protocol world). Freed by its
finalizer or by `close(w)`.
"""
mutable struct World
    handle::Ptr{Cvoid}
    function World(h::Ptr{Cvoid})
        w = new(h)
        finalizer(close, w)
    end
end

function config_with(c::BrcConfig; kw...)
    fields = Dict{Symbol,Any}()
    for (k, v) in kw
        if k == :gravity
            fields[:gravity_x], fields[:gravity_y] = v
        elseif k == :simd
            fields[:simd] = v isa Symbol ? SIMD[v] : v
        elseif k == :contact_law
            fields[:contact_law] = v isa Symbol ? LAW[v] : v
        else
            fields[k] = v
        end
    end
    setfields(c; fields...)
end

function World(; seed::Integer=0, refuse_unsafe_dt::Bool=true, kw...)
    d = defaults(BrcWorldDef, brc_world_def_default)
    d = setfields(d; config=config_with(d.config; kw...), seed=UInt64(seed),
                  refuse_unsafe_dt=Int32(refuse_unsafe_dt))
    out = Ref{Ptr{Cvoid}}(C_NULL)
    check(brc_world_create(Ref(d), out))
    World(out[])
end

function Base.close(w::World)
    if w.handle != C_NULL
        h, w.handle = w.handle, C_NULL
        check(brc_world_destroy(h))
    end
    nothing
end

"""Whether the world's handle is live (brc_world_is_valid)."""
valid(w::World) = brc_world_is_valid(w.handle) == 1

"""`xy`: a 2×n matrix (or a vector of (x, y)) of world-frame vertices, m."""
points(xy::AbstractMatrix) = (size(xy, 1) == 2 || throw(ArgumentError("xy must be 2×n")); Vector{Float64}(vec(xy)))
points(xy::AbstractVector) = Float64[c for p in xy for c in p]

function add_material!(w::World; kw...)
    d = setfields(defaults(BrcMaterialDef, brc_material_def_default); kw...)
    id = Ref{Int32}(0)
    check(brc_world_add_material(w.handle, Ref(d), id))
    Int(id[])
end

function add_bond_strength!(w::World; kw...)
    d = setfields(defaults(BrcBondStrengthDef, brc_bond_strength_def_default); kw...)
    id = Ref{Int32}(0)
    check(brc_world_add_bond_strength(w.handle, Ref(d), id))
    Int(id[])
end

function add_polygon!(w::World, xy; material::Integer=0)
    p = points(xy)
    id = Ref{Int32}(0)
    check(brc_world_add_polygon(w.handle, p, Int32(length(p) ÷ 2), Int32(material), id))
    Int(id[])
end

function base_def(; material=0, bond_strength=0, split=:voronoi, pieces=4, seed=0, kw...)
    d = defaults(BrcBaseParticleDef, brc_base_particle_def_default)
    setfields(d; material=material, bond_strength=bond_strength,
              split=split isa Symbol ? SPLIT[split] : split, pieces=pieces, seed=UInt64(seed), kw...)
end

"""A breakable particle: `xy` split into bonded pieces. Returns the range of body ids."""
function add_base_particle!(w::World, xy; kw...)
    p = points(xy)
    d = base_def(; kw...)
    first, n = Ref{Int32}(0), Ref{Int32}(0)
    check(brc_world_add_base_particle(w.handle, p, Int32(length(p) ÷ 2), Ref(d), first, n))
    first[]:(first[] + n[] - 1)
end

function add_base_particle_parts!(w::World, parts; kw...)
    ps = [points(p) for p in parts]
    offsets = Int32[0; cumsum([length(p) ÷ 2 for p in ps])]
    xy = reduce(vcat, ps; init=Float64[])
    d = base_def(; kw...)
    first, n = Ref{Int32}(0), Ref{Int32}(0)
    check(brc_world_add_base_particle_parts(w.handle, xy, offsets, Int32(length(ps)), Ref(d), first, n))
    first[]:(first[] + n[] - 1)
end

function add_bond!(w::World, i, j, p0, p1, kn, ks; strength::Integer=0)
    id = Ref{Int32}(0)
    check(brc_world_add_bond(w.handle, Int32(i), Int32(j), p0[1], p0[2], p1[1], p1[2], kn, ks,
                             Int32(strength), id))
    Int(id[])
end

function add_box_walls!(w::World, x0, y0, x1, y1; material::Integer=0)
    id = Ref{Int32}(0)
    check(brc_world_add_box_walls(w.handle, x0, y0, x1, y1, Int32(material), id))
    Int(id[])
end

set_wall!(w::World, wall; mode=:velocity, velocity=0.0, target_stress=0.0) =
    check(brc_world_set_wall(w.handle, Int32(wall), mode isa Symbol ? WALL_MODE[mode] : Int32(mode),
                             velocity, target_stress))
set_wall_servo!(w::World, wall; servo_alpha, max_speed, mu=0.0) =
    check(brc_world_set_wall_servo(w.handle, Int32(wall), servo_alpha, max_speed, mu))

function config(w::World)
    r = Ref{BrcConfig}()
    check(brc_world_get_config(w.handle, r))
    r[]
end
set_config!(w::World; kw...) = check(brc_world_set_config(w.handle, Ref(config_with(config(w); kw...))))

function check_time_step(w::World)
    r = Ref{BrcTimeStepCheck}()
    check(brc_world_check_time_step(w.handle, r))
    r[]
end

step!(w::World, n::Integer=1) = check(brc_world_step(w.handle, Int64(n)))

function counts(w::World)
    r = Ref{BrcCounts}()
    check(brc_world_get_counts(w.handle, r))
    r[]
end

function step_stats(w::World)
    r = Ref{BrcStepStats}()
    check(brc_world_get_step_stats(w.handle, r))
    r[]
end

# Size query with every array NULL, then one fill.
function arrays(f, w::World, names, types; lead=())
    n = Ref{Int32}(0)
    check(f(w.handle, lead..., Int32(0), (C_NULL for _ in names)..., n))
    out = [Vector{T}(undef, n[]) for T in types]
    check(f(w.handle, lead..., n[], (n[] == 0 ? C_NULL : a for a in out)..., n))
    NamedTuple{Tuple(names)}(Tuple(out))
end

bodies(w::World) = arrays(brc_world_get_bodies, w, (:x, :y, :angle, :vx, :vy, :omega, :fx, :fy, :torque),
                          fill(Float64, 9))
body_properties(w::World) = arrays(brc_world_get_body_properties, w,
                                   (:mass, :inertia, :area, :radius, :material, :base),
                                   (Float64, Float64, Float64, Float64, Int32, Int32))
const CONTACT_FIELDS = (:fn, :ft, :nx, :ny, :px, :py, :depth, :area)
contacts(w::World) = arrays(brc_world_get_contacts, w, (:i, :j, CONTACT_FIELDS...),
                            (Int32, Int32, fill(Float64, 8)...))
wall_contacts(w::World) = arrays(brc_world_get_wall_contacts, w, (:wall, :body, CONTACT_FIELDS...),
                                 (Int32, Int32, fill(Float64, 8)...))
bonds(w::World) = arrays(brc_world_get_bonds, w, (:i, :j, :base, :mode, :fn, :fs, :moment, :length),
                         (Int32, Int32, Int32, Int32, Float64, Float64, Float64, Float64))

"""(xy, offsets): world-frame vertices as a 2×nv matrix, and per-body offsets (0-based, bodies + 1)."""
function vertices(w::World)
    n = Ref{Int32}(0)
    check(brc_world_get_vertex_offsets(w.handle, Int32(0), C_NULL, n))
    offsets = Vector{Int32}(undef, n[])
    check(brc_world_get_vertex_offsets(w.handle, n[], offsets, n))
    check(brc_world_get_vertices(w.handle, Int32(0), C_NULL, n))
    xy = Matrix{Float64}(undef, 2, n[])
    check(brc_world_get_vertices(w.handle, n[], n[] == 0 ? C_NULL : xy, n))
    xy, offsets
end

function records(f, ::Type{T}, w::World, lead...) where {T}
    n = Ref{Int32}(0)
    check(f(w.handle, lead..., Int32(0), Ptr{T}(C_NULL), n))
    out = Vector{T}(undef, n[])
    n[] > 0 && check(f(w.handle, lead..., n[], pointer(out), n))
    out
end
break_events(w::World; first::Integer=0) =
    records(brc_world_get_break_events, BrcBreakEvent, w, Int32(first))
walls(w::World) = records(brc_world_get_walls, BrcWallState, w)

function fragments(w::World)
    n, nf = Ref{Int32}(0), Ref{Int32}(0)
    check(brc_world_get_fragments(w.handle, Int32(0), C_NULL, n, nf))
    labels = Vector{Int32}(undef, n[])
    check(brc_world_get_fragments(w.handle, n[], n[] == 0 ? C_NULL : labels, n, nf))
    labels, Int(nf[])
end

function state_hash(w::World)
    h = Ref{UInt64}(0)
    check(brc_world_state_hash(w.handle, h))
    h[]
end

function state_hash_hex(w::World)
    buf = Vector{UInt8}(undef, 17)
    check(brc_world_state_hash_hex(w.handle, buf, Int32(17)))
    String(buf[1:16])
end

function set_arrays(f, w::World, first, vals)
    n = Int32(something((length(v) for v in vals if v !== nothing), 0))
    arrs = [v === nothing ? C_NULL : Vector{Float64}(v) for v in vals]
    check(f(w.handle, Int32(first), n, arrs...))
end
set_positions!(w::World; x=nothing, y=nothing, angle=nothing, first=0) =
    set_arrays(brc_world_set_positions, w, first, (x, y, angle))
set_velocities!(w::World; vx=nothing, vy=nothing, omega=nothing, first=0) =
    set_arrays(brc_world_set_velocities, w, first, (vx, vy, omega))

# ---- files -------------------------------------------------------------------------------------

save_checkpoint(w::World, path::AbstractString) = check(brc_world_save_checkpoint(w.handle, path))
load_checkpoint!(w::World, path::AbstractString) = check(brc_world_load_checkpoint(w.handle, path))

function checkpoint_bytes(w::World)
    n = Ref{Int64}(0)
    check(brc_world_save_checkpoint_buffer(w.handle, C_NULL, Int64(0), n))
    buf = Vector{UInt8}(undef, n[])
    check(brc_world_save_checkpoint_buffer(w.handle, buf, n[], n))
    buf
end
load_checkpoint_bytes!(w::World, data::Vector{UInt8}) =
    check(brc_world_load_checkpoint_buffer(w.handle, data, Int64(length(data))))

function record_start!(w::World, path::AbstractString; hash_every=nothing, checkpoint_every=nothing)
    d = defaults(BrcRecordDef, brc_record_def_default)
    hash_every === nothing || (d = setfields(d; hash_every=hash_every))
    checkpoint_every === nothing || (d = setfields(d; checkpoint_every=checkpoint_every))
    check(brc_record_start(w.handle, path, Ref(d)))
end
record_stop!(w::World) = check(brc_record_stop(w.handle))
function recording(w::World)
    a = Ref{Int32}(0)
    check(brc_record_active(w.handle, a))
    a[] == 1
end

"""Replays a run record; returns the BrcReplayResult, or throws BrcError if it diverged."""
function replay(path::AbstractString; from_checkpoint::Integer=0)
    r = Ref{BrcReplayResult}()
    check(brc_replay(path, Int32(from_checkpoint), r))
    r[]
end

# ---- scenarios and protocol worlds ----------------------------------------------------------------

mutable struct Scenario
    handle::Ptr{Cvoid}
    function Scenario(h::Ptr{Cvoid})
        s = new(h)
        finalizer(close, s)
    end
end

function Scenario(path::AbstractString)
    out = Ref{Ptr{Cvoid}}(C_NULL)
    check(brc_scenario_load_file(path, out))
    Scenario(out[])
end
function Scenario(; toml=nothing, paper_quick=nothing)
    out = Ref{Ptr{Cvoid}}(C_NULL)
    if toml !== nothing
        check(brc_scenario_load_string(toml, out))
    else
        check(brc_scenario_paper(Int32(paper_quick === true), out))
    end
    Scenario(out[])
end

function Base.close(s::Scenario)
    if s.handle != C_NULL
        h, s.handle = s.handle, C_NULL
        check(brc_scenario_destroy(h))
    end
    nothing
end

"""Whether the scenario's handle is live (brc_scenario_is_valid)."""
valid(s::Scenario) = brc_scenario_is_valid(s.handle) == 1

function Base.getproperty(s::Scenario, name::Symbol)
    name === :handle && return getfield(s, :handle)
    name === :info || return getfield(s, name)
    r = Ref{BrcScenarioInfo}()
    check(brc_scenario_get_info(getfield(s, :handle), r))
    r[]
end

"""The campaign's tests: a vector of (series::Char, sigma3 in Pa)."""
function tests(s::Scenario)
    map(0:(s.info.tests - 1)) do k
        series, sigma3 = Ref{Int32}(0), Ref{Float64}(0)
        check(brc_scenario_get_test(s.handle, Int32(k), series, sigma3))
        (Char(series[]), sigma3[])
    end
end

"""The protocol world of test `index` (0-based)."""
function test_world(s::Scenario, index::Integer=0; threads::Integer=1)
    out = Ref{Ptr{Cvoid}}(C_NULL)
    check(brc_world_create_test(s.handle, Int32(index), Int32(threads), out))
    World(out[])
end

function protocol_status(w::World)
    r = Ref{BrcProtocolStatus}()
    check(brc_world_get_protocol_status(w.handle, r))
    r[]
end

function run_stage!(w::World; max_steps::Integer=typemax(Int64))
    n = Ref{Int64}(0)
    check(brc_world_run_stage(w.handle, Int64(max_steps), n))
    Int(n[])
end

function sample(w::World)
    r = Ref{BrcSample}()
    check(brc_world_get_sample(w.handle, r))
    r[]
end

function text(f, args...)
    n = Ref{Int32}(0)
    check(f(args..., C_NULL, Int32(0), n))
    buf = Vector{UInt8}(undef, n[] + 1)
    check(f(args..., buf, n[] + Int32(1), n))
    String(buf[1:n[]])
end
sample_csv(w::World) = text(brc_world_get_sample_csv, w.handle)
sample_csv_header() = text(brc_sample_csv_header)

end # module
