// What a biaxial test is: every parameter of generation, material, breakage,
// boundary and stages (docs/model.md section 5). Defaults are the paper's
// series A; series_b() switches on breakage with the paper's series B values.
#pragma once
#include <cstdint>
#include <string>

#include "state/bonds.hpp"
#include "state/material.hpp"
#include "step/config.hpp"
#include "step/weibull_strength.hpp"

namespace breccia {

enum class BoundaryKind : std::uint8_t { flexible = 0, walls = 1 };
enum class SplitMethod : std::uint8_t { voronoi = 0, chords = 1 };
enum class Region : std::uint8_t { circle = 0, box = 1 };

struct GenerationSpec {
  int count = 500;              ///< base particles
  int min_vertices = 5, max_vertices = 8;
  double d_min = 0.20, d_max = 0.40;  ///< equivalent diameter range, m (docs/model.md)
  bool log_uniform = false;
  Region region = Region::circle;
  std::uint64_t seed = 1;
};

struct BreakageSpec {
  bool enabled = false;
  SplitMethod method = SplitMethod::voronoi;
  int k_min = 2, k_max = 4;     ///< sub-particles per base particle, uniform (mean 3)
  double lambda = 2.0;          ///< bond stiffness Kn Lb = lambda kn (docs/model.md section 3)
  /// Bond width / shared edge (PFC's radius multiplier): stiffness x width,
  /// stresses over width Lb (step/build.hpp). 1: the paper's whole edge.
  double width = 1.0;
  double min_edge_fraction = 0.05;
  BondStrength strength;        ///< Table 2 of the paper, divided by strength_scale
  /// Calibration (docs/model.md section 8): Table 2's sigma_t, sigma_c and c
  /// were divided by this (mu_b unchanged); reported, already applied.
  double strength_scale = 1.0;
  /// The control series B-inf: bonded grains whose bonds never break.
  bool unbreakable = false;
  /// Strengths with scatter and a size effect (step/weibull_strength.hpp): off
  /// unless weibull.modulus > 0; applied by build_assembly, drawn from the
  /// stream weibull_stream(generation.seed).
  WeibullStrength weibull;
};

struct BoundarySpec {
  BoundaryKind kind = BoundaryKind::walls;
  double wall_friction = 0.0;   ///< rigid-wall friction (walls only)
  double servo_alpha = 0.05;    ///< fraction of the stress error closed per step
  /// Integral action of the wall servo, 1/s (0: proportional only, the
  /// literal campaign). With it a wall that must keep moving (a dilating
  /// sample) holds its stress without a steady error.
  double servo_integral = 0.0;
  double max_wall_speed = 2.0;  ///< m/s
  int perimeter_sectors = 0;    ///< flexible: angular sectors (0: from the particle count)
  int redetect_every = 0;       ///< flexible: steps between perimeter detections (0: 50 in compaction, 200 in shear)
};

struct CompactionSpec {
  double sigma3 = 1.0e6;        ///< confining pressure, Pa
  double tolerance = 0.01;      ///< relative stress error to accept
  double balance = 0.01;        ///< mean unbalanced force / mean contact force to accept
  std::int64_t min_steps = 2000;
  std::int64_t max_steps = 200000;
  /// Inter-particle friction while compacting (< 0: the material's mu). A low
  /// value gives a dense sample; mu is restored when shearing starts.
  double friction = -1.0;
};

struct ShearSpec {
  double strain_rate = 0.005;   ///< axial strain rate, 1/s (compression +)
  double final_strain = 0.20;   ///< axial strain at the end
};

struct BiaxialSpec {
  std::string name = "test";
  Material material;            ///< kn = ks = 2e7 N/m, mu = 0.5, rho = 2500 (kn, ks x stiffness_scale)
  /// Calibration (docs/model.md section 8): the contact stiffness scale s_k,
  /// already applied: kn, ks x s_k, dt / sqrt(s_k), damping x sqrt(s_k).
  double stiffness_scale = 1.0;
  StepConfig step;              ///< dt and damping; series A by default
  GenerationSpec generation;
  BreakageSpec breakage;
  BoundarySpec boundary;
  CompactionSpec compaction;
  ShearSpec shear;
  std::int64_t output_every = 0;  ///< steps between samples (0: every 0.1 % strain)
  /// > 0: dt is this fraction of the critical step of the built assembly
  /// (check_time_step: the smallest cell against its stiffest bonds), set
  /// by build_assembly in place of step.dt (docs/model.md section 4).
  double dt_critical_fraction = 0.0;

  BiaxialSpec();
};

/// The paper's series: 'A' (no breakage, Table 1) or 'B' (breakage, Table 2).
BiaxialSpec paper_spec(char series, double sigma3_pa);

/// Applies the contact stiffness scale s_k to a spec holding the paper's
/// (unscaled) values: kn, ks x s_k; dt / sqrt(s_k); damping x sqrt(s_k), so
/// that c dt, the damping per step, stays what the paper used.
/// With `bonds` false the bond stiffness keeps the tabled kn (lambda / s_k):
/// the scale then stiffens the contacts only, not the grains.
void apply_stiffness_scale(BiaxialSpec& s, double s_k, bool bonds = true);
/// Divides the bond strengths sigma_t, sigma_c and c by alpha (mu_b kept).
void apply_strength_scale(BiaxialSpec& s, double alpha);
/// Makes bonds that never break (the control series B-inf); their strengths
/// have no scatter (the strength law is switched off).
void make_unbreakable(BiaxialSpec& s);

/// Series codes: 'A', 'B', and 'I' for B-inf (bonds that never break).
const char* series_name(char code);
/// The code of "A", "B" or "B-inf"; 0 when none.
char series_code(const std::string& name);

}  // namespace breccia
