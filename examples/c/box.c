/* A box of hexagons and one breakable base particle settling under gravity.
 * The same scene as capi/fortran/example_box.f90 and capi/python/examples/box.py:
 * the three print the same state hash (tests/capi.cmake compares them).
 * Build: cc box.c $(pkg-config --cflags --libs breccia) */
#include <stdio.h>
#include <stdlib.h>

#include <breccia/breccia.h>

/* Stops with the library's message on any failure. */
#define CHECK(call)                                                                  \
  do {                                                                               \
    brc_status s_ = (call);                                                          \
    if (s_ != BRC_OK) {                                                              \
      fprintf(stderr, "%s failed: %s: %s\n", #call, brc_status_name(s_),            \
              brc_last_error_message());                                             \
      exit(1);                                                                       \
    }                                                                                \
  } while (0)

int main(int argc, char** argv) {
  long steps = argc > 1 ? atol(argv[1]) : 20000;
  if (brc_abi_version() != BRC_ABI_VERSION) {
    fprintf(stderr, "built for ABI %d, loaded %d\n", BRC_ABI_VERSION, brc_abi_version());
    return 1;
  }

  brc_world_def def;
  CHECK(brc_world_def_default(&def));
  def.config.dt = 2.0e-5;
  def.config.gravity_y = -9.81;
  def.config.damp_t = 10.0;
  def.seed = 1;
  brc_world* world = NULL;
  CHECK(brc_world_create(&def, &world));

  brc_material_def mat;
  CHECK(brc_material_def_default(&mat));
  int32_t rock;
  CHECK(brc_world_add_material(world, &mat, &rock));
  brc_bond_strength_def strength;
  CHECK(brc_bond_strength_def_default(&strength));
  int32_t bond_strength;
  CHECK(brc_world_add_bond_strength(world, &strength, &bond_strength));
  CHECK(brc_world_add_box_walls(world, 0.0, 0.0, 0.6, 0.6, rock, NULL));

  /* 3 rows of 4 hexagons (counter-clockwise, m). */
  static const double hex[12] = {0.05, 0.0, 0.025, 0.045, -0.025, 0.045,
                                 -0.05, 0.0, -0.025, -0.045, 0.025, -0.045};
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 4; ++c) {
      double xy[12];
      const double cx = 0.1 + 0.13 * c, cy = 0.046 + 0.092 * r;
      for (int k = 0; k < 6; ++k) {
        xy[2 * k] = cx + hex[2 * k];
        xy[2 * k + 1] = cy + hex[2 * k + 1];
      }
      int32_t body;
      CHECK(brc_world_add_polygon(world, xy, 6, rock, &body));
    }

  /* A 0.2 m x 0.1 m slab split into 4 bonded Voronoi pieces. */
  const double slab[8] = {0.2, 0.33, 0.4, 0.33, 0.4, 0.43, 0.2, 0.43};
  brc_base_particle_def base;
  CHECK(brc_base_particle_def_default(&base));
  base.material = rock;
  base.bond_strength = bond_strength;
  base.split = BRC_SPLIT_VORONOI;
  base.pieces = 4;
  base.seed = 7;
  int32_t first, pieces;
  CHECK(brc_world_add_base_particle(world, slab, 4, &base, &first, &pieces));

  CHECK(brc_world_step(world, steps));

  brc_counts n;
  CHECK(brc_world_get_counts(world, &n));
  char hash[17];
  CHECK(brc_world_state_hash_hex(world, hash, (int32_t)sizeof hash));
  printf("bodies=%d bonds=%d contacts=%d wall_contacts=%d step=%lld\n", n.bodies, n.bonds, n.contacts,
         n.wall_contacts, (long long)n.step);
  printf("state_hash=%s\n", hash);
  CHECK(brc_world_destroy(world));
  return 0;
}
