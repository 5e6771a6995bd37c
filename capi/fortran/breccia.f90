! breccia: the Fortran binding of the C API (include/breccia/breccia.h).
!
! Two layers in one module:
!  - the C API itself through ISO_C_BINDING: every function under its C name
!    (brc_world_create_abi, ...), every struct as a bind(c) type, every constant.
!    This part is generated from the header by capi/tools/gen_fortran.py, and a
!    ctest checks that it is up to date, so it cannot drift;
!  - a Fortran layer: brc_world_t and brc_scenario_t wrap the handles with
!    type-bound procedures that take Fortran arrays and strings, allocate the
!    outputs, and convert strings explicitly (f_string, c_string).
! Every procedure returns the brc_status (BRC_OK = 0); brc_error_message()
! gives the message of the last failure on this thread. Units are SI; ids are
! 0-based, as in C. See docs/bindings-fortran.md.
module breccia
  use, intrinsic :: iso_c_binding
  implicit none
  private

  public :: c_string, f_string, brc_error_message, brc_version, brc_status_text

  ! strlen from the C library, to convert the library's strings.
  interface
    function c_strlen(s) bind(c, name="strlen") result(n)
      import :: c_ptr, c_size_t
      type(c_ptr), value :: s
      integer(c_size_t) :: n
    end function c_strlen
  end interface

  ! ---- BEGIN GENERATED (capi/tools/gen_fortran.py) ----
  ! Constants of breccia.h (BRC_ABI_VERSION is BRECCIA_ABI_VERSION here: Fortran
  ! names are case-insensitive and brc_abi_version is a function).
  integer(c_int), parameter, public :: BRC_OK = 0
  integer(c_int), parameter, public :: BRC_INVALID_ARGUMENT = 1
  integer(c_int), parameter, public :: BRC_OUT_OF_RANGE = 2
  integer(c_int), parameter, public :: BRC_BUFFER_TOO_SMALL = 3
  integer(c_int), parameter, public :: BRC_INVALID_HANDLE = 4
  integer(c_int), parameter, public :: BRC_FILE_ERROR = 5
  integer(c_int), parameter, public :: BRC_STATE_ERROR = 6
  integer(c_int), parameter, public :: BRC_REPLAY_MISMATCH = 7
  integer(c_int), parameter, public :: BRC_OUT_OF_MEMORY = 8
  integer(c_int), parameter, public :: BRC_INTERNAL_ERROR = 9
  integer(c_int), parameter, public :: BRC_SIMD_AUTO = 0
  integer(c_int), parameter, public :: BRC_SIMD_SCALAR = 1
  integer(c_int), parameter, public :: BRC_SIMD_AVX2 = 2
  integer(c_int), parameter, public :: BRC_SIMD_AVX512 = 3
  integer(c_int), parameter, public :: BRC_LAW_AREA_DEPTH = 0
  integer(c_int), parameter, public :: BRC_LAW_ENERGY_CONSERVING = 1
  integer(c_int), parameter, public :: BRC_WALL_VELOCITY = 0
  integer(c_int), parameter, public :: BRC_WALL_STRESS = 1
  integer(c_int), parameter, public :: BRC_BREAK_NONE = 0
  integer(c_int), parameter, public :: BRC_BREAK_TENSION = 1
  integer(c_int), parameter, public :: BRC_BREAK_COMPRESSION = 2
  integer(c_int), parameter, public :: BRC_BREAK_SHEAR = 3
  integer(c_int), parameter, public :: BRC_STAGE_COMPACTION = 0
  integer(c_int), parameter, public :: BRC_STAGE_SHEAR = 1
  integer(c_int), parameter, public :: BRC_STAGE_DONE = 2
  integer(c_int), parameter, public :: BRC_SPLIT_NONE = 0
  integer(c_int), parameter, public :: BRC_SPLIT_VORONOI = 1
  integer(c_int), parameter, public :: BRC_SPLIT_CHORDS = 2
  integer(c_int), parameter, public :: BRC_CRUSH_END_NONE = 0
  integer(c_int), parameter, public :: BRC_CRUSH_END_FORCE_DROP = 1
  integer(c_int), parameter, public :: BRC_CRUSH_END_MAX_DISPLACEMENT = 2
  integer(c_int), parameter, public :: BRC_CRUSH_END_SPLIT = 3
  integer(c_int), parameter, public :: BRC_VERSION_MAJOR = 0
  integer(c_int), parameter, public :: BRC_VERSION_MINOR = 2
  integer(c_int), parameter, public :: BRC_VERSION_PATCH = 0
  integer(c_int), parameter, public :: BRECCIA_ABI_VERSION = 2

  type, bind(c), public :: brc_build_info_t
    integer(c_int32_t) :: abi_version
    integer(c_int32_t) :: version_major
    integer(c_int32_t) :: version_minor
    integer(c_int32_t) :: version_patch
    integer(c_int32_t) :: simd_available
    integer(c_int32_t) :: simd_selected
    integer(c_int32_t) :: openmp
    integer(c_int32_t) :: openmp_max_threads
    integer(c_int32_t) :: fast_math
    integer(c_int32_t) :: fma_contraction
    integer(c_int32_t) :: deterministic
    integer(c_int32_t) :: sizeof_pointer
    integer(c_int32_t) :: sizeof_status
    integer(c_int32_t) :: sizeof_build_info
    integer(c_int32_t) :: sizeof_config
    integer(c_int32_t) :: sizeof_world_def
    integer(c_int32_t) :: sizeof_material_def
    integer(c_int32_t) :: sizeof_bond_strength_def
    integer(c_int32_t) :: sizeof_base_particle_def
    integer(c_int32_t) :: sizeof_counts
    integer(c_int32_t) :: sizeof_step_stats
    integer(c_int32_t) :: sizeof_time_step_check
    integer(c_int32_t) :: sizeof_break_event
    integer(c_int32_t) :: sizeof_wall_state
    integer(c_int32_t) :: sizeof_record_def
    integer(c_int32_t) :: sizeof_replay_result
    integer(c_int32_t) :: sizeof_scenario_info
    integer(c_int32_t) :: sizeof_protocol_status
    integer(c_int32_t) :: sizeof_sample
    integer(c_int32_t) :: reserved
    character(kind=c_char) :: compiler(64)
  end type brc_build_info_t

  type, bind(c), public :: brc_config
    real(c_double) :: dt
    real(c_double) :: damp_t
    real(c_double) :: damp_r
    real(c_double) :: gravity_x
    real(c_double) :: gravity_y
    real(c_double) :: skin
    real(c_double) :: dt_safety
    integer(c_int32_t) :: contact_law
    integer(c_int32_t) :: threads
    integer(c_int32_t) :: simd
    integer(c_int32_t) :: cookie
  end type brc_config

  type, bind(c), public :: brc_world_def
    type(brc_config) :: config
    integer(c_int64_t) :: seed
    integer(c_int32_t) :: refuse_unsafe_dt
    integer(c_int32_t) :: cookie
  end type brc_world_def

  type, bind(c), public :: brc_material_def
    real(c_double) :: density
    real(c_double) :: kn
    real(c_double) :: ks
    real(c_double) :: mu
    integer(c_int32_t) :: cookie
    integer(c_int32_t) :: reserved
  end type brc_material_def

  type, bind(c), public :: brc_bond_strength_def
    real(c_double) :: sigma_t
    real(c_double) :: sigma_c
    real(c_double) :: cohesion
    real(c_double) :: mu_b
    integer(c_int32_t) :: cookie
    integer(c_int32_t) :: reserved
  end type brc_bond_strength_def

  type, bind(c), public :: brc_base_particle_def
    real(c_double) :: lambda
    real(c_double) :: min_edge_fraction
    integer(c_int64_t) :: seed
    integer(c_int32_t) :: material
    integer(c_int32_t) :: bond_strength
    integer(c_int32_t) :: split
    integer(c_int32_t) :: pieces
    integer(c_int32_t) :: cookie
    integer(c_int32_t) :: reserved
  end type brc_base_particle_def

  type, bind(c), public :: brc_counts
    integer(c_int64_t) :: step
    real(c_double) :: time
    integer(c_int32_t) :: bodies
    integer(c_int32_t) :: vertices
    integer(c_int32_t) :: base_particles
    integer(c_int32_t) :: bonds
    integer(c_int32_t) :: bonds_intact
    integer(c_int32_t) :: contacts
    integer(c_int32_t) :: wall_contacts
    integer(c_int32_t) :: walls
    integer(c_int32_t) :: break_events
    integer(c_int32_t) :: materials
    integer(c_int32_t) :: bond_strengths
    integer(c_int32_t) :: reserved
  end type brc_counts

  type, bind(c), public :: brc_step_stats
    integer(c_int64_t) :: candidate_pairs
    integer(c_int64_t) :: bonds_broken
    real(c_double) :: max_depth
    real(c_double) :: mean_depth
    real(c_double) :: max_depth_rel
    real(c_double) :: mean_depth_rel
    integer(c_int32_t) :: rebuilt
    integer(c_int32_t) :: reserved
  end type brc_step_stats

  type, bind(c), public :: brc_time_step_check
    real(c_double) :: dt
    real(c_double) :: dt_critical
    real(c_double) :: ratio
    integer(c_int32_t) :: body
    integer(c_int32_t) :: rotational
    integer(c_int32_t) :: unsafe
    integer(c_int32_t) :: warn
  end type brc_time_step_check

  type, bind(c), public :: brc_break_event
    integer(c_int64_t) :: step
    real(c_double) :: time
    integer(c_int32_t) :: bond
    integer(c_int32_t) :: base
    integer(c_int32_t) :: i
    integer(c_int32_t) :: j
    integer(c_int32_t) :: mode
    integer(c_int32_t) :: reserved
    real(c_double) :: sigma_tension
    real(c_double) :: sigma_compression
    real(c_double) :: tau
    real(c_double) :: sigma_n
  end type brc_break_event

  type, bind(c), public :: brc_wall_state
    real(c_double) :: normal_x
    real(c_double) :: normal_y
    real(c_double) :: offset
    real(c_double) :: velocity
    real(c_double) :: target_stress
    real(c_double) :: servo_alpha
    real(c_double) :: max_speed
    real(c_double) :: mu
    real(c_double) :: length
    real(c_double) :: force_n
    real(c_double) :: force_t
    real(c_double) :: stress
    integer(c_int32_t) :: mode
    integer(c_int32_t) :: material
    integer(c_int32_t) :: contacts
    integer(c_int32_t) :: reserved
  end type brc_wall_state

  type, bind(c), public :: brc_record_def
    integer(c_int64_t) :: hash_every
    integer(c_int64_t) :: checkpoint_every
    integer(c_int32_t) :: cookie
    integer(c_int32_t) :: reserved
  end type brc_record_def

  type, bind(c), public :: brc_replay_result
    integer(c_int32_t) :: identical
    integer(c_int32_t) :: diverged
    integer(c_int32_t) :: from_checkpoint
    integer(c_int32_t) :: reserved
    integer(c_int64_t) :: hashes_checked
    integer(c_int64_t) :: checkpoints_checked
    integer(c_int64_t) :: calls_applied
    integer(c_int64_t) :: start_step
    integer(c_int64_t) :: end_step
    integer(c_int64_t) :: divergent_step
    integer(c_int64_t) :: index
    integer(c_int64_t) :: index_step
    integer(c_int64_t) :: recorded_hash
    integer(c_int64_t) :: replayed_hash
    real(c_double) :: recorded_value
    real(c_double) :: replayed_value
    character(kind=c_char) :: array(64)
    character(kind=c_char) :: summary(512)
  end type brc_replay_result

  type, bind(c), public :: brc_scenario_info
    integer(c_int32_t) :: tests
    integer(c_int32_t) :: shear
    integer(c_int64_t) :: checkpoint_every
    character(kind=c_char) :: name(64)
  end type brc_scenario_info

  type, bind(c), public :: brc_protocol_status
    integer(c_int32_t) :: stage
    integer(c_int32_t) :: series
    integer(c_int32_t) :: shear
    integer(c_int32_t) :: reserved
    integer(c_int64_t) :: stage_steps
    real(c_double) :: sigma3
    real(c_double) :: progress
    real(c_double) :: axial_strain
    real(c_double) :: unbalanced
  end type brc_protocol_status

  type, bind(c), public :: brc_sample
    integer(c_int64_t) :: step
    real(c_double) :: time
    integer(c_int32_t) :: stage
    integer(c_int32_t) :: contacts
    integer(c_int32_t) :: rattlers
    integer(c_int32_t) :: fragments
    integer(c_int32_t) :: breaks_tension
    integer(c_int32_t) :: breaks_compression
    integer(c_int32_t) :: breaks_shear
    integer(c_int32_t) :: reserved
    real(c_double) :: axial_strain
    real(c_double) :: volumetric_strain
    real(c_double) :: width
    real(c_double) :: height
    real(c_double) :: area
    real(c_double) :: sxx_boundary
    real(c_double) :: syy_boundary
    real(c_double) :: s1_boundary
    real(c_double) :: s3_boundary
    real(c_double) :: sin_phi_boundary
    real(c_double) :: sxx
    real(c_double) :: syy
    real(c_double) :: sxy
    real(c_double) :: s1
    real(c_double) :: s3
    real(c_double) :: sin_phi
    real(c_double) :: stress_angle
    real(c_double) :: z
    real(c_double) :: z_no_rattlers
    real(c_double) :: fabric_a
    real(c_double) :: fabric_theta
    real(c_double) :: a_n
    real(c_double) :: a_t
    real(c_double) :: eq7
    real(c_double) :: bonds_broken_pct
    real(c_double) :: particles_broken_pct
    real(c_double) :: kinetic_energy
    real(c_double) :: max_overlap_rel
    real(c_double) :: mean_overlap_rel
    real(c_double) :: unbalanced
  end type brc_sample

  type, bind(c), public :: brc_crush_def
    real(c_double) :: diameter
    real(c_double) :: platen_speed
    real(c_double) :: speed_fraction
    real(c_double) :: platen_friction
    real(c_double) :: force_drop
    real(c_double) :: split_fraction
    real(c_double) :: max_displacement
    real(c_double) :: dt_fraction
    integer(c_int64_t) :: sample_every
    integer(c_int32_t) :: size_index
    integer(c_int32_t) :: grain_index
    integer(c_int32_t) :: series
    integer(c_int32_t) :: random_orientation
    integer(c_int32_t) :: cookie
    integer(c_int32_t) :: reserved
  end type brc_crush_def

  type, bind(c), public :: brc_crush_status
    integer(c_int32_t) :: done
    integer(c_int32_t) :: end_reason
    integer(c_int32_t) :: size_index
    integer(c_int32_t) :: grain_index
    integer(c_int32_t) :: series
    integer(c_int32_t) :: fragments
    integer(c_int32_t) :: breaks_tension
    integer(c_int32_t) :: breaks_compression
    integer(c_int32_t) :: breaks_shear
    integer(c_int32_t) :: bonds
    integer(c_int64_t) :: steps
    integer(c_int64_t) :: peak_step
    integer(c_int64_t) :: first_break_step
    real(c_double) :: diameter
    real(c_double) :: platen_speed
    real(c_double) :: dt
    real(c_double) :: gap0
    real(c_double) :: force
    real(c_double) :: stress
    real(c_double) :: displacement
    real(c_double) :: progress
    real(c_double) :: peak_force
    real(c_double) :: peak_stress
    real(c_double) :: peak_displacement
    real(c_double) :: first_break_force
    real(c_double) :: first_break_displacement
    real(c_double) :: largest_fragment
  end type brc_crush_status

  type, bind(c), public :: brc_oedometer_def
    real(c_double) :: unload_to
    real(c_double) :: tolerance
    real(c_double) :: balance
    integer(c_int64_t) :: min_stage_steps
    integer(c_int64_t) :: max_stage_steps
    integer(c_int32_t) :: sieves
    integer(c_int32_t) :: series
    integer(c_int32_t) :: seed_index
    integer(c_int32_t) :: cookie
  end type brc_oedometer_def

  type, bind(c), public :: brc_oedometer_status
    integer(c_int32_t) :: done
    integer(c_int32_t) :: stage
    integer(c_int32_t) :: stages
    integer(c_int32_t) :: unloading
    integer(c_int32_t) :: last_balanced
    integer(c_int32_t) :: stages_capped
    integer(c_int32_t) :: series
    integer(c_int32_t) :: seed_index
    integer(c_int32_t) :: bonds_broken
    integer(c_int32_t) :: fragments
    integer(c_int64_t) :: stage_steps
    integer(c_int64_t) :: step
    real(c_double) :: target
    real(c_double) :: sigma_v
    real(c_double) :: sigma_v_bottom
    real(c_double) :: sigma_h
    real(c_double) :: k0
    real(c_double) :: void_ratio
    real(c_double) :: porosity
    real(c_double) :: width
    real(c_double) :: height
    real(c_double) :: unbalanced
    real(c_double) :: progress
    real(c_double) :: dt
  end type brc_oedometer_status

  type, bind(c), public :: brc_oedometer_stage
    integer(c_int32_t) :: stage
    integer(c_int32_t) :: unloading
    integer(c_int32_t) :: balanced
    integer(c_int32_t) :: bonds_broken
    integer(c_int32_t) :: fragments
    integer(c_int32_t) :: reserved
    integer(c_int64_t) :: stage_steps
    integer(c_int64_t) :: step
    real(c_double) :: target
    real(c_double) :: sigma_v
    real(c_double) :: sigma_v_bottom
    real(c_double) :: sigma_h
    real(c_double) :: k0
    real(c_double) :: void_ratio
    real(c_double) :: porosity
    real(c_double) :: width
    real(c_double) :: height
    real(c_double) :: hardin_br
    real(c_double) :: einav_br
    real(c_double) :: fractal_dimension
    real(c_double) :: unbalanced
  end type brc_oedometer_stage

  ! One interface per C function, named as in C: the whole API, callable as is.
  interface
    function brc_abi_version() bind(c, name="brc_abi_version") result(r)
      import
      implicit none
      integer(c_int32_t) :: r
    end function brc_abi_version
    function brc_version_string() bind(c, name="brc_version_string") result(r)
      import
      implicit none
      type(c_ptr) :: r
    end function brc_version_string
    function brc_build_info(out) bind(c, name="brc_build_info") result(r)
      import
      implicit none
      type(brc_build_info_t), intent(out) :: out
      integer(c_int) :: r
    end function brc_build_info
    function brc_last_error_message() bind(c, name="brc_last_error_message") result(r)
      import
      implicit none
      type(c_ptr) :: r
    end function brc_last_error_message
    function brc_status_name(status) bind(c, name="brc_status_name") result(r)
      import
      implicit none
      integer(c_int), value :: status
      type(c_ptr) :: r
    end function brc_status_name
    function brc_struct_size(name, out_size) bind(c, name="brc_struct_size") result(r)
      import
      implicit none
      character(kind=c_char), intent(in) :: name(*)
      integer(c_int32_t), intent(out) :: out_size
      integer(c_int) :: r
    end function brc_struct_size
    function brc_world_def_default(def) bind(c, name="brc_world_def_default") result(r)
      import
      implicit none
      type(brc_world_def), intent(out) :: def
      integer(c_int) :: r
    end function brc_world_def_default
    function brc_material_def_default(def) bind(c, name="brc_material_def_default") result(r)
      import
      implicit none
      type(brc_material_def), intent(out) :: def
      integer(c_int) :: r
    end function brc_material_def_default
    function brc_bond_strength_def_default(def) bind(c, &
        name="brc_bond_strength_def_default") result(r)
      import
      implicit none
      type(brc_bond_strength_def), intent(out) :: def
      integer(c_int) :: r
    end function brc_bond_strength_def_default
    function brc_base_particle_def_default(def) bind(c, &
        name="brc_base_particle_def_default") result(r)
      import
      implicit none
      type(brc_base_particle_def), intent(out) :: def
      integer(c_int) :: r
    end function brc_base_particle_def_default
    function brc_world_create_abi(abi_version, def, out_world) bind(c, &
        name="brc_world_create_abi") result(r)
      import
      implicit none
      integer(c_int32_t), value :: abi_version
      type(brc_world_def), intent(in) :: def
      type(c_ptr), intent(out) :: out_world
      integer(c_int) :: r
    end function brc_world_create_abi
    function brc_world_destroy(world) bind(c, name="brc_world_destroy") result(r)
      import
      implicit none
      type(c_ptr), value :: world
      integer(c_int) :: r
    end function brc_world_destroy
    function brc_world_is_valid(world) bind(c, name="brc_world_is_valid") result(r)
      import
      implicit none
      type(c_ptr), value :: world
      integer(c_int32_t) :: r
    end function brc_world_is_valid
    function brc_world_add_material(world, def, out_id) bind(c, &
        name="brc_world_add_material") result(r)
      import
      implicit none
      type(c_ptr), value :: world
      type(brc_material_def), intent(in) :: def
      integer(c_int32_t), intent(out) :: out_id
      integer(c_int) :: r
    end function brc_world_add_material
    function brc_world_add_bond_strength(world, def, out_id) bind(c, &
        name="brc_world_add_bond_strength") result(r)
      import
      implicit none
      type(c_ptr), value :: world
      type(brc_bond_strength_def), intent(in) :: def
      integer(c_int32_t), intent(out) :: out_id
      integer(c_int) :: r
    end function brc_world_add_bond_strength
    function brc_world_add_polygon(world, xy, vertex_count, material, out_body) bind(c, &
        name="brc_world_add_polygon") result(r)
      import
      implicit none
      type(c_ptr), value :: world
      type(c_ptr), value :: xy
      integer(c_int32_t), value :: vertex_count
      integer(c_int32_t), value :: material
      integer(c_int32_t), intent(out) :: out_body
      integer(c_int) :: r
    end function brc_world_add_polygon
    function brc_world_add_base_particle(world, xy, vertex_count, def, out_first_body, &
        out_body_count) bind(c, name="brc_world_add_base_particle") result(r)
      import
      implicit none
      type(c_ptr), value :: world
      type(c_ptr), value :: xy
      integer(c_int32_t), value :: vertex_count
      type(brc_base_particle_def), intent(in) :: def
      integer(c_int32_t), intent(out) :: out_first_body
      integer(c_int32_t), intent(out) :: out_body_count
      integer(c_int) :: r
    end function brc_world_add_base_particle
    function brc_world_add_base_particle_parts(world, xy, part_offsets, part_count, def, &
        out_first_body, out_body_count) bind(c, name="brc_world_add_base_particle_parts") result(r)
      import
      implicit none
      type(c_ptr), value :: world
      type(c_ptr), value :: xy
      type(c_ptr), value :: part_offsets
      integer(c_int32_t), value :: part_count
      type(brc_base_particle_def), intent(in) :: def
      integer(c_int32_t), intent(out) :: out_first_body
      integer(c_int32_t), intent(out) :: out_body_count
      integer(c_int) :: r
    end function brc_world_add_base_particle_parts
    function brc_world_add_bond(world, i, j, x0, y0, x1, y1, kn, ks, strength, &
        out_bond) bind(c, name="brc_world_add_bond") result(r)
      import
      implicit none
      type(c_ptr), value :: world
      integer(c_int32_t), value :: i
      integer(c_int32_t), value :: j
      real(c_double), value :: x0
      real(c_double), value :: y0
      real(c_double), value :: x1
      real(c_double), value :: y1
      real(c_double), value :: kn
      real(c_double), value :: ks
      integer(c_int32_t), value :: strength
      integer(c_int32_t), intent(out) :: out_bond
      integer(c_int) :: r
    end function brc_world_add_bond
    function brc_world_add_box_walls(world, x0, y0, x1, y1, material, out_first_wall) bind(c, &
        name="brc_world_add_box_walls") result(r)
      import
      implicit none
      type(c_ptr), value :: world
      real(c_double), value :: x0
      real(c_double), value :: y0
      real(c_double), value :: x1
      real(c_double), value :: y1
      integer(c_int32_t), value :: material
      integer(c_int32_t), intent(out) :: out_first_wall
      integer(c_int) :: r
    end function brc_world_add_box_walls
    function brc_world_set_wall(world, wall, mode, velocity, target_stress) bind(c, &
        name="brc_world_set_wall") result(r)
      import
      implicit none
      type(c_ptr), value :: world
      integer(c_int32_t), value :: wall
      integer(c_int32_t), value :: mode
      real(c_double), value :: velocity
      real(c_double), value :: target_stress
      integer(c_int) :: r
    end function brc_world_set_wall
    function brc_world_set_wall_servo(world, wall, servo_alpha, max_speed, mu) bind(c, &
        name="brc_world_set_wall_servo") result(r)
      import
      implicit none
      type(c_ptr), value :: world
      integer(c_int32_t), value :: wall
      real(c_double), value :: servo_alpha
      real(c_double), value :: max_speed
      real(c_double), value :: mu
      integer(c_int) :: r
    end function brc_world_set_wall_servo
    function brc_world_get_config(world, out) bind(c, name="brc_world_get_config") result(r)
      import
      implicit none
      type(c_ptr), value :: world
      type(brc_config), intent(out) :: out
      integer(c_int) :: r
    end function brc_world_get_config
    function brc_world_set_config(world, config) bind(c, name="brc_world_set_config") result(r)
      import
      implicit none
      type(c_ptr), value :: world
      type(brc_config), intent(in) :: config
      integer(c_int) :: r
    end function brc_world_set_config
    function brc_world_check_time_step(world, out) bind(c, &
        name="brc_world_check_time_step") result(r)
      import
      implicit none
      type(c_ptr), value :: world
      type(brc_time_step_check), intent(out) :: out
      integer(c_int) :: r
    end function brc_world_check_time_step
    function brc_world_step(world, steps) bind(c, name="brc_world_step") result(r)
      import
      implicit none
      type(c_ptr), value :: world
      integer(c_int64_t), value :: steps
      integer(c_int) :: r
    end function brc_world_step
    function brc_world_get_counts(world, out) bind(c, name="brc_world_get_counts") result(r)
      import
      implicit none
      type(c_ptr), value :: world
      type(brc_counts), intent(out) :: out
      integer(c_int) :: r
    end function brc_world_get_counts
    function brc_world_get_step_stats(world, out) bind(c, name="brc_world_get_step_stats") result(r)
      import
      implicit none
      type(c_ptr), value :: world
      type(brc_step_stats), intent(out) :: out
      integer(c_int) :: r
    end function brc_world_get_step_stats
    function brc_world_get_bodies(world, capacity, x, y, angle, vx, vy, omega, fx, fy, torque, &
        count) bind(c, name="brc_world_get_bodies") result(r)
      import
      implicit none
      type(c_ptr), value :: world
      integer(c_int32_t), value :: capacity
      type(c_ptr), value :: x
      type(c_ptr), value :: y
      type(c_ptr), value :: angle
      type(c_ptr), value :: vx
      type(c_ptr), value :: vy
      type(c_ptr), value :: omega
      type(c_ptr), value :: fx
      type(c_ptr), value :: fy
      type(c_ptr), value :: torque
      integer(c_int32_t), intent(out) :: count
      integer(c_int) :: r
    end function brc_world_get_bodies
    function brc_world_get_body_properties(world, capacity, mass, inertia, area, radius, &
        material, base, count) bind(c, name="brc_world_get_body_properties") result(r)
      import
      implicit none
      type(c_ptr), value :: world
      integer(c_int32_t), value :: capacity
      type(c_ptr), value :: mass
      type(c_ptr), value :: inertia
      type(c_ptr), value :: area
      type(c_ptr), value :: radius
      type(c_ptr), value :: material
      type(c_ptr), value :: base
      integer(c_int32_t), intent(out) :: count
      integer(c_int) :: r
    end function brc_world_get_body_properties
    function brc_world_get_vertex_offsets(world, capacity, offsets, count) bind(c, &
        name="brc_world_get_vertex_offsets") result(r)
      import
      implicit none
      type(c_ptr), value :: world
      integer(c_int32_t), value :: capacity
      type(c_ptr), value :: offsets
      integer(c_int32_t), intent(out) :: count
      integer(c_int) :: r
    end function brc_world_get_vertex_offsets
    function brc_world_get_vertices(world, capacity, xy, count) bind(c, &
        name="brc_world_get_vertices") result(r)
      import
      implicit none
      type(c_ptr), value :: world
      integer(c_int32_t), value :: capacity
      type(c_ptr), value :: xy
      integer(c_int32_t), intent(out) :: count
      integer(c_int) :: r
    end function brc_world_get_vertices
    function brc_world_get_contacts(world, capacity, i, j, fn, ft, nx, ny, px, py, depth, area, &
        count) bind(c, name="brc_world_get_contacts") result(r)
      import
      implicit none
      type(c_ptr), value :: world
      integer(c_int32_t), value :: capacity
      type(c_ptr), value :: i
      type(c_ptr), value :: j
      type(c_ptr), value :: fn
      type(c_ptr), value :: ft
      type(c_ptr), value :: nx
      type(c_ptr), value :: ny
      type(c_ptr), value :: px
      type(c_ptr), value :: py
      type(c_ptr), value :: depth
      type(c_ptr), value :: area
      integer(c_int32_t), intent(out) :: count
      integer(c_int) :: r
    end function brc_world_get_contacts
    function brc_world_get_wall_contacts(world, capacity, wall, body, fn, ft, nx, ny, px, py, &
        depth, area, count) bind(c, name="brc_world_get_wall_contacts") result(r)
      import
      implicit none
      type(c_ptr), value :: world
      integer(c_int32_t), value :: capacity
      type(c_ptr), value :: wall
      type(c_ptr), value :: body
      type(c_ptr), value :: fn
      type(c_ptr), value :: ft
      type(c_ptr), value :: nx
      type(c_ptr), value :: ny
      type(c_ptr), value :: px
      type(c_ptr), value :: py
      type(c_ptr), value :: depth
      type(c_ptr), value :: area
      integer(c_int32_t), intent(out) :: count
      integer(c_int) :: r
    end function brc_world_get_wall_contacts
    function brc_world_get_bonds(world, capacity, i, j, base, mode, fn, fs, moment, length, &
        count) bind(c, name="brc_world_get_bonds") result(r)
      import
      implicit none
      type(c_ptr), value :: world
      integer(c_int32_t), value :: capacity
      type(c_ptr), value :: i
      type(c_ptr), value :: j
      type(c_ptr), value :: base
      type(c_ptr), value :: mode
      type(c_ptr), value :: fn
      type(c_ptr), value :: fs
      type(c_ptr), value :: moment
      type(c_ptr), value :: length
      integer(c_int32_t), intent(out) :: count
      integer(c_int) :: r
    end function brc_world_get_bonds
    function brc_world_get_break_events(world, first, capacity, events, count) bind(c, &
        name="brc_world_get_break_events") result(r)
      import
      implicit none
      type(c_ptr), value :: world
      integer(c_int32_t), value :: first
      integer(c_int32_t), value :: capacity
      type(c_ptr), value :: events
      integer(c_int32_t), intent(out) :: count
      integer(c_int) :: r
    end function brc_world_get_break_events
    function brc_world_get_walls(world, capacity, walls, count) bind(c, &
        name="brc_world_get_walls") result(r)
      import
      implicit none
      type(c_ptr), value :: world
      integer(c_int32_t), value :: capacity
      type(c_ptr), value :: walls
      integer(c_int32_t), intent(out) :: count
      integer(c_int) :: r
    end function brc_world_get_walls
    function brc_world_get_fragments(world, capacity, label, count, fragment_count) bind(c, &
        name="brc_world_get_fragments") result(r)
      import
      implicit none
      type(c_ptr), value :: world
      integer(c_int32_t), value :: capacity
      type(c_ptr), value :: label
      integer(c_int32_t), intent(out) :: count
      integer(c_int32_t), intent(out) :: fragment_count
      integer(c_int) :: r
    end function brc_world_get_fragments
    function brc_world_state_hash(world, out_hash) bind(c, name="brc_world_state_hash") result(r)
      import
      implicit none
      type(c_ptr), value :: world
      integer(c_int64_t), intent(out) :: out_hash
      integer(c_int) :: r
    end function brc_world_state_hash
    function brc_world_state_hash_hex(world, buffer, capacity) bind(c, &
        name="brc_world_state_hash_hex") result(r)
      import
      implicit none
      type(c_ptr), value :: world
      type(c_ptr), value :: buffer
      integer(c_int32_t), value :: capacity
      integer(c_int) :: r
    end function brc_world_state_hash_hex
    function brc_world_set_positions(world, first, count, x, y, angle) bind(c, &
        name="brc_world_set_positions") result(r)
      import
      implicit none
      type(c_ptr), value :: world
      integer(c_int32_t), value :: first
      integer(c_int32_t), value :: count
      type(c_ptr), value :: x
      type(c_ptr), value :: y
      type(c_ptr), value :: angle
      integer(c_int) :: r
    end function brc_world_set_positions
    function brc_world_set_velocities(world, first, count, vx, vy, omega) bind(c, &
        name="brc_world_set_velocities") result(r)
      import
      implicit none
      type(c_ptr), value :: world
      integer(c_int32_t), value :: first
      integer(c_int32_t), value :: count
      type(c_ptr), value :: vx
      type(c_ptr), value :: vy
      type(c_ptr), value :: omega
      integer(c_int) :: r
    end function brc_world_set_velocities
    function brc_world_save_checkpoint(world, path) bind(c, &
        name="brc_world_save_checkpoint") result(r)
      import
      implicit none
      type(c_ptr), value :: world
      character(kind=c_char), intent(in) :: path(*)
      integer(c_int) :: r
    end function brc_world_save_checkpoint
    function brc_world_load_checkpoint(world, path) bind(c, &
        name="brc_world_load_checkpoint") result(r)
      import
      implicit none
      type(c_ptr), value :: world
      character(kind=c_char), intent(in) :: path(*)
      integer(c_int) :: r
    end function brc_world_load_checkpoint
    function brc_world_save_checkpoint_buffer(world, buffer, capacity, size) bind(c, &
        name="brc_world_save_checkpoint_buffer") result(r)
      import
      implicit none
      type(c_ptr), value :: world
      type(c_ptr), value :: buffer
      integer(c_int64_t), value :: capacity
      integer(c_int64_t), intent(out) :: size
      integer(c_int) :: r
    end function brc_world_save_checkpoint_buffer
    function brc_world_load_checkpoint_buffer(world, buffer, size) bind(c, &
        name="brc_world_load_checkpoint_buffer") result(r)
      import
      implicit none
      type(c_ptr), value :: world
      type(c_ptr), value :: buffer
      integer(c_int64_t), value :: size
      integer(c_int) :: r
    end function brc_world_load_checkpoint_buffer
    function brc_record_def_default(def) bind(c, name="brc_record_def_default") result(r)
      import
      implicit none
      type(brc_record_def), intent(out) :: def
      integer(c_int) :: r
    end function brc_record_def_default
    function brc_record_start(world, path, def) bind(c, name="brc_record_start") result(r)
      import
      implicit none
      type(c_ptr), value :: world
      character(kind=c_char), intent(in) :: path(*)
      type(brc_record_def), intent(in) :: def
      integer(c_int) :: r
    end function brc_record_start
    function brc_record_stop(world) bind(c, name="brc_record_stop") result(r)
      import
      implicit none
      type(c_ptr), value :: world
      integer(c_int) :: r
    end function brc_record_stop
    function brc_record_active(world, out_active) bind(c, name="brc_record_active") result(r)
      import
      implicit none
      type(c_ptr), value :: world
      integer(c_int32_t), intent(out) :: out_active
      integer(c_int) :: r
    end function brc_record_active
    function brc_replay(path, from_checkpoint, out) bind(c, name="brc_replay") result(r)
      import
      implicit none
      character(kind=c_char), intent(in) :: path(*)
      integer(c_int32_t), value :: from_checkpoint
      type(brc_replay_result), intent(out) :: out
      integer(c_int) :: r
    end function brc_replay
    function brc_scenario_load_file(path, out_scenario) bind(c, &
        name="brc_scenario_load_file") result(r)
      import
      implicit none
      character(kind=c_char), intent(in) :: path(*)
      type(c_ptr), intent(out) :: out_scenario
      integer(c_int) :: r
    end function brc_scenario_load_file
    function brc_scenario_load_string(toml, out_scenario) bind(c, &
        name="brc_scenario_load_string") result(r)
      import
      implicit none
      character(kind=c_char), intent(in) :: toml(*)
      type(c_ptr), intent(out) :: out_scenario
      integer(c_int) :: r
    end function brc_scenario_load_string
    function brc_scenario_paper(quick, out_scenario) bind(c, name="brc_scenario_paper") result(r)
      import
      implicit none
      integer(c_int32_t), value :: quick
      type(c_ptr), intent(out) :: out_scenario
      integer(c_int) :: r
    end function brc_scenario_paper
    function brc_scenario_destroy(scenario) bind(c, name="brc_scenario_destroy") result(r)
      import
      implicit none
      type(c_ptr), value :: scenario
      integer(c_int) :: r
    end function brc_scenario_destroy
    function brc_scenario_is_valid(scenario) bind(c, name="brc_scenario_is_valid") result(r)
      import
      implicit none
      type(c_ptr), value :: scenario
      integer(c_int32_t) :: r
    end function brc_scenario_is_valid
    function brc_scenario_get_info(scenario, out) bind(c, name="brc_scenario_get_info") result(r)
      import
      implicit none
      type(c_ptr), value :: scenario
      type(brc_scenario_info), intent(out) :: out
      integer(c_int) :: r
    end function brc_scenario_get_info
    function brc_scenario_get_test(scenario, index, out_series, out_sigma3) bind(c, &
        name="brc_scenario_get_test") result(r)
      import
      implicit none
      type(c_ptr), value :: scenario
      integer(c_int32_t), value :: index
      integer(c_int32_t), intent(out) :: out_series
      real(c_double), intent(out) :: out_sigma3
      integer(c_int) :: r
    end function brc_scenario_get_test
    function brc_world_create_test_abi(abi_version, scenario, index, threads, &
        out_world) bind(c, name="brc_world_create_test_abi") result(r)
      import
      implicit none
      integer(c_int32_t), value :: abi_version
      type(c_ptr), value :: scenario
      integer(c_int32_t), value :: index
      integer(c_int32_t), value :: threads
      type(c_ptr), intent(out) :: out_world
      integer(c_int) :: r
    end function brc_world_create_test_abi
    function brc_world_get_protocol_status(world, out) bind(c, &
        name="brc_world_get_protocol_status") result(r)
      import
      implicit none
      type(c_ptr), value :: world
      type(brc_protocol_status), intent(out) :: out
      integer(c_int) :: r
    end function brc_world_get_protocol_status
    function brc_world_run_stage(world, max_steps, out_steps) bind(c, &
        name="brc_world_run_stage") result(r)
      import
      implicit none
      type(c_ptr), value :: world
      integer(c_int64_t), value :: max_steps
      integer(c_int64_t), intent(out) :: out_steps
      integer(c_int) :: r
    end function brc_world_run_stage
    function brc_world_get_sample(world, out) bind(c, name="brc_world_get_sample") result(r)
      import
      implicit none
      type(c_ptr), value :: world
      type(brc_sample), intent(out) :: out
      integer(c_int) :: r
    end function brc_world_get_sample
    function brc_world_get_sample_csv(world, buffer, capacity, length) bind(c, &
        name="brc_world_get_sample_csv") result(r)
      import
      implicit none
      type(c_ptr), value :: world
      type(c_ptr), value :: buffer
      integer(c_int32_t), value :: capacity
      integer(c_int32_t), intent(out) :: length
      integer(c_int) :: r
    end function brc_world_get_sample_csv
    function brc_sample_csv_header(buffer, capacity, length) bind(c, &
        name="brc_sample_csv_header") result(r)
      import
      implicit none
      type(c_ptr), value :: buffer
      integer(c_int32_t), value :: capacity
      integer(c_int32_t), intent(out) :: length
      integer(c_int) :: r
    end function brc_sample_csv_header
    function brc_crush_def_default(def) bind(c, name="brc_crush_def_default") result(r)
      import
      implicit none
      type(brc_crush_def), intent(out) :: def
      integer(c_int) :: r
    end function brc_crush_def_default
    function brc_scenario_get_crush_def(scenario, index, out) bind(c, &
        name="brc_scenario_get_crush_def") result(r)
      import
      implicit none
      type(c_ptr), value :: scenario
      integer(c_int32_t), value :: index
      type(brc_crush_def), intent(out) :: out
      integer(c_int) :: r
    end function brc_scenario_get_crush_def
    function brc_world_create_crush_abi(abi_version, scenario, def, threads, out_world) bind(c, &
        name="brc_world_create_crush_abi") result(r)
      import
      implicit none
      integer(c_int32_t), value :: abi_version
      type(c_ptr), value :: scenario
      type(brc_crush_def), intent(in) :: def
      integer(c_int32_t), value :: threads
      type(c_ptr), intent(out) :: out_world
      integer(c_int) :: r
    end function brc_world_create_crush_abi
    function brc_world_get_crush_status(world, out) bind(c, &
        name="brc_world_get_crush_status") result(r)
      import
      implicit none
      type(c_ptr), value :: world
      type(brc_crush_status), intent(out) :: out
      integer(c_int) :: r
    end function brc_world_get_crush_status
    function brc_world_get_crush_curve(world, capacity, displacement, force, count) bind(c, &
        name="brc_world_get_crush_curve") result(r)
      import
      implicit none
      type(c_ptr), value :: world
      integer(c_int32_t), value :: capacity
      type(c_ptr), value :: displacement
      type(c_ptr), value :: force
      integer(c_int32_t), intent(out) :: count
      integer(c_int) :: r
    end function brc_world_get_crush_curve
    function brc_world_get_fragment_sizes(world, capacity, area, diameter, count) bind(c, &
        name="brc_world_get_fragment_sizes") result(r)
      import
      implicit none
      type(c_ptr), value :: world
      integer(c_int32_t), value :: capacity
      type(c_ptr), value :: area
      type(c_ptr), value :: diameter
      integer(c_int32_t), intent(out) :: count
      integer(c_int) :: r
    end function brc_world_get_fragment_sizes
    function brc_oedometer_def_default(def) bind(c, name="brc_oedometer_def_default") result(r)
      import
      implicit none
      type(brc_oedometer_def), intent(out) :: def
      integer(c_int) :: r
    end function brc_oedometer_def_default
    function brc_scenario_get_oedometer_def(scenario, index, out) bind(c, &
        name="brc_scenario_get_oedometer_def") result(r)
      import
      implicit none
      type(c_ptr), value :: scenario
      integer(c_int32_t), value :: index
      type(brc_oedometer_def), intent(out) :: out
      integer(c_int) :: r
    end function brc_scenario_get_oedometer_def
    function brc_scenario_get_oedometer_stresses(scenario, capacity, stresses, count) bind(c, &
        name="brc_scenario_get_oedometer_stresses") result(r)
      import
      implicit none
      type(c_ptr), value :: scenario
      integer(c_int32_t), value :: capacity
      type(c_ptr), value :: stresses
      integer(c_int32_t), intent(out) :: count
      integer(c_int) :: r
    end function brc_scenario_get_oedometer_stresses
    function brc_world_create_oedometer_abi(abi_version, scenario, def, stresses, stress_count, &
        threads, out_world) bind(c, name="brc_world_create_oedometer_abi") result(r)
      import
      implicit none
      integer(c_int32_t), value :: abi_version
      type(c_ptr), value :: scenario
      type(brc_oedometer_def), intent(in) :: def
      type(c_ptr), value :: stresses
      integer(c_int32_t), value :: stress_count
      integer(c_int32_t), value :: threads
      type(c_ptr), intent(out) :: out_world
      integer(c_int) :: r
    end function brc_world_create_oedometer_abi
    function brc_world_get_oedometer_status(world, out) bind(c, &
        name="brc_world_get_oedometer_status") result(r)
      import
      implicit none
      type(c_ptr), value :: world
      type(brc_oedometer_status), intent(out) :: out
      integer(c_int) :: r
    end function brc_world_get_oedometer_status
    function brc_world_get_oedometer_stages(world, capacity, stages, count) bind(c, &
        name="brc_world_get_oedometer_stages") result(r)
      import
      implicit none
      type(c_ptr), value :: world
      integer(c_int32_t), value :: capacity
      type(c_ptr), value :: stages
      integer(c_int32_t), intent(out) :: count
      integer(c_int) :: r
    end function brc_world_get_oedometer_stages
  end interface
  public :: brc_abi_version
  public :: brc_version_string, brc_build_info, brc_last_error_message
  public :: brc_status_name, brc_struct_size, brc_world_def_default
  public :: brc_material_def_default, brc_bond_strength_def_default, brc_base_particle_def_default
  public :: brc_world_create_abi, brc_world_destroy, brc_world_is_valid
  public :: brc_world_add_material, brc_world_add_bond_strength, brc_world_add_polygon
  public :: brc_world_add_base_particle, brc_world_add_base_particle_parts, brc_world_add_bond
  public :: brc_world_add_box_walls, brc_world_set_wall, brc_world_set_wall_servo
  public :: brc_world_get_config, brc_world_set_config, brc_world_check_time_step
  public :: brc_world_step, brc_world_get_counts, brc_world_get_step_stats
  public :: brc_world_get_bodies, brc_world_get_body_properties, brc_world_get_vertex_offsets
  public :: brc_world_get_vertices, brc_world_get_contacts, brc_world_get_wall_contacts
  public :: brc_world_get_bonds, brc_world_get_break_events, brc_world_get_walls
  public :: brc_world_get_fragments, brc_world_state_hash, brc_world_state_hash_hex
  public :: brc_world_set_positions, brc_world_set_velocities, brc_world_save_checkpoint
  public :: brc_world_load_checkpoint, brc_world_save_checkpoint_buffer, brc_world_load_checkpoint_buffer
  public :: brc_record_def_default, brc_record_start, brc_record_stop
  public :: brc_record_active, brc_replay, brc_scenario_load_file
  public :: brc_scenario_load_string, brc_scenario_paper, brc_scenario_destroy
  public :: brc_scenario_is_valid, brc_scenario_get_info, brc_scenario_get_test
  public :: brc_world_create_test_abi, brc_world_get_protocol_status, brc_world_run_stage
  public :: brc_world_get_sample, brc_world_get_sample_csv, brc_sample_csv_header
  public :: brc_crush_def_default, brc_scenario_get_crush_def, brc_world_create_crush_abi
  public :: brc_world_get_crush_status, brc_world_get_crush_curve, brc_world_get_fragment_sizes
  public :: brc_oedometer_def_default, brc_scenario_get_oedometer_def, brc_scenario_get_oedometer_stresses
  public :: brc_world_create_oedometer_abi, brc_world_get_oedometer_status, brc_world_get_oedometer_stages
  ! ---- END GENERATED ----

  !> A world: a low-level one (create) or a protocol one (brc_scenario_t%test).
  type, public :: brc_world_t
    type(c_ptr) :: handle = c_null_ptr
  contains
    procedure :: create => world_create
    procedure :: destroy => world_destroy
    procedure :: add_material => world_add_material
    procedure :: add_bond_strength => world_add_bond_strength
    procedure :: add_polygon => world_add_polygon
    procedure :: add_base_particle => world_add_base_particle
    procedure :: add_base_particle_parts => world_add_base_particle_parts
    procedure :: add_bond => world_add_bond
    procedure :: add_box_walls => world_add_box_walls
    procedure :: set_wall => world_set_wall
    procedure :: set_wall_servo => world_set_wall_servo
    procedure :: get_config => world_get_config
    procedure :: set_config => world_set_config
    procedure :: check_time_step => world_check_time_step
    procedure :: step => world_step
    procedure :: counts => world_counts
    procedure :: step_stats => world_step_stats
    procedure :: get_bodies => world_get_bodies
    procedure :: get_body_properties => world_get_body_properties
    procedure :: get_vertices => world_get_vertices
    procedure :: get_contacts => world_get_contacts
    procedure :: get_wall_contacts => world_get_wall_contacts
    procedure :: get_bonds => world_get_bonds
    procedure :: get_break_events => world_get_break_events
    procedure :: get_walls => world_get_walls
    procedure :: get_fragments => world_get_fragments
    procedure :: state_hash => world_state_hash
    procedure :: state_hash_hex => world_state_hash_hex
    procedure :: set_positions => world_set_positions
    procedure :: set_velocities => world_set_velocities
    procedure :: save_checkpoint => world_save_checkpoint
    procedure :: load_checkpoint => world_load_checkpoint
    procedure :: record_start => world_record_start
    procedure :: record_stop => world_record_stop
    procedure :: protocol_status => world_protocol_status
    procedure :: run_stage => world_run_stage
    procedure :: sample => world_sample
    procedure :: sample_csv => world_sample_csv
  end type brc_world_t

  !> A scenario: a campaign of biaxial tests.
  type, public :: brc_scenario_t
    type(c_ptr) :: handle = c_null_ptr
  contains
    procedure :: load_file => scenario_load_file
    procedure :: load_string => scenario_load_string
    procedure :: paper => scenario_paper
    procedure :: destroy => scenario_destroy
    procedure :: info => scenario_info
    procedure :: get_test => scenario_get_test
    procedure :: test => scenario_test
  end type brc_scenario_t

  public :: brc_replay_file

contains

  ! ---- strings -------------------------------------------------------------------

  !> A Fortran string as a NUL-terminated C string (trailing blanks dropped).
  function c_string(s) result(c)
    character(len=*), intent(in) :: s
    character(kind=c_char, len=len_trim(s) + 1) :: c
    c = trim(s) // c_null_char
  end function c_string

  !> A copy of the NUL-terminated C string at p ("" for C_NULL_PTR).
  function f_string(p) result(s)
    type(c_ptr), intent(in) :: p
    character(len=:), allocatable :: s
    character(kind=c_char), pointer :: chars(:)
    integer :: n, k
    if (.not. c_associated(p)) then
      s = ""
      return
    end if
    n = int(c_strlen(p))
    call c_f_pointer(p, chars, [n])
    allocate(character(len=n) :: s)
    do k = 1, n
      s(k:k) = chars(k)
    end do
  end function f_string

  !> A fixed char array of a bind(c) struct (e.g. build info's compiler) as a string.
  function chars_to_string(chars) result(s)
    character(kind=c_char), intent(in) :: chars(:)
    character(len=:), allocatable :: s
    integer :: n, k
    n = 0
    do while (n < size(chars))
      if (chars(n + 1) == c_null_char) exit
      n = n + 1
    end do
    allocate(character(len=n) :: s)
    do k = 1, n
      s(k:k) = chars(k)
    end do
  end function chars_to_string

  !> The message of the last failed call on this thread.
  function brc_error_message() result(s)
    character(len=:), allocatable :: s
    s = f_string(brc_last_error_message())
  end function brc_error_message

  !> The library's version, "MAJOR.MINOR.PATCH".
  function brc_version() result(s)
    character(len=:), allocatable :: s
    s = f_string(brc_version_string())
  end function brc_version

  !> The name of a status, e.g. "BRC_INVALID_ARGUMENT".
  function brc_status_text(status) result(s)
    integer(c_int), intent(in) :: status
    character(len=:), allocatable :: s
    s = f_string(brc_status_name(status))
  end function brc_status_text

  ! ---- output allocation helpers ---------------------------------------------------

  subroutine alloc_f64(a, n, p)
    real(c_double), allocatable, target, intent(out) :: a(:)
    integer(c_int32_t), intent(in) :: n
    type(c_ptr), intent(out) :: p
    allocate(a(max(n, 0)))
    p = c_null_ptr
    if (n > 0) p = c_loc(a)
  end subroutine alloc_f64

  subroutine alloc_i32(a, n, p)
    integer(c_int32_t), allocatable, target, intent(out) :: a(:)
    integer(c_int32_t), intent(in) :: n
    type(c_ptr), intent(out) :: p
    allocate(a(max(n, 0)))
    p = c_null_ptr
    if (n > 0) p = c_loc(a)
  end subroutine alloc_i32

  ! ---- brc_world_t -----------------------------------------------------------------

  !> A new empty world from def (fill it with brc_world_def_default first).
  function world_create(self, def) result(status)
    class(brc_world_t), intent(inout) :: self
    type(brc_world_def), intent(in) :: def
    integer(c_int) :: status
    status = brc_world_create_abi(BRECCIA_ABI_VERSION, def, self%handle)
  end function world_create

  function world_destroy(self) result(status)
    class(brc_world_t), intent(inout) :: self
    integer(c_int) :: status
    status = brc_world_destroy(self%handle)
    if (status == BRC_OK) self%handle = c_null_ptr
  end function world_destroy

  function world_add_material(self, def, id) result(status)
    class(brc_world_t), intent(inout) :: self
    type(brc_material_def), intent(in) :: def
    integer(c_int32_t), intent(out) :: id
    integer(c_int) :: status
    status = brc_world_add_material(self%handle, def, id)
  end function world_add_material

  function world_add_bond_strength(self, def, id) result(status)
    class(brc_world_t), intent(inout) :: self
    type(brc_bond_strength_def), intent(in) :: def
    integer(c_int32_t), intent(out) :: id
    integer(c_int) :: status
    status = brc_world_add_bond_strength(self%handle, def, id)
  end function world_add_bond_strength

  !> xy(2, n): world-frame vertices (m), counter-clockwise.
  function world_add_polygon(self, xy, material, body) result(status)
    class(brc_world_t), intent(inout) :: self
    real(c_double), intent(in), target, contiguous :: xy(:, :)
    integer(c_int32_t), intent(in) :: material
    integer(c_int32_t), intent(out) :: body
    integer(c_int) :: status
    status = brc_world_add_polygon(self%handle, c_loc(xy), int(size(xy, 2), c_int32_t), material, body)
  end function world_add_polygon

  function world_add_base_particle(self, xy, def, first_body, body_count) result(status)
    class(brc_world_t), intent(inout) :: self
    real(c_double), intent(in), target, contiguous :: xy(:, :)
    type(brc_base_particle_def), intent(in) :: def
    integer(c_int32_t), intent(out) :: first_body, body_count
    integer(c_int) :: status
    status = brc_world_add_base_particle(self%handle, c_loc(xy), int(size(xy, 2), c_int32_t), def, &
                                         first_body, body_count)
  end function world_add_base_particle

  !> Pieces given explicitly: piece k (1-based here) has the vertices
  !> xy(:, offsets(k)+1 : offsets(k+1)), offsets(1) = 0 (the C convention).
  function world_add_base_particle_parts(self, xy, offsets, def, first_body, body_count) result(status)
    class(brc_world_t), intent(inout) :: self
    real(c_double), intent(in), target, contiguous :: xy(:, :)
    integer(c_int32_t), intent(in), target, contiguous :: offsets(:)
    type(brc_base_particle_def), intent(in) :: def
    integer(c_int32_t), intent(out) :: first_body, body_count
    integer(c_int) :: status
    status = brc_world_add_base_particle_parts(self%handle, c_loc(xy), c_loc(offsets), &
                                               int(size(offsets) - 1, c_int32_t), def, first_body, body_count)
  end function world_add_base_particle_parts

  function world_add_bond(self, i, j, p0, p1, kn, ks, strength, bond) result(status)
    class(brc_world_t), intent(inout) :: self
    integer(c_int32_t), intent(in) :: i, j, strength
    real(c_double), intent(in) :: p0(2), p1(2), kn, ks
    integer(c_int32_t), intent(out) :: bond
    integer(c_int) :: status
    status = brc_world_add_bond(self%handle, i, j, p0(1), p0(2), p1(1), p1(2), kn, ks, strength, bond)
  end function world_add_bond

  function world_add_box_walls(self, x0, y0, x1, y1, material, first_wall) result(status)
    class(brc_world_t), intent(inout) :: self
    real(c_double), intent(in) :: x0, y0, x1, y1
    integer(c_int32_t), intent(in) :: material
    integer(c_int32_t), intent(out) :: first_wall
    integer(c_int) :: status
    status = brc_world_add_box_walls(self%handle, x0, y0, x1, y1, material, first_wall)
  end function world_add_box_walls

  function world_set_wall(self, wall, mode, velocity, target_stress) result(status)
    class(brc_world_t), intent(inout) :: self
    integer(c_int32_t), intent(in) :: wall, mode
    real(c_double), intent(in) :: velocity, target_stress
    integer(c_int) :: status
    status = brc_world_set_wall(self%handle, wall, mode, velocity, target_stress)
  end function world_set_wall

  function world_set_wall_servo(self, wall, servo_alpha, max_speed, mu) result(status)
    class(brc_world_t), intent(inout) :: self
    integer(c_int32_t), intent(in) :: wall
    real(c_double), intent(in) :: servo_alpha, max_speed, mu
    integer(c_int) :: status
    status = brc_world_set_wall_servo(self%handle, wall, servo_alpha, max_speed, mu)
  end function world_set_wall_servo

  function world_get_config(self, config) result(status)
    class(brc_world_t), intent(in) :: self
    type(brc_config), intent(out) :: config
    integer(c_int) :: status
    status = brc_world_get_config(self%handle, config)
  end function world_get_config

  function world_set_config(self, config) result(status)
    class(brc_world_t), intent(inout) :: self
    type(brc_config), intent(in) :: config
    integer(c_int) :: status
    status = brc_world_set_config(self%handle, config)
  end function world_set_config

  function world_check_time_step(self, check) result(status)
    class(brc_world_t), intent(in) :: self
    type(brc_time_step_check), intent(out) :: check
    integer(c_int) :: status
    status = brc_world_check_time_step(self%handle, check)
  end function world_check_time_step

  function world_step(self, steps) result(status)
    class(brc_world_t), intent(inout) :: self
    integer, intent(in) :: steps
    integer(c_int) :: status
    status = brc_world_step(self%handle, int(steps, c_int64_t))
  end function world_step

  function world_counts(self, counts) result(status)
    class(brc_world_t), intent(in) :: self
    type(brc_counts), intent(out) :: counts
    integer(c_int) :: status
    status = brc_world_get_counts(self%handle, counts)
  end function world_counts

  function world_step_stats(self, stats) result(status)
    class(brc_world_t), intent(in) :: self
    type(brc_step_stats), intent(out) :: stats
    integer(c_int) :: status
    status = brc_world_get_step_stats(self%handle, stats)
  end function world_step_stats

  !> Kinematics per body (allocated here; any may be left out).
  function world_get_bodies(self, x, y, angle, vx, vy, omega, fx, fy, torque) result(status)
    class(brc_world_t), intent(in) :: self
    real(c_double), allocatable, target, intent(out), optional :: x(:), y(:), angle(:), vx(:), vy(:), &
                                                                  omega(:), fx(:), fy(:), torque(:)
    integer(c_int) :: status
    integer(c_int32_t) :: n, cap
    type(c_ptr) :: p(9)
    n = 0
    p = c_null_ptr
    status = brc_world_get_bodies(self%handle, 0_c_int32_t, p(1), p(2), p(3), p(4), p(5), p(6), p(7), p(8), &
                                  p(9), n)
    if (status /= BRC_OK) return
    if (present(x)) call alloc_f64(x, n, p(1))
    if (present(y)) call alloc_f64(y, n, p(2))
    if (present(angle)) call alloc_f64(angle, n, p(3))
    if (present(vx)) call alloc_f64(vx, n, p(4))
    if (present(vy)) call alloc_f64(vy, n, p(5))
    if (present(omega)) call alloc_f64(omega, n, p(6))
    if (present(fx)) call alloc_f64(fx, n, p(7))
    if (present(fy)) call alloc_f64(fy, n, p(8))
    if (present(torque)) call alloc_f64(torque, n, p(9))
    cap = n
    status = brc_world_get_bodies(self%handle, cap, p(1), p(2), p(3), p(4), p(5), p(6), p(7), p(8), p(9), n)
  end function world_get_bodies

  function world_get_body_properties(self, mass, inertia, area, radius, material, base) result(status)
    class(brc_world_t), intent(in) :: self
    real(c_double), allocatable, target, intent(out), optional :: mass(:), inertia(:), area(:), radius(:)
    integer(c_int32_t), allocatable, target, intent(out), optional :: material(:), base(:)
    integer(c_int) :: status
    integer(c_int32_t) :: n, cap
    type(c_ptr) :: p(6)
    n = 0
    p = c_null_ptr
    status = brc_world_get_body_properties(self%handle, 0_c_int32_t, p(1), p(2), p(3), p(4), p(5), p(6), n)
    if (status /= BRC_OK) return
    if (present(mass)) call alloc_f64(mass, n, p(1))
    if (present(inertia)) call alloc_f64(inertia, n, p(2))
    if (present(area)) call alloc_f64(area, n, p(3))
    if (present(radius)) call alloc_f64(radius, n, p(4))
    if (present(material)) call alloc_i32(material, n, p(5))
    if (present(base)) call alloc_i32(base, n, p(6))
    cap = n
    status = brc_world_get_body_properties(self%handle, cap, p(1), p(2), p(3), p(4), p(5), p(6), n)
  end function world_get_body_properties

  !> xy(2, vertices) world-frame vertices; offsets(bodies + 1), 0-based as in C.
  function world_get_vertices(self, xy, offsets) result(status)
    class(brc_world_t), intent(in) :: self
    real(c_double), allocatable, target, intent(out) :: xy(:, :)
    integer(c_int32_t), allocatable, target, intent(out) :: offsets(:)
    integer(c_int) :: status
    integer(c_int32_t) :: n, cap
    type(c_ptr) :: p
    n = 0
    status = brc_world_get_vertex_offsets(self%handle, 0_c_int32_t, c_null_ptr, n)
    if (status /= BRC_OK) return
    call alloc_i32(offsets, n, p)
    cap = n
    status = brc_world_get_vertex_offsets(self%handle, cap, p, n)
    if (status /= BRC_OK) return
    status = brc_world_get_vertices(self%handle, 0_c_int32_t, c_null_ptr, n)
    if (status /= BRC_OK) return
    allocate(xy(2, n))
    p = c_null_ptr
    if (n > 0) p = c_loc(xy)
    cap = n
    status = brc_world_get_vertices(self%handle, cap, p, n)
  end function world_get_vertices

  function world_get_contacts(self, i, j, fn, ft, nx, ny, px, py, depth, area) result(status)
    class(brc_world_t), intent(in) :: self
    integer(c_int32_t), allocatable, target, intent(out), optional :: i(:), j(:)
    real(c_double), allocatable, target, intent(out), optional :: fn(:), ft(:), nx(:), ny(:), px(:), py(:), &
                                                                  depth(:), area(:)
    integer(c_int) :: status
    integer(c_int32_t) :: n, cap
    type(c_ptr) :: p(10)
    n = 0
    p = c_null_ptr
    status = brc_world_get_contacts(self%handle, 0_c_int32_t, p(1), p(2), p(3), p(4), p(5), p(6), p(7), &
                                    p(8), p(9), p(10), n)
    if (status /= BRC_OK) return
    if (present(i)) call alloc_i32(i, n, p(1))
    if (present(j)) call alloc_i32(j, n, p(2))
    if (present(fn)) call alloc_f64(fn, n, p(3))
    if (present(ft)) call alloc_f64(ft, n, p(4))
    if (present(nx)) call alloc_f64(nx, n, p(5))
    if (present(ny)) call alloc_f64(ny, n, p(6))
    if (present(px)) call alloc_f64(px, n, p(7))
    if (present(py)) call alloc_f64(py, n, p(8))
    if (present(depth)) call alloc_f64(depth, n, p(9))
    if (present(area)) call alloc_f64(area, n, p(10))
    cap = n
    status = brc_world_get_contacts(self%handle, cap, p(1), p(2), p(3), p(4), p(5), p(6), p(7), p(8), p(9), &
                                    p(10), n)
  end function world_get_contacts

  function world_get_wall_contacts(self, wall, body, fn, ft, nx, ny, px, py, depth, area) result(status)
    class(brc_world_t), intent(in) :: self
    integer(c_int32_t), allocatable, target, intent(out), optional :: wall(:), body(:)
    real(c_double), allocatable, target, intent(out), optional :: fn(:), ft(:), nx(:), ny(:), px(:), py(:), &
                                                                  depth(:), area(:)
    integer(c_int) :: status
    integer(c_int32_t) :: n, cap
    type(c_ptr) :: p(10)
    n = 0
    p = c_null_ptr
    status = brc_world_get_wall_contacts(self%handle, 0_c_int32_t, p(1), p(2), p(3), p(4), p(5), p(6), p(7), &
                                         p(8), p(9), p(10), n)
    if (status /= BRC_OK) return
    if (present(wall)) call alloc_i32(wall, n, p(1))
    if (present(body)) call alloc_i32(body, n, p(2))
    if (present(fn)) call alloc_f64(fn, n, p(3))
    if (present(ft)) call alloc_f64(ft, n, p(4))
    if (present(nx)) call alloc_f64(nx, n, p(5))
    if (present(ny)) call alloc_f64(ny, n, p(6))
    if (present(px)) call alloc_f64(px, n, p(7))
    if (present(py)) call alloc_f64(py, n, p(8))
    if (present(depth)) call alloc_f64(depth, n, p(9))
    if (present(area)) call alloc_f64(area, n, p(10))
    cap = n
    status = brc_world_get_wall_contacts(self%handle, cap, p(1), p(2), p(3), p(4), p(5), p(6), p(7), p(8), &
                                         p(9), p(10), n)
  end function world_get_wall_contacts

  function world_get_bonds(self, i, j, base, mode, fn, fs, moment, length) result(status)
    class(brc_world_t), intent(in) :: self
    integer(c_int32_t), allocatable, target, intent(out), optional :: i(:), j(:), base(:), mode(:)
    real(c_double), allocatable, target, intent(out), optional :: fn(:), fs(:), moment(:), length(:)
    integer(c_int) :: status
    integer(c_int32_t) :: n, cap
    type(c_ptr) :: p(8)
    n = 0
    p = c_null_ptr
    status = brc_world_get_bonds(self%handle, 0_c_int32_t, p(1), p(2), p(3), p(4), p(5), p(6), p(7), p(8), n)
    if (status /= BRC_OK) return
    if (present(i)) call alloc_i32(i, n, p(1))
    if (present(j)) call alloc_i32(j, n, p(2))
    if (present(base)) call alloc_i32(base, n, p(3))
    if (present(mode)) call alloc_i32(mode, n, p(4))
    if (present(fn)) call alloc_f64(fn, n, p(5))
    if (present(fs)) call alloc_f64(fs, n, p(6))
    if (present(moment)) call alloc_f64(moment, n, p(7))
    if (present(length)) call alloc_f64(length, n, p(8))
    cap = n
    status = brc_world_get_bonds(self%handle, cap, p(1), p(2), p(3), p(4), p(5), p(6), p(7), p(8), n)
  end function world_get_bonds

  !> Bond failures from event `first` (0-based) on.
  function world_get_break_events(self, first, events) result(status)
    class(brc_world_t), intent(in) :: self
    integer(c_int32_t), intent(in) :: first
    type(brc_break_event), allocatable, target, intent(out) :: events(:)
    integer(c_int) :: status
    integer(c_int32_t) :: n, cap
    n = 0
    status = brc_world_get_break_events(self%handle, first, 0_c_int32_t, c_null_ptr, n)
    if (status /= BRC_OK) return
    allocate(events(n))
    cap = n
    if (n > 0) status = brc_world_get_break_events(self%handle, first, cap, c_loc(events), n)
  end function world_get_break_events

  function world_get_walls(self, walls) result(status)
    class(brc_world_t), intent(in) :: self
    type(brc_wall_state), allocatable, target, intent(out) :: walls(:)
    integer(c_int) :: status
    integer(c_int32_t) :: n, cap
    n = 0
    status = brc_world_get_walls(self%handle, 0_c_int32_t, c_null_ptr, n)
    if (status /= BRC_OK) return
    allocate(walls(n))
    cap = n
    if (n > 0) status = brc_world_get_walls(self%handle, cap, c_loc(walls), n)
  end function world_get_walls

  !> label(bodies): each body's fragment (0-based); count: the number of fragments.
  function world_get_fragments(self, label, count) result(status)
    class(brc_world_t), intent(in) :: self
    integer(c_int32_t), allocatable, target, intent(out) :: label(:)
    integer(c_int32_t), intent(out) :: count
    integer(c_int) :: status
    integer(c_int32_t) :: n, cap
    type(c_ptr) :: p
    n = 0
    status = brc_world_get_fragments(self%handle, 0_c_int32_t, c_null_ptr, n, count)
    if (status /= BRC_OK) return
    call alloc_i32(label, n, p)
    cap = n
    status = brc_world_get_fragments(self%handle, cap, p, n, count)
  end function world_get_fragments

  !> The 64-bit state hash (its bits in a signed integer: Fortran has no unsigned).
  function world_state_hash(self, hash) result(status)
    class(brc_world_t), intent(in) :: self
    integer(c_int64_t), intent(out) :: hash
    integer(c_int) :: status
    status = brc_world_state_hash(self%handle, hash)
  end function world_state_hash

  !> The state hash as 16 lower-case hex digits.
  function world_state_hash_hex(self, hex) result(status)
    class(brc_world_t), intent(in) :: self
    character(len=16), intent(out) :: hex
    integer(c_int) :: status
    character(kind=c_char), target :: buf(17)
    integer :: k
    hex = ""
    status = brc_world_state_hash_hex(self%handle, c_loc(buf), 17_c_int32_t)
    if (status /= BRC_OK) return
    do k = 1, 16
      hex(k:k) = buf(k)
    end do
  end function world_state_hash_hex

  !> Sets bodies first .. first+n-1 (first 0-based); each array optional, all of length n.
  function world_set_positions(self, first, x, y, angle) result(status)
    class(brc_world_t), intent(inout) :: self
    integer(c_int32_t), intent(in) :: first
    real(c_double), intent(in), target, contiguous, optional :: x(:), y(:), angle(:)
    integer(c_int) :: status
    type(c_ptr) :: p(3)
    integer(c_int32_t) :: n, cap
    p = c_null_ptr
    n = 0
    if (present(x)) then
      p(1) = c_loc(x)
      n = int(size(x), c_int32_t)
    end if
    if (present(y)) then
      p(2) = c_loc(y)
      n = int(size(y), c_int32_t)
    end if
    if (present(angle)) then
      p(3) = c_loc(angle)
      n = int(size(angle), c_int32_t)
    end if
    cap = n
    status = brc_world_set_positions(self%handle, first, cap, p(1), p(2), p(3))
  end function world_set_positions

  function world_set_velocities(self, first, vx, vy, omega) result(status)
    class(brc_world_t), intent(inout) :: self
    integer(c_int32_t), intent(in) :: first
    real(c_double), intent(in), target, contiguous, optional :: vx(:), vy(:), omega(:)
    integer(c_int) :: status
    type(c_ptr) :: p(3)
    integer(c_int32_t) :: n, cap
    p = c_null_ptr
    n = 0
    if (present(vx)) then
      p(1) = c_loc(vx)
      n = int(size(vx), c_int32_t)
    end if
    if (present(vy)) then
      p(2) = c_loc(vy)
      n = int(size(vy), c_int32_t)
    end if
    if (present(omega)) then
      p(3) = c_loc(omega)
      n = int(size(omega), c_int32_t)
    end if
    cap = n
    status = brc_world_set_velocities(self%handle, first, cap, p(1), p(2), p(3))
  end function world_set_velocities

  function world_save_checkpoint(self, path) result(status)
    class(brc_world_t), intent(in) :: self
    character(len=*), intent(in) :: path
    integer(c_int) :: status
    status = brc_world_save_checkpoint(self%handle, c_string(path))
  end function world_save_checkpoint

  function world_load_checkpoint(self, path) result(status)
    class(brc_world_t), intent(inout) :: self
    character(len=*), intent(in) :: path
    integer(c_int) :: status
    status = brc_world_load_checkpoint(self%handle, c_string(path))
  end function world_load_checkpoint

  !> Starts a run record; hash_every / checkpoint_every default to the library's.
  function world_record_start(self, path, hash_every, checkpoint_every) result(status)
    class(brc_world_t), intent(inout) :: self
    character(len=*), intent(in) :: path
    integer, intent(in), optional :: hash_every, checkpoint_every
    integer(c_int) :: status
    type(brc_record_def) :: def
    status = brc_record_def_default(def)
    if (present(hash_every)) def%hash_every = int(hash_every, c_int64_t)
    if (present(checkpoint_every)) def%checkpoint_every = int(checkpoint_every, c_int64_t)
    status = brc_record_start(self%handle, c_string(path), def)
  end function world_record_start

  function world_record_stop(self) result(status)
    class(brc_world_t), intent(inout) :: self
    integer(c_int) :: status
    status = brc_record_stop(self%handle)
  end function world_record_stop

  function world_protocol_status(self, st) result(status)
    class(brc_world_t), intent(in) :: self
    type(brc_protocol_status), intent(out) :: st
    integer(c_int) :: status
    status = brc_world_get_protocol_status(self%handle, st)
  end function world_protocol_status

  !> Runs the current stage to its end (or max_steps, default unlimited).
  function world_run_stage(self, steps_run, max_steps) result(status)
    class(brc_world_t), intent(inout) :: self
    integer(c_int64_t), intent(out) :: steps_run
    integer(c_int64_t), intent(in), optional :: max_steps
    integer(c_int) :: status
    integer(c_int64_t) :: m
    m = huge(m)
    if (present(max_steps)) m = max_steps
    status = brc_world_run_stage(self%handle, m, steps_run)
  end function world_run_stage

  function world_sample(self, smp) result(status)
    class(brc_world_t), intent(in) :: self
    type(brc_sample), intent(out) :: smp
    integer(c_int) :: status
    status = brc_world_get_sample(self%handle, smp)
  end function world_sample

  !> The curves.csv row of the current measurements.
  function world_sample_csv(self, row) result(status)
    class(brc_world_t), intent(in) :: self
    character(len=:), allocatable, intent(out) :: row
    integer(c_int) :: status
    integer(c_int32_t) :: n, cap
    character(kind=c_char), allocatable, target :: buf(:)
    row = ""
    n = 0
    status = brc_world_get_sample_csv(self%handle, c_null_ptr, 0_c_int32_t, n)
    if (status /= BRC_OK) return
    allocate(buf(n + 1))
    cap = n + 1_c_int32_t
    status = brc_world_get_sample_csv(self%handle, c_loc(buf), cap, n)
    if (status == BRC_OK) row = chars_to_string(buf)
  end function world_sample_csv

  ! ---- brc_scenario_t -------------------------------------------------------------

  function scenario_load_file(self, path) result(status)
    class(brc_scenario_t), intent(inout) :: self
    character(len=*), intent(in) :: path
    integer(c_int) :: status
    status = brc_scenario_load_file(c_string(path), self%handle)
  end function scenario_load_file

  function scenario_load_string(self, toml) result(status)
    class(brc_scenario_t), intent(inout) :: self
    character(len=*), intent(in) :: toml
    integer(c_int) :: status
    status = brc_scenario_load_string(c_string(toml), self%handle)
  end function scenario_load_string

  function scenario_paper(self, quick) result(status)
    class(brc_scenario_t), intent(inout) :: self
    logical, intent(in) :: quick
    integer(c_int) :: status
    integer(c_int32_t) :: q
    q = 0
    if (quick) q = 1
    status = brc_scenario_paper(q, self%handle)
  end function scenario_paper

  function scenario_destroy(self) result(status)
    class(brc_scenario_t), intent(inout) :: self
    integer(c_int) :: status
    status = brc_scenario_destroy(self%handle)
    if (status == BRC_OK) self%handle = c_null_ptr
  end function scenario_destroy

  function scenario_info(self, info, name) result(status)
    class(brc_scenario_t), intent(in) :: self
    type(brc_scenario_info), intent(out) :: info
    character(len=:), allocatable, intent(out), optional :: name
    integer(c_int) :: status
    status = brc_scenario_get_info(self%handle, info)
    if (present(name)) name = chars_to_string(info%name)
  end function scenario_info

  !> Test `index` (0-based): its series ('A' or 'B') and sigma3 (Pa).
  function scenario_get_test(self, index, series, sigma3) result(status)
    class(brc_scenario_t), intent(in) :: self
    integer(c_int32_t), intent(in) :: index
    character(len=1), intent(out) :: series
    real(c_double), intent(out) :: sigma3
    integer(c_int) :: status
    integer(c_int32_t) :: s
    status = brc_scenario_get_test(self%handle, index, s, sigma3)
    series = achar(s)
  end function scenario_get_test

  !> The protocol world of test `index` (0-based).
  function scenario_test(self, index, world, threads) result(status)
    class(brc_scenario_t), intent(in) :: self
    integer(c_int32_t), intent(in) :: index
    type(brc_world_t), intent(inout) :: world
    integer, intent(in), optional :: threads
    integer(c_int) :: status
    integer(c_int32_t) :: t
    t = 1
    if (present(threads)) t = int(threads, c_int32_t)
    status = brc_world_create_test_abi(BRECCIA_ABI_VERSION, self%handle, index, t, world%handle)
  end function scenario_test

  !> Replays a run record; result%summary (via chars_to_string) says what it found.
  function brc_replay_file(path, result, summary, from_checkpoint) result(status)
    character(len=*), intent(in) :: path
    type(brc_replay_result), intent(out) :: result
    character(len=:), allocatable, intent(out), optional :: summary
    integer, intent(in), optional :: from_checkpoint
    integer(c_int) :: status
    integer(c_int32_t) :: k
    k = 0
    if (present(from_checkpoint)) k = int(from_checkpoint, c_int32_t)
    status = brc_replay(c_string(path), k, result)
    if (present(summary)) summary = chars_to_string(result%summary)
  end function brc_replay_file

end module breccia
