! Test of the Fortran binding: struct layouts against the library's sizeof
! report, statuses and messages, the allocating getters, strings, checkpoints,
! run records, and a protocol world. Exits non-zero on any failure.
program test_breccia
  use, intrinsic :: iso_c_binding
  use breccia
  implicit none
  integer :: failures = 0, checks = 0
  type(brc_build_info_t) :: info
  type(brc_world_t) :: w, v, dead
  type(brc_world_def) :: def
  type(brc_material_def) :: mat
  type(brc_bond_strength_def) :: bs
  type(brc_base_particle_def) :: base
  type(brc_config) :: cfg
  type(brc_counts) :: n
  type(brc_time_step_check) :: tsc
  type(brc_step_stats) :: stats
  type(brc_replay_result) :: rep
  type(brc_scenario_t) :: sc
  type(brc_scenario_info) :: sinfo
  type(brc_protocol_status) :: st
  type(brc_sample) :: smp
  type(brc_break_event), allocatable :: events(:)
  type(brc_wall_state), allocatable :: walls(:)
  real(c_double), allocatable :: x(:), y(:), vy(:), mass(:), xy(:, :), fn(:)
  integer(c_int32_t), allocatable :: offsets(:), bi(:), label(:), material(:)
  integer(c_int32_t) :: id, first, count, nfrag
  integer(c_int64_t) :: h1, h2, steps
  real(c_double) :: sq(2, 4), cw(2, 4), sigma3
  character(len=16) :: hex
  character(len=:), allocatable :: text, summary, row
  character(len=1) :: series

  sq = reshape([0.0_c_double, 0.0_c_double, 0.1_c_double, 0.0_c_double, 0.1_c_double, 0.1_c_double, &
                0.0_c_double, 0.1_c_double], [2, 4])
  cw = sq(:, [4, 3, 2, 1])

  ! ---- the library and the module agree on every layout ----
  call expect(BRC_OK, brc_build_info(info), "build_info")
  call truth(info%abi_version == BRECCIA_ABI_VERSION, "abi version")
  call truth(brc_abi_version() == BRECCIA_ABI_VERSION, "brc_abi_version")
  call truth(info%sizeof_build_info == c_sizeof(info), "sizeof build_info")
  call truth(info%sizeof_config == c_sizeof(cfg), "sizeof config")
  call truth(info%sizeof_world_def == c_sizeof(def), "sizeof world_def")
  call truth(info%sizeof_material_def == c_sizeof(mat), "sizeof material_def")
  call truth(info%sizeof_bond_strength_def == c_sizeof(bs), "sizeof bond_strength_def")
  call truth(info%sizeof_base_particle_def == c_sizeof(base), "sizeof base_particle_def")
  call truth(info%sizeof_counts == c_sizeof(n), "sizeof counts")
  call truth(info%sizeof_step_stats == c_sizeof(stats), "sizeof step_stats")
  call truth(info%sizeof_time_step_check == c_sizeof(tsc), "sizeof time_step_check")
  call truth(info%sizeof_replay_result == c_sizeof(rep), "sizeof replay_result")
  call truth(info%sizeof_scenario_info == c_sizeof(sinfo), "sizeof scenario_info")
  call truth(info%sizeof_protocol_status == c_sizeof(st), "sizeof protocol_status")
  call truth(info%sizeof_sample == c_sizeof(smp), "sizeof sample")
  allocate(events(1), walls(1))
  call truth(info%sizeof_break_event == c_sizeof(events(1)), "sizeof break_event")
  call truth(info%sizeof_wall_state == c_sizeof(walls(1)), "sizeof wall_state")
  call truth(len(brc_version()) >= 5, "version string")
  call truth(brc_status_text(BRC_FILE_ERROR) == "BRC_FILE_ERROR", "status name")

  ! ---- building, with the failures first ----
  call expect(BRC_OK, brc_world_def_default(def), "def_default")
  def%config%dt = 1.0e-5_c_double
  def%config%gravity_y = -9.81_c_double
  def%config%threads = 0
  call expect(BRC_INVALID_ARGUMENT, w%create(def), "create with threads = 0")
  call truth(index(brc_error_message(), "threads") > 0, "message names the field")
  call truth(.not. c_associated(w%handle), "no handle after a failure")
  def%config%threads = 1
  call expect(BRC_OK, w%create(def), "create")
  call expect(BRC_OK, brc_material_def_default(mat), "material default")
  mat%kn = -1.0_c_double
  call expect(BRC_INVALID_ARGUMENT, w%add_material(mat, id), "negative kn")
  mat%kn = 2.0e7_c_double
  call expect(BRC_OK, w%add_material(mat, id), "add_material")
  call expect(BRC_OK, brc_bond_strength_def_default(bs), "strength default")
  call expect(BRC_OK, w%add_bond_strength(bs, id), "add_bond_strength")
  call expect(BRC_OK, w%add_box_walls(-1.0_c_double, -1.0_c_double, 1.0_c_double, 1.0_c_double, 0, id), "walls")
  call expect(BRC_INVALID_ARGUMENT, w%add_polygon(cw, 0, id), "clockwise polygon")
  call truth(index(brc_error_message(), "brc_world_add_polygon") == 1, "message starts with the function")
  call expect(BRC_OUT_OF_RANGE, w%add_polygon(sq, 3, id), "material out of range")
  call expect(BRC_OK, w%add_polygon(sq, 0, id), "add_polygon")
  call truth(id == 0, "first body id is 0")
  call expect(BRC_OK, brc_base_particle_def_default(base), "base default")
  base%pieces = 3
  base%seed = 4
  call expect(BRC_OK, w%add_base_particle(sq * 2.0_c_double + 0.3_c_double, base, first, count), "base particle")
  call truth(first == 1 .and. count >= 1, "base particle ids")
  call expect(BRC_OK, w%add_base_particle_parts(reshape([0.5_c_double, 0.5_c_double, 0.6_c_double, 0.5_c_double, &
    0.6_c_double, 0.6_c_double, 0.5_c_double, 0.6_c_double, 0.6_c_double, 0.5_c_double, 0.7_c_double, 0.5_c_double, &
    0.7_c_double, 0.6_c_double, 0.6_c_double, 0.6_c_double], [2, 8]), [0, 4, 8], base, first, count), "parts")
  call truth(count == 2, "two parts")
  call expect(BRC_OUT_OF_RANGE, w%add_bond(0, 99, [0.1_c_double, 0.0_c_double], [0.1_c_double, 0.1_c_double], &
    1.0e7_c_double, 1.0e7_c_double, 0, id), "bond to a missing body")
  call expect(BRC_OK, w%add_bond(0, first, [0.1_c_double, 0.0_c_double], [0.1_c_double, 0.1_c_double], &
    1.0e7_c_double, 1.0e7_c_double, 0, id), "add_bond")
  call expect(BRC_OUT_OF_RANGE, w%set_wall(9, BRC_WALL_STRESS, 0.0_c_double, 1.0e5_c_double), "wall 9")
  call expect(BRC_OK, w%set_wall(2, BRC_WALL_STRESS, 0.0_c_double, 1.0e4_c_double), "set_wall")
  call expect(BRC_INVALID_ARGUMENT, w%set_wall_servo(2, 2.0_c_double, 1.0_c_double, 0.0_c_double), "alpha 2")
  call expect(BRC_OK, w%set_wall_servo(2, 0.2_c_double, 1.0_c_double, 0.0_c_double), "set_wall_servo")

  ! ---- config, time step, stepping ----
  call expect(BRC_OK, w%get_config(cfg), "get_config")
  call truth(cfg%dt == 1.0e-5_c_double, "dt kept")
  cfg%damp_t = ieee_nan()
  call expect(BRC_INVALID_ARGUMENT, w%set_config(cfg), "NaN damping")
  cfg%damp_t = 1.0_c_double
  call expect(BRC_OK, w%set_config(cfg), "set_config")
  call expect(BRC_OK, w%check_time_step(tsc), "check_time_step")
  call truth(tsc%dt_critical > 1.0e-5_c_double .and. tsc%unsafe == 0, "a stable step")
  call expect(BRC_INVALID_ARGUMENT, w%step(-1), "negative steps")
  call expect(BRC_OK, w%step(30), "step")
  call expect(BRC_OK, w%step_stats(stats), "step_stats")

  ! ---- reading ----
  call expect(BRC_OK, w%counts(n), "counts")
  call truth(n%step == 30 .and. n%walls == 4 .and. n%materials == 1, "counts values")
  call expect(BRC_OK, w%get_bodies(x=x, y=y, vy=vy), "get_bodies")
  call truth(size(x) == n%bodies .and. size(vy) == n%bodies, "body array sizes")
  call truth(abs(x(1) - 0.05_c_double) < 1.0e-3_c_double .and. vy(1) < 0.0_c_double, "body 0 falls")
  call expect(BRC_OK, w%get_body_properties(mass=mass, material=material), "get_body_properties")
  call truth(abs(mass(1) - 25.0_c_double) < 1.0e-9_c_double .and. all(material == 0), "mass of the square")
  call expect(BRC_OK, w%get_vertices(xy, offsets), "get_vertices")
  call truth(size(offsets) == n%bodies + 1 .and. offsets(n%bodies + 1) == size(xy, 2), "vertex offsets")
  call expect(BRC_OK, w%get_contacts(fn=fn), "get_contacts")
  call truth(size(fn) == n%contacts, "contacts")
  call expect(BRC_OK, w%get_wall_contacts(body=bi), "get_wall_contacts")
  call truth(size(bi) == n%wall_contacts, "wall contacts")
  call expect(BRC_OK, w%get_bonds(i=bi), "get_bonds")
  call truth(size(bi) == n%bonds, "bonds")
  call expect(BRC_OK, w%get_break_events(0, events), "break events")
  call truth(size(events) == n%break_events, "break event count")
  call expect(BRC_OUT_OF_RANGE, w%get_break_events(99, events), "break events from 99")
  call expect(BRC_OK, w%get_walls(walls), "get_walls")
  call truth(size(walls) == 4 .and. walls(3)%mode == BRC_WALL_STRESS, "walls")
  call expect(BRC_OK, w%get_fragments(label, nfrag), "fragments")
  call truth(size(label) == n%bodies .and. nfrag >= 2, "fragment labels")
  call expect(BRC_OK, w%state_hash(h1), "state_hash")
  call expect(BRC_OK, w%state_hash_hex(hex), "state_hash_hex")
  call truth(hex == to_hex(h1), "hex agrees with the integer")

  ! ---- writing ----
  call expect(BRC_INVALID_ARGUMENT, w%set_positions(0, x=[ieee_nan()]), "NaN position")
  call expect(BRC_OUT_OF_RANGE, w%set_velocities(n%bodies, vx=[1.0_c_double]), "velocity past the end")
  call expect(BRC_OK, w%state_hash(h2), "hash")
  call truth(h1 == h2, "failed setters change nothing")
  call expect(BRC_OK, w%set_positions(0, x=[0.3_c_double], angle=[0.1_c_double]), "set_positions")
  call expect(BRC_OK, w%set_velocities(0, vx=[1.0_c_double], omega=[0.5_c_double]), "set_velocities")
  call expect(BRC_OK, w%get_bodies(x=x), "bodies")
  call truth(x(1) == 0.3_c_double, "position set")

  ! ---- checkpoints ----
  call expect(BRC_OK, w%save_checkpoint("fortran_test.brc"), "save_checkpoint")
  call expect(BRC_OK, w%state_hash(h1), "hash")
  call expect(BRC_OK, w%step(10), "step")
  call expect(BRC_FILE_ERROR, w%load_checkpoint("/nonexistent-dir/none.brc"), "missing checkpoint")
  call expect(BRC_OK, w%load_checkpoint("fortran_test.brc"), "load_checkpoint")
  call expect(BRC_OK, w%state_hash(h2), "hash")
  call truth(h1 == h2, "checkpoint restores the state")

  ! ---- run record and replay ----
  call expect(BRC_OK, w%record_start("fortran_test.brr", hash_every=5, checkpoint_every=20), "record_start")
  call expect(BRC_STATE_ERROR, w%record_start("fortran_test.brr"), "second record_start")
  call expect(BRC_OK, w%step(12), "step recorded")
  call expect(BRC_OK, w%set_velocities(1, vy=[0.2_c_double]), "journalled call")
  call expect(BRC_OK, w%step(25), "step recorded")
  call expect(BRC_OK, w%record_stop(), "record_stop")
  call expect(BRC_OK, brc_replay_file("fortran_test.brr", rep, summary), "replay")
  call truth(rep%identical == 1 .and. index(summary, "bit-identical") > 0, "replay identical: " // summary)
  call expect(BRC_FILE_ERROR, brc_replay_file("/nonexistent-dir/none.brr", rep), "replay of nothing")

  ! ---- handles ----
  call expect(BRC_OK, v%create(def), "create v")
  dead = v
  call expect(BRC_OK, v%destroy(), "destroy v")
  call truth(.not. c_associated(v%handle), "destroy clears the handle")
  call expect(BRC_INVALID_HANDLE, dead%step(1), "destroyed handle")
  call expect(BRC_INVALID_HANDLE, dead%destroy(), "destroyed twice")
  ! A new world may take the old one's memory: the old handle stays dead.
  call expect(BRC_OK, v%create(def), "create v again")
  call truth(brc_world_is_valid(dead%handle) == 0, "stale handle invalid")
  call truth(brc_world_is_valid(v%handle) == 1, "new handle valid")
  call expect(BRC_INVALID_HANDLE, dead%step(1), "stale handle after a new world")
  call expect(BRC_OK, v%destroy(), "destroy v again")
  call expect(BRC_OK, w%destroy(), "destroy w")

  ! ---- strings ----
  text = f_string(c_null_ptr)
  call truth(len(text) == 0, "f_string of NULL")
  call truth(len(c_string("abc  ")) == 4, "c_string trims and adds a NUL")

  ! ---- a protocol world ----
  call expect(BRC_INVALID_ARGUMENT, sc%load_string("[generation]" // achar(10) // "bogus = 1"), "bad scenario")
  call expect(BRC_OK, sc%load_string("name = ""tiny""" // achar(10) // "[campaign]" // achar(10) // &
    "series = [""A""]" // achar(10) // "sigma3_mpa = [0.5]" // achar(10) // "[generation]" // achar(10) // &
    "count = 10" // achar(10) // "[compaction]" // achar(10) // "min_steps = 100" // achar(10) // &
    "max_steps = 300" // achar(10) // "[shear]" // achar(10) // "strain_rate = 1.0" // achar(10) // &
    "final_strain = 0.005" // achar(10)), "scenario")
  call expect(BRC_OK, sc%info(sinfo, text), "scenario info")
  call truth(text == "tiny" .and. sinfo%tests == 1, "scenario name and tests")
  call expect(BRC_OK, sc%get_test(0, series, sigma3), "get_test")
  call truth(series == "A" .and. sigma3 == 0.5e6_c_double, "test 0")
  call expect(BRC_OUT_OF_RANGE, sc%get_test(1, series, sigma3), "test 1")
  call expect(BRC_OK, sc%test(0, v), "create_test")
  call expect(BRC_OK, sc%destroy(), "destroy scenario")
  call expect(BRC_OK, v%protocol_status(st), "status")
  call truth(st%stage == BRC_STAGE_COMPACTION, "starts in compaction")
  call expect(BRC_OK, v%run_stage(steps), "compaction")
  call expect(BRC_OK, v%run_stage(steps), "shear")
  call expect(BRC_OK, v%protocol_status(st), "status")
  call truth(st%stage == BRC_STAGE_DONE, "done")
  call expect(BRC_OK, v%sample(smp), "sample")
  call truth(smp%step > 0 .and. smp%axial_strain >= 0.005_c_double, "sheared to the end")
  call expect(BRC_OK, v%sample_csv(row), "sample_csv")
  call truth(len(row) > 20, "csv row")
  call expect(BRC_OK, v%destroy(), "destroy test")

  ! (gfortran keeps the main program's allocations to the end: free them so
  ! that a leak checker sees only real leaks)
  if (allocated(events)) deallocate(events)
  if (allocated(walls)) deallocate(walls)
  if (allocated(x)) deallocate(x)
  if (allocated(y)) deallocate(y)
  if (allocated(vy)) deallocate(vy)
  if (allocated(mass)) deallocate(mass)
  if (allocated(xy)) deallocate(xy)
  if (allocated(fn)) deallocate(fn)
  if (allocated(offsets)) deallocate(offsets)
  if (allocated(bi)) deallocate(bi)
  if (allocated(label)) deallocate(label)
  if (allocated(material)) deallocate(material)
  if (allocated(text)) deallocate(text)
  if (allocated(summary)) deallocate(summary)
  if (allocated(row)) deallocate(row)
  write (*, '(i0,a,i0,a)') checks, " checks, ", failures, " failures"
  if (failures > 0) error stop 1

contains

  subroutine expect(want, got, what)
    integer(c_int), intent(in) :: want, got
    character(len=*), intent(in) :: what
    checks = checks + 1
    if (want /= got) then
      failures = failures + 1
      write (*, '(a,a,a,a,a,a,a,a)') "FAIL ", what, ": got ", brc_status_text(got), ", want ", &
        brc_status_text(want), ": ", brc_error_message()
    else if (want /= BRC_OK .and. len(brc_error_message()) == 0) then
      failures = failures + 1
      write (*, '(a,a,a)') "FAIL ", what, ": no message"
    end if
  end subroutine expect

  subroutine truth(cond, what)
    logical, intent(in) :: cond
    character(len=*), intent(in) :: what
    checks = checks + 1
    if (.not. cond) then
      failures = failures + 1
      write (*, '(a,a)') "FAIL ", what
    end if
  end subroutine truth

  function ieee_nan() result(v)
    use, intrinsic :: ieee_arithmetic, only: ieee_value, ieee_quiet_nan
    real(c_double) :: v
    v = ieee_value(v, ieee_quiet_nan)
  end function ieee_nan

  function to_hex(h) result(s)
    integer(c_int64_t), intent(in) :: h
    character(len=16) :: s
    character(len=16), parameter :: digits = "0123456789abcdef"
    integer :: k
    do k = 0, 15
      s(16 - k:16 - k) = digits(ibits(h, 4 * k, 4) + 1:ibits(h, 4 * k, 4) + 1)
    end do
  end function to_hex

end program test_breccia
