// The overlap depth a body contact reports, whatever the contact law. The
// narrow phase stores the chord length L in Contacts::depth under the
// energy-conserving law (its normal force is kn L, docs/model.md section 2);
// reported depths (get_contacts, contacts.csv, VTK, the overlap statistics)
// are area / max(L, l_min) there, as the area-depth law computes its depth.
#pragma once
#include <algorithm>
#include <cstddef>

#include "collide/contact_geometry.hpp"
#include "state/bodies.hpp"
#include "state/contacts.hpp"
#include "step/config.hpp"

namespace breccia {

inline double contact_depth(const Contacts& c, const Bodies& b, ContactLaw law, std::size_t k) {
  if (law != ContactLaw::energy_conserving) return c.depth[k];
  const double lmin = kChordMinFraction * std::min(b.radius[c.i[k]], b.radius[c.j[k]]);
  const double L = c.depth[k];
  return c.area[k] / (L > lmin ? L : lmin);
}

}  // namespace breccia
