// The initial blob: N spheres packed inside the sampler cylinder, as in the experiment (the paper: "a
// fixed volume of particles are randomly generated within the cylinder region ... allowed to settle").
//
// Random placement stops near a solid fraction of 0.3, so the blob is prepared with the DEM itself:
//   1. random sequential insertion into a taller cylinder (seeded);
//   2. settling under gravity onto the sampler's floor, inside the cylinder wall;
//   3. compaction by a lid lowered to the cylinder's top, if the bed stands higher;
//   4. rest under the blob's own weight in the liquid (the buoyant weight), then all motion is stopped.
// Removing the cylinder, floor and lid is the release, t = 0. The preparation uses fixed, documented
// contact parameters (not the case's friction, restitution or cohesion), so every k and every contact law
// of a study starts from the same packing; it depends only on the particles, the cylinder, the material
// stiffness, the weight it rests under and the seed, and is cached under a hash of exactly these.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "engine/particles.hpp"
#include "engine/stop_request.hpp"

namespace cohesim {

struct BlobSpec {
  int64_t count = 6000;
  double diameter = 530e-6;                                 // m
  double density = 853.0;                                   // kg/m³
  double center_x = 0.03, center_y = 0.03;                  // m
  double bottom_z = 0.185;                                  // m, the cylinder's floor
  double cylinder_diameter = 0.01, cylinder_height = 0.01;  // m
  double youngs_modulus = 1e6, poisson = 0.3;
  double settle_gravity = 9.81;  // m/s², the weight the blob rests under before the release (buoyant in a liquid)
  uint64_t seed = 1;
  int threads = 0;  // does not change the result
  // Polydispersity (effect_polydispersity.cpp): relative standard deviations of the diameter and the
  // density, each drawn uniformly and independently; 0: all alike.
  double diameter_spread = 0.0, density_spread = 0.0;
};

// The diameters and densities a spec's particles are drawn with, in creation order.
struct ParticleSizes {
  std::vector<double> radius, density;  // m, kg/m³
};
ParticleSizes draw_particle_sizes(const BlobSpec& spec);

struct PackingReport {
  double solid_fraction = 0.0;  // N V_p / (π R_c² h)
  double bed_height = 0.0;      // m, h: floor to the top of the highest particle
  double max_overlap = 0.0;     // m, after relaxation
  double mean_coordination = 0.0;
  bool from_cache = false;
  std::string cache_file;
  double wall_seconds = 0.0;
};

// Throws InputError when N spheres cannot fit the cylinder (a solid fraction above the limit below).
void check_blob_fits(int64_t count, double diameter, double cylinder_diameter, double cylinder_height);
constexpr double kMaxBlobSolidFraction = 0.625;

// What a packing depends on, as text: the key of its cache entry (runs with equal keys share a packing).
std::string packing_cache_key(const BlobSpec& spec);

// Prepares (or loads from the cache) the packed blob; a stop asked of it while packing throws Interrupted.
Particles prepare_blob(const BlobSpec& spec, PackingReport* report = nullptr, bool use_cache = true,
                       const StopToken& stop = {});

// The folder of cached packings: $COHESIM_CACHE_DIR, else $XDG_CACHE_HOME/cohesim, else ~/.cache/cohesim.
std::string cache_directory();

}  // namespace cohesim
