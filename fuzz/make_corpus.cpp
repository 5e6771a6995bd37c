// Writes the seed corpus of the fuzz targets: small valid checkpoints and run
// records (fuzz/corpus/checkpoint, fuzz/corpus/record). Usage: breccia_make_corpus DIR
#include <cstdio>
#include <filesystem>
#include <string>

#include "format/calls.hpp"
#include "format/checkpoint.hpp"
#include "format/record.hpp"
#include "sample_world.hpp"

using namespace breccia;

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s DIR\n", argv[0]);
    return 2;
  }
  const std::string dir = argv[1];
  std::filesystem::create_directories(dir + "/checkpoint");
  std::filesystem::create_directories(dir + "/record");
  // Checkpoints: empty world; two polygons at rest; a pair with a broken bond
  // and contacts (after impact); with a protocol blob.
  save_checkpoint(dir + "/checkpoint/empty.brc", World{});
  World a = make_sample_world({.polygons = 2, .bonded_pair = false, .strong_pair = false});
  save_checkpoint(dir + "/checkpoint/two_polygons.brc", a);
  World b = make_sample_world({.polygons = 1});
  step_world(b, 1700);
  save_checkpoint(dir + "/checkpoint/broken_bond.brc", b, "BIAX\x01seed");
  // Records: a short one with every chunk type; one cut inside a chunk.
  {
    World w = make_sample_world({.polygons = 1, .strong_pair = false});
    RecordWriter rec(dir + "/record/short.brr", w, 4, 8);
    for (int s = 0; s < 10; ++s) {
      if (s == 5) {
        const SetWallArgs sw{1, WallMode::stress, 1.0e3};
        set_wall(w, sw);
        rec.record_call(kCallSetWall, encode_set_wall_args(sw));
      }
      step_world(w);
      rec.after_step(w);
    }
    rec.record_call(kCallStep, encode_step_args(0));
    rec.close(w);
  }
  {
    World w;
    RecordWriter rec(dir + "/record/empty_world.brr", w, 1, 0);
    rec.record_call("custom.call", "args");
    rec.close(w);
  }
  auto bytes = read_file(dir + "/record/short.brr", std::uint64_t{1} << 30);
  bytes.resize(bytes.size() - 20);
  write_file_atomic(dir + "/record/truncated.brr", bytes);
  for (const auto& e : std::filesystem::recursive_directory_iterator(dir))
    if (e.is_regular_file()) std::printf("%s: %ju bytes\n", e.path().c_str(), static_cast<std::uintmax_t>(e.file_size()));
  return 0;
}
