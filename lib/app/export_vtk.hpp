// VTK export for ParaView (docs/vtk.md): one state as three .vtp PolyData
// files (the polygons, the contacts, the bonds) and a .pvd collection that
// makes a time series of several states.
//
// Written as plain VTK XML (ASCII), not through libvtk: the format is simple,
// stable and read by every VTK since 5, and linking VTK would add a large
// dependency to the library for three small writers.
#pragma once
#include <string>
#include <vector>

#include "measure/stress.hpp"
#include "step/world.hpp"

namespace breccia {

/// Average stress inside each body from the forces on it (contacts, intact
/// bonds, walls): sigma_ij = -(1/A_b) sum_c f_i (p_c - x_b)_j, f the force ON
/// the body at point p_c, compression positive (as measure/stress.hpp), Pa.
/// The symmetric part is returned. Loads the boundary controller applies at the
/// centroid (bodies.ex, ey) have no lever arm and do not enter.
std::vector<Tensor2> body_stresses(const World& w);

/// What one export wrote.
struct VtkFiles {
  std::string bodies, contacts, bonds;  ///< paths of the .vtp files
  std::string walls, centroids;
  std::size_t n_bodies = 0, n_points = 0, n_contacts = 0, n_bonds = 0;  ///< contacts include wall contacts
  std::int64_t step = 0;
  double time = 0.0;  ///< s
};

/// The three documents as strings (for tests and for export_vtk).
std::string vtp_bodies(const World& w);
std::string vtp_contacts(const World& w);
std::string vtp_bonds(const World& w);
/// The walls as segments across the assembly (cell data: id, normal, offset,
/// velocity, forces N, stress Pa, contacts).
std::string vtp_walls(const World& w);
/// One vertex per body at its centroid, its data as point data (for glyphs).
std::string vtp_centroids(const World& w);

/// Writes DIR/STEM_bodies.vtp, _contacts.vtp, _bonds.vtp, _walls.vtp and _centroids.vtp
/// (creating DIR). Throws FileError.
VtkFiles export_vtk(const World& w, const std::string& dir, const std::string& stem);

/// One entry of a .pvd collection: a file (relative to the .pvd), its time and
/// its part (0 bodies, 1 contacts, 2 bonds, 3 walls, 4 centroids: ParaView
/// shows parts as blocks).
struct PvdEntry {
  double time = 0.0;  ///< s
  int part = 0;
  std::string file;
};

/// Writes a .pvd collection. Throws FileError.
void write_pvd(const std::string& path, const std::vector<PvdEntry>& entries);

/// The whole `breccia export FILE --vtk DIR` job. Each file is a checkpoint
/// (one state) or a run record (every checkpoint in it: a time series). Each
/// state goes to DIR/<stem>_{bodies,contacts,bonds}.vtp, stem = the file name
/// without its extension, "_<step>" added for a record's states, the parent
/// folder's name in front when two inputs share a name (every test of a
/// campaign writes final.brc); DIR/series.pvd lists them all in time order,
/// one block per part. Returns what was written, in time order. Throws
/// FileError.
std::vector<VtkFiles> export_vtk_series(const std::vector<std::string>& files, const std::string& dir);

}  // namespace breccia
