// ParaView files: particle snapshots as VTK XML unstructured grids (.vtu, one vertex cell per particle,
// raw appended binary data, points in particle-id order; positions and radii in Float64, the other arrays
// in Float32) and the .pvd collection that lists them in time.
#pragma once

#include <array>
#include <string>
#include <utility>
#include <vector>

#include "engine/dem_solver.hpp"

namespace cohesim {

// Writes the solver's particles with id, radius, diameter, density, velocity, angular velocity, force,
// fluid force, contact count and summed cohesive force (N) per particle. Atomic.
void write_particles_vtu(const std::string& path, const DemSolver& dem);

// A box of cells as VTK XML image data (.vti): `cells` along x, y, z (a 1 gives a plane), with cell arrays
// of 1 or 3 components (Float32), flattened x fastest. Atomic.
struct CellArray {
  std::string name;
  int components;
  std::vector<float> values;
};
void write_cell_image(const std::string& path, const Vec3& origin, const Vec3& spacing, const std::array<int, 3>& cells,
                      const std::vector<CellArray>& arrays, double time);

// A .pvd collection: (time, file relative to the .pvd) entries. Atomic.
void write_pvd(const std::string& path, const std::vector<std::pair<double, std::string>>& entries);

// Reads a .pvd collection back: (time, file relative to the .pvd), in file order. Throws InputError naming
// the file when it is missing or not a collection.
std::vector<std::pair<double, std::string>> read_pvd(const std::string& path);
// The index of the entry nearest in time to t (the first of equals); the list must not be empty.
size_t nearest_entry(const std::vector<std::pair<double, std::string>>& entries, double t);

// Reads back a .vtu written by write_particles_vtu: every numeric point-data array by name (as doubles),
// and the points. Positions and radii are exact (Float64); velocities and forces are Float32.
struct VtuData {
  std::vector<Vec3> points;
  std::vector<std::pair<std::string, std::vector<double>>> arrays;  // flattened components
  const std::vector<double>* find(const std::string& name) const;
};
VtuData read_particles_vtu(const std::string& path);

// Reads back a .vti written by write_cell_image: origin, spacing, cells per axis (0 for a plane's flat
// axis) and the cell arrays (flattened x fastest, components interleaved).
struct CellImage {
  Vec3 origin, spacing;
  std::array<int, 3> cells{};
  VtuData data;
};
CellImage read_cell_image(const std::string& path);

}  // namespace cohesim
