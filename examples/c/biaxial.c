/* A biaxial test run stage by stage through the high-level API: load a
 * scenario, make its first test, compact, shear, print the measurements at
 * each stage's end and the state hash (the same as `breccia run` prints for
 * the same scenario). Usage: biaxial [SCENARIO.toml] (default: the paper's
 * quick campaign, first test). Build: cc biaxial.c $(pkg-config --cflags --libs breccia) */
#include <stdio.h>
#include <stdlib.h>

#include <breccia/breccia.h>

#define CHECK(call)                                                                  \
  do {                                                                               \
    brc_status s_ = (call);                                                          \
    if (s_ != BRC_OK) {                                                              \
      fprintf(stderr, "%s failed: %s: %s\n", #call, brc_status_name(s_),            \
              brc_last_error_message());                                             \
      exit(1);                                                                       \
    }                                                                                \
  } while (0)

static const char* stage_name(int32_t s) {
  return s == BRC_STAGE_COMPACTION ? "compaction" : s == BRC_STAGE_SHEAR ? "shear" : "done";
}

int main(int argc, char** argv) {
  brc_scenario* scenario = NULL;
  brc_scenario_info info;
  brc_world* test = NULL;
  brc_protocol_status st;
  brc_sample smp;
  int32_t series;
  double sigma3;
  char hash[17];

  if (argc > 1)
    CHECK(brc_scenario_load_file(argv[1], &scenario));
  else
    CHECK(brc_scenario_paper(1, &scenario));
  CHECK(brc_scenario_get_info(scenario, &info));
  CHECK(brc_scenario_get_test(scenario, 0, &series, &sigma3));
  printf("scenario %s: %d tests; running series %c at %g MPa\n", info.name, info.tests, (char)series,
         sigma3 / 1e6);

  CHECK(brc_world_create_test(scenario, 0, 1, &test));
  CHECK(brc_scenario_destroy(scenario)); /* the test world does not need it */
  for (;;) {
    int64_t steps = 0;
    CHECK(brc_world_get_protocol_status(test, &st));
    if (st.stage == BRC_STAGE_DONE) break;
    CHECK(brc_world_run_stage(test, 10000000, &steps));
    CHECK(brc_world_get_sample(test, &smp));
    printf("%-10s %7lld steps: axial strain %.4f, s1 %.4g Pa, s3 %.4g Pa, sin(phi) %.4f, Z %.3f, "
           "bonds broken %.2f %%\n",
           stage_name(st.stage), (long long)steps, smp.axial_strain, smp.s1_boundary, smp.s3_boundary,
           smp.sin_phi_boundary, smp.z, smp.bonds_broken_pct);
  }
  CHECK(brc_world_state_hash_hex(test, hash, (int32_t)sizeof hash));
  printf("state_hash=%s\n", hash);
  CHECK(brc_world_destroy(test));
  return 0;
}
