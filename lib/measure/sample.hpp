// One row of a test's curves: every measure of docs/model.md section 6 at one
// instant, from the state and the boundary geometry the protocol supplies.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "measure/fabric.hpp"
#include "measure/fragments.hpp"
#include "measure/stress.hpp"
#include "step/world.hpp"

namespace breccia {

/// What only the protocol knows: the sample's extent and boundary stresses.
struct SampleGeometry {
  double area = 0.0;               ///< m^2 (per unit thickness), for strains
  /// The area the internal stress is averaged over, m^2 (0: `area`): the
  /// region whose boundary the applied forces act on.
  double stress_area = 0.0;
  double width = 0.0, height = 0.0;  ///< m
  double axial_strain = 0.0;       ///< compression +
  double volumetric_strain = 0.0;  ///< compression +, dilation -
  double sxx_boundary = 0.0, syy_boundary = 0.0;  ///< Pa, compression +
  int stage = 0;
};

struct Sample {
  std::int64_t step = 0;
  double time = 0.0;
  SampleGeometry geom;
  double s1_boundary = 0.0, s3_boundary = 0.0, sin_phi_boundary = 0.0;
  Tensor2 stress;                  ///< from contacts, bonds and walls, Pa
  double s1 = 0.0, s3 = 0.0, sin_phi = 0.0, stress_angle = 0.0;
  double z = 0.0, z_no_rattlers = 0.0;
  int contacts = 0, rattlers = 0, fragments = 0;
  Anisotropy aniso{};
  double eq7 = 0.0;
  double bonds_broken_pct = 0.0, particles_broken_pct = 0.0;
  int breaks_tension = 0, breaks_compression = 0, breaks_shear = 0;
  double kinetic_energy = 0.0;     ///< J per m
  double max_overlap_rel = 0.0, mean_overlap_rel = 0.0;
  double unbalanced = 0.0;         ///< unbalanced_ratio (measure/balance.hpp) now
};

/// Fragments under the intact bonds.
Fragments world_fragments(const World& w);

/// Normals and forces of the force-carrying contacts between different
/// fragments (the contacts a fabric measure should see).
std::vector<ContactSample> fragment_contact_samples(const World& w, const Fragments& fr);

/// Average stress over `area` from contacts, bonds and walls (docs/model.md
/// section 6), Pa, compression +.
Tensor2 internal_stress(const World& w, double area);

Sample measure_sample(const World& w, const SampleGeometry& g);

/// curves.csv: header with units, and one row per sample.
std::string sample_csv_header();
std::string sample_csv_row(const Sample& s);

}  // namespace breccia
