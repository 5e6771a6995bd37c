! A box of hexagons and one breakable slab settling under gravity: the same
! scene as examples/c/box.c and capi/python/examples/box.py (all three print
! the same state hash). Usage: example_box [steps]
program example_box
  use, intrinsic :: iso_c_binding
  use breccia
  implicit none
  type(brc_world_t) :: world
  type(brc_world_def) :: def
  type(brc_material_def) :: mat
  type(brc_bond_strength_def) :: strength
  type(brc_base_particle_def) :: base
  type(brc_counts) :: n
  integer(c_int32_t) :: rock, bond_strength, id, first, pieces
  real(c_double) :: hex(2, 6), xy(2, 6), slab(2, 4), cx, cy
  character(len=16) :: hash
  character(len=32) :: arg
  integer :: steps, r, c

  steps = 20000
  if (command_argument_count() > 0) then
    call get_command_argument(1, arg)
    read (arg, *) steps
  end if
  if (brc_abi_version() /= BRECCIA_ABI_VERSION) stop "the library's ABI differs from this module's"

  call check(brc_world_def_default(def))
  def%config%dt = 2.0e-5_c_double
  def%config%gravity_y = -9.81_c_double
  def%config%damp_t = 10.0_c_double
  def%seed = 1
  call check(world%create(def))

  call check(brc_material_def_default(mat))
  call check(world%add_material(mat, rock))
  call check(brc_bond_strength_def_default(strength))
  call check(world%add_bond_strength(strength, bond_strength))
  call check(world%add_box_walls(0.0_c_double, 0.0_c_double, 0.6_c_double, 0.6_c_double, rock, id))

  ! 3 rows of 4 hexagons (counter-clockwise, m)
  hex = reshape([0.05_c_double, 0.0_c_double, 0.025_c_double, 0.045_c_double, -0.025_c_double, 0.045_c_double, &
                 -0.05_c_double, 0.0_c_double, -0.025_c_double, -0.045_c_double, 0.025_c_double, -0.045_c_double], &
                [2, 6])
  do r = 0, 2
    do c = 0, 3
      cx = 0.1_c_double + 0.13_c_double * c
      cy = 0.046_c_double + 0.092_c_double * r
      xy(1, :) = cx + hex(1, :)
      xy(2, :) = cy + hex(2, :)
      call check(world%add_polygon(xy, rock, id))
    end do
  end do

  ! a 0.2 m x 0.1 m slab split into 4 bonded Voronoi pieces
  slab = reshape([0.2_c_double, 0.33_c_double, 0.4_c_double, 0.33_c_double, 0.4_c_double, 0.43_c_double, &
                  0.2_c_double, 0.43_c_double], [2, 4])
  call check(brc_base_particle_def_default(base))
  base%material = rock
  base%bond_strength = bond_strength
  base%split = BRC_SPLIT_VORONOI
  base%pieces = 4
  base%seed = 7
  call check(world%add_base_particle(slab, base, first, pieces))

  call check(world%step(steps))
  call check(world%counts(n))
  call check(world%state_hash_hex(hash))
  write (*, '(a,i0,a,i0,a,i0,a,i0,a,i0)') "bodies=", n%bodies, " bonds=", n%bonds, " contacts=", n%contacts, &
    " wall_contacts=", n%wall_contacts, " step=", n%step
  write (*, '(a,a)') "state_hash=", hash
  call check(world%destroy())

contains

  subroutine check(status)
    integer(c_int), intent(in) :: status
    if (status /= BRC_OK) then
      write (*, '(a,a,a)') brc_status_text(status), ": ", brc_error_message()
      error stop 1
    end if
  end subroutine check

end program example_box
