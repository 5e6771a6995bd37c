// Runs a libFuzzer target's LLVMFuzzerTestOneInput on files (a committed
// corpus), so the corpus is a regression test in every build, clang or not.
//   replay_corpus FILE...   (exit 0 when every input passed; a violation aborts)
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);

int main(int argc, char** argv) {
  for (int k = 1; k < argc; ++k) {
    std::ifstream f(argv[k], std::ios::binary);
    const std::vector<std::uint8_t> b((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
    LLVMFuzzerTestOneInput(b.data(), b.size());
  }
  std::printf("%d inputs replayed\n", argc - 1);
  return 0;
}
