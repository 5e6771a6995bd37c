// Box2D 2.4.1 (Debian libbox2d-dev) on the peer scene exported by
// `bench_peer --export` (the same polygons, box and friction as breccia's):
// warm-up steps to settle, then timed steps; prints one line of key=value.
// Built and run by bench/peers/run_peers.sh, not by the default build.
#include <box2d/box2d.h>

#include <chrono>
#include <ctime>
#include <cstdio>
#include <cstdlib>
#include <vector>

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: box2d_pile SCENE [warmup=2000] [timed=2000] [dt_timed=1/60] [dt_warmup=1/60]\n");
    return 2;
  }
  const int warm = argc > 2 ? std::atoi(argv[2]) : 2000;
  const int timed = argc > 3 ? std::atoi(argv[3]) : 2000;
  const float dt = argc > 4 ? static_cast<float>(std::atof(argv[4])) : 1.0f / 60.0f;
  const float dtw = argc > 5 ? static_cast<float>(std::atof(argv[5])) : 1.0f / 60.0f;
  FILE* f = std::fopen(argv[1], "r");
  if (!f) return 1;
  int n = 0;
  double width = 0, height = 0, density = 0, friction = 0;
  if (std::fscanf(f, "%d %lf %lf %lf %lf", &n, &width, &height, &density, &friction) != 5) return 1;
  b2World world(b2Vec2(0.0f, -9.81f));
  b2BodyDef gd;
  b2Body* ground = world.CreateBody(&gd);
  const b2Vec2 c0(0.0f, 0.0f), c1(static_cast<float>(width), 0.0f), c2(static_cast<float>(width), static_cast<float>(height)),
      c3(0.0f, static_cast<float>(height));
  const b2Vec2 corners[5] = {c0, c1, c2, c3, c0};
  for (int k = 0; k < 4; ++k) {
    b2EdgeShape e;
    e.SetTwoSided(corners[k], corners[k + 1]);
    b2FixtureDef fd;
    fd.shape = &e;
    fd.friction = static_cast<float>(friction);
    ground->CreateFixture(&fd);
  }
  int vertices = 0;
  for (int k = 0; k < n; ++k) {
    int m = 0;
    double cx = 0, cy = 0;
    if (std::fscanf(f, "%d %lf %lf", &m, &cx, &cy) != 3 || m > b2_maxPolygonVertices) return 1;
    b2Vec2 v[b2_maxPolygonVertices];
    for (int q = 0; q < m; ++q) {
      double x = 0, y = 0;
      if (std::fscanf(f, "%lf %lf", &x, &y) != 2) return 1;
      v[q].Set(static_cast<float>(x), static_cast<float>(y));
    }
    vertices += m;
    b2BodyDef bd;
    bd.type = b2_dynamicBody;
    bd.position.Set(static_cast<float>(cx), static_cast<float>(cy));
    b2Body* body = world.CreateBody(&bd);
    b2PolygonShape ps;
    ps.Set(v, m);
    b2FixtureDef fd;
    fd.shape = &ps;
    fd.density = static_cast<float>(density);
    fd.friction = static_cast<float>(friction);
    fd.restitution = 0.0f;
    body->CreateFixture(&fd);
  }
  std::fclose(f);
  for (int k = 0; k < warm; ++k) world.Step(dtw, 8, 3);
  // Wall and CPU time (the machine may be shared: CPU time is the fairer one).
  auto cpu = [] {
    timespec t;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
    return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
  };
  const double cpu0 = cpu();
  const auto t0 = std::chrono::steady_clock::now();
  for (int k = 0; k < timed; ++k) world.Step(dt, 8, 3);
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const double cs = cpu() - cpu0;
  int touching = 0;
  for (b2Contact* c = world.GetContactList(); c; c = c->GetNext()) touching += c->IsTouching();
  std::printf("engine=box2d version=%d.%d.%d bodies=%d vertices=%d dt=%g steps_per_s=%.2f body_steps_per_s=%.4g "
              "cpu_steps_per_s=%.2f cpu_body_steps_per_s=%.4g touching=%d\n",
              b2_version.major, b2_version.minor, b2_version.revision, n, vertices, static_cast<double>(dt), timed / s,
              n * timed / s, timed / cs, n * timed / cs, touching);
  return 0;
}
