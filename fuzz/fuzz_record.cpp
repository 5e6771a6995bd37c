// Fuzz target: the run-record reader (format/record.hpp) and the chunk decoders.
// Any input must give a FileError or a list of chunks whose payloads decode or
// throw FileError; never a crash or UB.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "format/calls.hpp"
#include "format/record.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace breccia;
  try {
    const RecordReader r(std::vector<std::uint8_t>(data, data + size), "fuzz");
    for (const ChunkRef& c : r.chunks()) {
      try {
        switch (c.type) {
          case ChunkType::call: {
            const CallChunk call = r.call(c);
            if (call.name == kCallSetWall) (void)decode_set_wall_args(call.args);
            if (call.name == kCallStep) (void)decode_step_args(call.args);
            break;
          }
          case ChunkType::hash: (void)r.hash(c); break;
          case ChunkType::checkpoint: (void)r.checkpoint(c); break;
          case ChunkType::end: break;
        }
      } catch (const FileError&) {
      }
    }
  } catch (const FileError&) {
  }
  return 0;
}
