// What differs between two crushes' protocol blobs (format/crush_blob.hpp),
// field by field: what `breccia diff` says when two crush checkpoints have
// different futures.
#pragma once
#include <string>
#include <string_view>

namespace breccia {

/// "" when the two blobs' canonical forms (without the name, threads and
/// SIMD level) are equal; else "first differing field F (a -> b)", then
/// "; also" up to three more, in the blob's order: the state first (steps,
/// peak, first break, end), then the grain (diameter, indices), the [crush]
/// settings and the series the grain is made of. A blob that does not
/// decode is named as such.
std::string crush_difference(std::string_view a, std::string_view b);

}  // namespace breccia
