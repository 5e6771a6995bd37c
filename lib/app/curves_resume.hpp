// curves.csv of a test resumed from its checkpoint, cut back to the rows the
// uninterrupted run had written before the checkpoint's step.
#pragma once
#include <cstdint>
#include <string>

namespace breccia {

/// Rewrites `path` (atomically) with its header and the complete rows whose
/// step (first column) is below `step`; the rest is dropped, since the resumed
/// loop writes the row at `step` again. A process killed while the stream was
/// flushing can leave its last row cut anywhere, even inside the step number
/// ("12" of "12500,..."): a last row without its newline is dropped whatever
/// its step says. Throws naming the file when it is missing, has another
/// header, a complete row with another number of fields, or steps that do not
/// increase (the caller then runs the test from step 0).
/// `header`: the file's header row ("": curves.csv's, measure/sample.hpp).
void truncate_curves(const std::string& path, std::int64_t step, const std::string& header = {});

}  // namespace breccia
