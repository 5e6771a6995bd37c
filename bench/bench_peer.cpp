// breccia on the peer scene (bench/scenes.hpp peer_world: 1500 polygons,
// 5..8 vertices, 0.8..1.6 m, density 2500, friction 0.5, closed box, gravity),
// settled, then timed: body-steps per second on 1 and 2 threads.
//
//   bench_peer --export FILE   writes the scene for bench/peers/box2d_pile.cpp
//                              (the same polygons, box and friction) and exits;
//   bench_peer [benchmark flags] runs the benchmark.
// bench/peers/run_peers.sh builds Box2D's side and runs both in one go.
#include <benchmark/benchmark.h>

#include <cstdio>
#include <cstring>

#include "scenes.hpp"

using namespace breccia;
using namespace breccia::bench;

namespace {

int export_scene(const char* path) {
  const int n = 1500;
  const auto polys = peer_polygons(n, 1.0);
  const PeerLayout L = peer_layout(polys, 1.0);
  FILE* f = std::fopen(path, "w");
  if (!f) return 1;
  // n width height density friction; then per polygon: m cx cy x0 y0 ... (about its centroid)
  std::fprintf(f, "%d %.17g %.17g 2500 0.5\n", n, L.width, L.height);
  for (int k = 0; k < n; ++k) {
    std::fprintf(f, "%zu %.17g %.17g", polys[k].size(), L.centre[k].x, L.centre[k].y);
    for (const Vec2 v : polys[k]) std::fprintf(f, " %.17g %.17g", v.x, v.y);
    std::fprintf(f, "\n");
  }
  std::fclose(f);
  return 0;
}

const World& settled() {
  static const World w = settled_peer_world(1500);
  return w;
}

void BM_peer_pile(benchmark::State& st) {
  World w = settled();
  w.config.threads = static_cast<int>(st.range(0));
  for (auto _ : st) step_world(w);
  st.SetItemsProcessed(st.iterations());
  st.counters["threads"] = static_cast<double>(w.config.threads);
  st.counters["contacts"] = static_cast<double>(w.contacts.size() + w.wall_contacts.size());
  st.counters["body_steps_per_s"] =
      benchmark::Counter(static_cast<double>(w.bodies.size()), benchmark::Counter::kIsIterationInvariantRate);
  st.counters["dt"] = w.config.dt;
}

}  // namespace

BENCHMARK(BM_peer_pile)->Arg(1)->Arg(2)->UseRealTime()->Iterations(2000)->Repetitions(3)->ReportAggregatesOnly(true);

int main(int argc, char** argv) {
  if (argc == 3 && std::strcmp(argv[1], "--export") == 0) return export_scene(argv[2]);
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
