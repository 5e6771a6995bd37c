! A biaxial test stage by stage (as examples/c/biaxial.c): prints the
! measurements at each stage's end and the state hash `breccia run` prints for
! the same scenario. Usage: example_biaxial [SCENARIO.toml]
program example_biaxial
  use, intrinsic :: iso_c_binding
  use breccia
  implicit none
  type(brc_scenario_t) :: scenario
  type(brc_scenario_info) :: info
  type(brc_world_t) :: test
  type(brc_protocol_status) :: st
  type(brc_sample) :: smp
  character(len=:), allocatable :: name
  character(len=1) :: series
  character(len=256) :: path
  character(len=16) :: hash
  real(c_double) :: sigma3
  integer(c_int64_t) :: steps

  if (command_argument_count() > 0) then
    call get_command_argument(1, path)
    call check(scenario%load_file(trim(path)))
  else
    call check(scenario%paper(.true.))
  end if
  call check(scenario%info(info, name))
  call check(scenario%get_test(0, series, sigma3))
  write (*, '(a,a,a,i0,a,a,a,g0.4,a)') "scenario ", name, ": ", info%tests, " tests; running series ", series, &
    " at ", sigma3 / 1.0e6_c_double, " MPa"
  call check(scenario%test(0, test))
  call check(scenario%destroy())
  do
    call check(test%protocol_status(st))
    if (st%stage == BRC_STAGE_DONE) exit
    call check(test%run_stage(steps))
    call check(test%sample(smp))
    write (*, '(a,i8,a,f7.4,a,f7.4,a,f6.3)') merge("compaction", "shear     ", st%stage == BRC_STAGE_COMPACTION), &
      steps, " steps: axial strain ", smp%axial_strain, ", sin(phi) ", smp%sin_phi_boundary, ", Z ", smp%z
  end do
  call check(test%state_hash_hex(hash))
  write (*, '(a,a)') "state_hash=", hash
  call check(test%destroy())
  deallocate(name)

contains

  subroutine check(status)
    integer(c_int), intent(in) :: status
    if (status /= BRC_OK) then
      write (*, '(a,a,a)') brc_status_text(status), ": ", brc_error_message()
      error stop 1
    end if
  end subroutine check

end program example_biaxial
