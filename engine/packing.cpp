#include "engine/packing.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <numbers>
#include <random>
#include <sstream>

#include "engine/checked_file.hpp"
#include "engine/dem_solver.hpp"
#include "engine/errors.hpp"
#include "engine/file_util.hpp"
#include "engine/material.hpp"
#include "engine/particle_csv.hpp"
#include "engine/stop_request.hpp"
#include "engine/text_hash.hpp"
#include "engine/version.hpp"

namespace cohesim {
namespace {

constexpr const char* kPackingVersion = "packing-v1";

// Preparation constants. They shape the packing, not the run: a nearly frictionless, strongly damped
// pour settles to a solid fraction of about 0.58 in the paper's cylinder (μ = 0.3 stops at 0.55, μ = 0 needs
// a second of settling and ends at 0.60), and the lid then brings it to the cylinder's height with overlaps
// below 1% of a diameter.
constexpr double kInsertionFraction = 0.30;  // solid fraction of the random insertion
constexpr double kPrepFriction = 0.05;
constexpr double kPrepRestitution = 0.3;
constexpr double kPrepGravity = 9.81;         // m/s²
constexpr double kPrepRelaxationTime = 0.01;  // s, m/c of the damping drag
constexpr double kLidSpeed = 0.05;            // m/s
constexpr double kRayleighFraction = 0.15;    // time step of the preparation, of the Rayleigh time
// Steps of the preparation's second of settling, at most: 1e8 steps of a blob of thousands take about a day
// (the paper's particles need 1.6e5).
constexpr double kMaxPackingSteps = 1e8;

double uniform01(std::mt19937_64& rng) { return double(rng() >> 11) * 0x1.0p-53; }

// The smallest radius a spec can draw and the largest density it may have with it (the time-step limit).
std::pair<double, double> smallest_particle(const BlobSpec& s) {
  return {0.5 * s.diameter * (1.0 - std::sqrt(3.0) * s.diameter_spread),
          s.density * (1.0 + std::sqrt(3.0) * s.density_spread)};
}

// Random sequential insertion of non-overlapping spheres of the given radii in a cylinder of the given height.
std::vector<Vec3> insert_random(const BlobSpec& s, const std::vector<double>& radius, double height,
                                std::mt19937_64& rng) {
  const double r_max = *std::max_element(radius.begin(), radius.end());
  // Cells of at least a diameter, widened so that there are never many more cells than particles (tiny
  // particles in a wide cylinder); which places are free does not depend on the cell size.
  double cell = 2.0 * r_max;
  auto cells = [&](double h) {
    const double nxy = std::ceil(s.cylinder_diameter / h) + 1;
    return nxy * nxy * (std::ceil(height / h) + 1);
  };
  while (cells(cell) > 4.0 * double(s.count) + 64.0) cell *= 1.25;
  const int64_t nxy = int64_t(std::ceil(s.cylinder_diameter / cell)) + 1;
  const int64_t nz = int64_t(std::ceil(height / cell)) + 1;
  std::vector<std::vector<uint32_t>> grid(size_t(nxy * nxy * nz));
  const double x0 = s.center_x - 0.5 * s.cylinder_diameter, y0 = s.center_y - 0.5 * s.cylinder_diameter;
  auto index = [&](double v, double o, int64_t n) { return std::clamp<int64_t>(int64_t((v - o) / cell), 0, n - 1); };
  std::vector<Vec3> placed;
  placed.reserve(size_t(s.count));
  int64_t failures = 0;
  while (int64_t(placed.size()) < s.count) {
    if (++failures > 200000) throw SimulationError("blob preparation: random insertion is stuck");
    const double r = radius[placed.size()], rc = 0.5 * s.cylinder_diameter - r;
    const double rho = rc * std::sqrt(uniform01(rng)), phi = 2.0 * std::numbers::pi * uniform01(rng);
    const Vec3 x{s.center_x + rho * std::cos(phi), s.center_y + rho * std::sin(phi),
                 s.bottom_z + r + (height - 2.0 * r) * uniform01(rng)};
    const int64_t ix = index(x.x, x0, nxy), iy = index(x.y, y0, nxy), iz = index(x.z, s.bottom_z, nz);
    bool free = true;
    for (int64_t z = std::max<int64_t>(iz - 1, 0); free && z <= std::min(iz + 1, nz - 1); ++z)
      for (int64_t y = std::max<int64_t>(iy - 1, 0); free && y <= std::min(iy + 1, nxy - 1); ++y)
        for (int64_t xx = std::max<int64_t>(ix - 1, 0); free && xx <= std::min(ix + 1, nxy - 1); ++xx)
          for (uint32_t k : grid[size_t((z * nxy + y) * nxy + xx)]) {
            const Vec3 d = placed[k] - x;
            const double contact = r + radius[k];
            if (dot(d, d) < contact * contact) {
              free = false;
              break;
            }
          }
    if (!free) continue;
    grid[size_t((iz * nxy + iy) * nxy + ix)].push_back(uint32_t(placed.size()));
    placed.push_back(x);
    failures = 0;
  }
  return placed;
}

double max_speed(const Particles& p) {
  double v2 = 0.0;
  for (const Vec3& v : p.velocity) v2 = std::max(v2, dot(v, v));
  return std::sqrt(v2);
}

double bed_top(const Particles& p) {
  double top = -1e300;
  for (size_t i = 0; i < p.size(); ++i) top = std::max(top, p.position[i].z + p.radius[i]);
  return top;
}

DemSettings prep_settings(const BlobSpec& s, std::vector<Wall> walls) {
  DemSettings set;
  set.contact = ContactLaw::from_material(s.youngs_modulus, s.poisson, kPrepRestitution, kPrepFriction, 0.0,
                                          CohesionModel::none, 0.0, false);
  set.walls = std::move(walls);
  const auto [r_min, rho_min] = smallest_particle(s);
  set.dt = kRayleighFraction * rayleigh_time(r_min, rho_min, s.youngs_modulus, s.poisson);
  set.neighbor_skin = 0.2 * s.diameter;
  set.threads = s.threads;
  return set;
}

std::vector<std::unique_ptr<ForceModel>> prep_forces(double mass, double gravity) {
  std::vector<std::unique_ptr<ForceModel>> f;
  if (gravity > 0.0) f.push_back(make_gravity({0.0, 0.0, -gravity}));
  f.push_back(make_linear_drag(mass / kPrepRelaxationTime));
  return f;
}

PackingReport measure(const BlobSpec& s, const Particles& p) {
  PackingReport rep;
  const double rc = 0.5 * s.cylinder_diameter;
  rep.bed_height = bed_top(p) - s.bottom_z;
  double solid = 0.0;
  for (double r : p.radius) solid += 4.0 / 3.0 * std::numbers::pi * r * r * r;
  rep.solid_fraction = solid / (std::numbers::pi * rc * rc * rep.bed_height);
  DemSettings set = prep_settings(s, {});
  DemSolver probe(set, p, {});
  probe.advance(0);
  const ContactStats st = probe.contact_stats();
  rep.max_overlap = st.max_overlap;
  rep.mean_coordination = st.coordination;
  return rep;
}

Particles pack(const BlobSpec& s, const StopToken& stop) {
  std::mt19937_64 rng(s.seed);
  const double rc = 0.5 * s.cylinder_diameter;
  const ParticleSizes sizes = draw_particle_sizes(s);
  const double r0 = 0.5 * s.diameter;
  double solid = double(s.count) * 4.0 / 3.0 * std::numbers::pi * r0 * r0 * r0;
  if (s.diameter_spread > 0.0) {
    solid = 0.0;
    for (double r : sizes.radius) solid += 4.0 / 3.0 * std::numbers::pi * r * r * r;
  }
  const double insert_height = solid / (kInsertionFraction * std::numbers::pi * rc * rc) + 2.0 * s.diameter;
  Particles p;
  const std::vector<Vec3> placed = insert_random(s, sizes.radius, insert_height, rng);
  for (size_t i = 0; i < placed.size(); ++i) p.add(placed[i], sizes.radius[i], sizes.density[i]);
  const double mass = p.mass[0];

  const Wall cylinder{"sampler_wall", CylinderWall{s.center_x, s.center_y, rc}};
  const Wall floor{"sampler_floor", PlaneWall{{0, 0, s.bottom_z}, {0, 0, 1}}};
  auto lid = [&](double z) { return Wall{"sampler_lid", PlaneWall{{0, 0, z}, {0, 0, -1}}}; };

  // 2. Settle under gravity.
  DemSolver dem(prep_settings(s, {cylinder, floor}), std::move(p), prep_forces(mass, kPrepGravity));
  const double dt = dem.dt();
  if (!(1.0 / dt <= kMaxPackingSteps)) {
    char msg[300];
    std::snprintf(
        msg, sizeof msg,
        "blob preparation: its time step of %.3g s (15%% of the Rayleigh time) needs up to %.3g steps to "
        "settle the blob, more than %.3g: particles.diameter is too small or contact.youngs_modulus too large",
        dt, std::ceil(1.0 / dt), kMaxPackingSteps);
    throw InputError(msg);
  }
  const auto chunk = int64_t(std::ceil(0.002 / dt));
  const auto max_steps = int64_t(std::ceil(1.0 / dt));
  // A stop asked for while packing ends it: the packing is neither used nor cached.
  auto stop_if_asked = [&stop] {
    if (stop.requested()) throw Interrupted("interrupted while packing the blob: nothing was written");
  };
  for (int64_t done = 0; done < max_steps; done += chunk) {
    dem.advance(chunk);
    stop_if_asked();
    if (done * dt > 0.02 && max_speed(dem.particles()) < 2e-3) break;
  }

  auto dbg = [&](const char* what) {
    if (!std::getenv("COHESIM_DEBUG_PACKING")) return;
    const ContactStats st = dem.contact_stats();
    std::fprintf(stderr, "[packing] %s: step %lld top %.5g vmax %.3g coord %.2f maxov %.3g meanov %.3g\n", what,
                 (long long)dem.step(), bed_top(dem.particles()) - s.bottom_z, max_speed(dem.particles()),
                 st.coordination, st.max_overlap, st.mean_overlap);
  };
  dbg("settled");
  // 3. Lower a lid to the cylinder's top.
  const double z_top = s.bottom_z + s.cylinder_height;
  double lid_z = std::max(bed_top(dem.particles()), z_top);
  const auto lid_steps = int64_t(std::ceil(0.0005 / dt));
  while (lid_z > z_top) {
    lid_z = std::max(z_top, lid_z - kLidSpeed * double(lid_steps) * dt);
    dem.set_walls({cylinder, floor, lid(lid_z)});
    dem.advance(lid_steps);
    stop_if_asked();
  }
  dem.set_walls({cylinder, floor, lid(z_top)});
  dem.advance(int64_t(std::ceil(0.01 / dt)));

  dbg("compressed");
  // 4. Rest under the blob's own (buoyant) weight, the lid still on, then stop.
  dem.set_force_models(prep_forces(mass, s.settle_gravity));
  for (int64_t done = 0; done < max_steps; done += chunk) {
    dem.advance(chunk);
    stop_if_asked();
    if (done * dt > 0.01 && max_speed(dem.particles()) < 1e-4) break;
  }

  dbg("relaxed");
  const Particles& q = dem.particles();
  std::vector<size_t> by_id(q.size());
  for (size_t i = 0; i < q.size(); ++i) by_id[q.id[i]] = i;
  Particles out;
  for (size_t i : by_id) out.add(q.position[i], q.radius[i], q.density[i]);
  return out;
}

}  // namespace

ParticleSizes draw_particle_sizes(const BlobSpec& s) {
  ParticleSizes out;
  out.radius.assign(size_t(s.count), 0.5 * s.diameter);
  out.density.assign(size_t(s.count), s.density);
  if (s.diameter_spread <= 0.0 && s.density_spread <= 0.0) return out;
  // Uniform on [1 − √3 s, 1 + √3 s] times the nominal value: mean 1, standard deviation s. Independent of
  // the insertion's random stream, so a spread changes the sizes only.
  std::mt19937_64 rng(s.seed ^ 0x9e3779b97f4a7c15ull);
  const double a = std::sqrt(3.0);
  for (size_t i = 0; i < size_t(s.count); ++i) {
    out.radius[i] *= 1.0 + a * s.diameter_spread * (2.0 * uniform01(rng) - 1.0);
    out.density[i] *= 1.0 + a * s.density_spread * (2.0 * uniform01(rng) - 1.0);
  }
  return out;
}

std::string packing_cache_key(const BlobSpec& s) {
  std::ostringstream k;
  k.precision(17);
  k << kPackingVersion << " count=" << s.count << " diameter=" << s.diameter << " density=" << s.density
    << " center=" << s.center_x << "," << s.center_y << " bottom=" << s.bottom_z << " cylinder=" << s.cylinder_diameter
    << "x" << s.cylinder_height << " gravity=" << s.settle_gravity << " youngs=" << s.youngs_modulus
    << " poisson=" << s.poisson << " seed=" << s.seed;
  if (s.diameter_spread > 0.0 || s.density_spread > 0.0)
    k << " spread=" << s.diameter_spread << "," << s.density_spread;  // monodisperse keys stay as they were
  k << build_key_suffix();
  return k.str();
}

void check_blob_fits(int64_t count, double diameter, double cylinder_diameter, double cylinder_height) {
  const double vp = std::numbers::pi / 6.0 * diameter * diameter * diameter;
  const double vc = std::numbers::pi / 4.0 * cylinder_diameter * cylinder_diameter * cylinder_height;
  const double phi = double(count) * vp / vc;
  if (phi > kMaxBlobSolidFraction) {
    char msg[400];
    std::snprintf(msg, sizeof msg,
                  "key 'particles.count' = %lld: %lld spheres of %.4g m would fill %.1f%% of the %.4g x %.4g m "
                  "blob cylinder, more than fit (at most %.1f%%, i.e. %lld particles)",
                  (long long)count, (long long)count, diameter, 100.0 * phi, cylinder_diameter, cylinder_height,
                  100.0 * kMaxBlobSolidFraction, (long long)std::floor(kMaxBlobSolidFraction * vc / vp));
    throw InputError(msg);
  }
}

std::string cache_directory() {
  if (const char* d = std::getenv("COHESIM_CACHE_DIR"); d && *d) return d;
  if (const char* d = std::getenv("XDG_CACHE_HOME"); d && *d) return std::string(d) + "/cohesim";
  if (const char* d = std::getenv("HOME"); d && *d) return std::string(d) + "/.cache/cohesim";
  return ".cohesim-cache";
}

Particles prepare_blob(const BlobSpec& s, PackingReport* report, bool use_cache, const StopToken& stop) {
  check_blob_fits(s.count, s.diameter, s.cylinder_diameter, s.cylinder_height);
  const auto start = std::chrono::steady_clock::now();
  const std::string key = packing_cache_key(s);
  const std::string file = cache_directory() + "/packings/" + text_hash(key) + ".csv";
  auto fits_report = [&](const PackingReport& rep) {
    return rep.max_overlap <= 0.02 * s.diameter && rep.bed_height <= s.cylinder_height + 0.02 * s.diameter;
  };
  auto fits = [&](const PackingReport& rep) {
    if (fits_report(rep)) return;
    char msg[400];
    if (rep.max_overlap > 0.02 * s.diameter) {  // the weight of the bed presses the particles into each other
      std::snprintf(msg, sizeof msg,
                    "blob preparation: the largest overlap of the packed bed, %.3g m, exceeds 2%% of a diameter "
                    "(%.3g m): the contacts (contact.youngs_modulus = %.4g Pa) are too soft for the %.4g m/s^2 the "
                    "blob settles under (gravity, less buoyancy with the liquid on)",
                    rep.max_overlap, 0.02 * s.diameter, s.youngs_modulus, s.settle_gravity);
      throw InputError(msg);
    }
    if (rep.bed_height > s.cylinder_height + 0.02 * s.diameter) {
      std::snprintf(msg, sizeof msg,
                    "blob preparation: %lld particles do not fit the cylinder: the packed bed is %.4g m high, the "
                    "cylinder %.4g m (particles.blob_height); lower particles.count",
                    (long long)s.count, rep.bed_height, s.cylinder_height);
      throw InputError(msg);
    }
  };
  // A cache entry is used only when its check line matches its content and it holds what its key promises;
  // anything else is packed again, with one line on stderr.
  Particles p;
  bool hit = false;
  if (use_cache && std::filesystem::is_regular_file(file)) {
    std::string why;
    try {
      const CheckedText text = check_text(read_file(file));
      if (text.status != TextCheck::ok) {
        why = text.detail;
      } else {
        p = parse_particle_csv(text.body, file, s.density);
        if (int64_t(p.size()) != s.count)
          why = std::to_string(p.size()) + " particles, not " + std::to_string(s.count);
        else if (!fits_report(measure(s, p)))
          why = "its particles do not fit the cylinder";
        else
          hit = true;
      }
    } catch (const InputError& e) {
      why = e.what();
    }
    if (!hit) std::fprintf(stderr, "cache: %s: %s; packing the blob again\n", file.c_str(), why.c_str());
  }
  if (!hit) {
    p = pack(s, stop);
    fits(measure(s, p));
    if (use_cache) {
      std::error_code ec;
      std::filesystem::create_directories(std::filesystem::path(file).parent_path(), ec);
      const std::string text = particle_csv_text(p, key);
      write_file_atomically(file, with_check_line(text));
      p = parse_particle_csv(text, file, s.density);  // a cache hit and a miss start from the same numbers
    }
  }
  PackingReport rep = measure(s, p);
  fits(rep);
  rep.from_cache = hit;
  rep.cache_file = use_cache ? file : "";
  rep.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (report) *report = rep;
  return p;
}

}  // namespace cohesim
