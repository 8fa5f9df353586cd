// The case: every input of a run as plain data, read from TOML.
//
// Every key has a default, and the defaults are the paper's 85 °C case (Table 1 of the seed paper), so a
// case file sets only what differs. The key table in case.cpp is the single source of truth: it parses
// files and `--set` overrides, rejects unknown keys by name, echoes the resolved case and documents each
// key (`cohesim keys`). Units are SI throughout.
#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "engine/effect.hpp"

namespace cohesim {

struct Case {
  std::string name = "case";  // used for the default run directory name

  struct Particles {
    std::string init = "cylinder";  // "cylinder" (pack N spheres in the blob cylinder) or a CSV path
    int64_t count = 6000;           // paper: "about 6,000"
    double diameter = 530e-6;       // m, Table 1 (85 °C)
    double density = 853.0;         // kg/m³, Table 1 (85 °C)
    double blob_diameter = 0.01;    // m, the sampler cylinder (paper: D = H = 0.01 m)
    double blob_height = 0.01;      // m
    double blob_top_depth = 0.005;  // m below the liquid surface; an assumption (paper: "submerged")
  } particles;

  struct Contact {
    double youngs_modulus = 1.0e6;  // Pa
    double poisson = 0.3;
    double restitution = 0.5;
    double friction = 0.3;          // Coulomb coefficient
    double rolling_friction = 0.0;  // EPSD2 coefficient; 0 switches rolling resistance off
  } contact;

  struct Cohesion {
    std::string model = "sjkr2";  // none | sjkr | sjkr2
    double k = 4000.0;            // J/m³, cohesion energy density
    bool walls = false;           // whether particles also stick to the tank walls
  } cohesion;

  struct Fluid {
    bool enabled = true;
    double density = 700.0;              // kg/m³, Table 1 (85 °C)
    double viscosity = 0.591e-3;         // Pa·s (dynamic), Table 1 (85 °C)
    bool open_top = true;                // the surface at atmospheric pressure; false: a closed lid
    bool free_slip_walls = false;        // walls without friction for the liquid (validation: an unbounded suspension)
    double divergence_tolerance = 1e-4;  // 1/s, RMS divergence left by the pressure solver
    double min_void_fraction = 0.25;     // a cell below this stops the run
    bool dev2_stress = false;            // the viscous stress's ∇·(εν dev2(∇uᵀ)) part, as CFDEMcoupling
    bool void_fraction_rate = true;  // continuity ∂ε/∂t + ∇·(εu) = 0; false: ∇·(εu) = 0 (CFDEMcoupling's default)
    std::string time_scheme = "adams-bashforth";  // the momentum equation's: adams-bashforth | euler (implicit)
    std::string convection = "upwind3";           // upwind3 | limited-linear (OpenFOAM's limitedLinearV 1)
  } fluid;

  struct Coupling {
    std::string drag = "difelice";  // drag closure (registry in fluid_forces.cpp), or "none"
    bool pressure_gradient = true;
    bool viscous = true;
    bool buoyancy = true;
    bool drag_every_dem_step = false;  // re-evaluate drag each DEM step against the frozen liquid
    double smoothing_length = 1e-3;    // m, of the void fraction
    std::string sampling = "spline";   // liquid at a particle: "spline" (3 × 3 × 3) or "cell" (its own cell)
    std::string void_fraction_deposit = "linear";  // a point's volume: "linear" (8 cells) or "cell" (its own)
    bool lagged_forces = false;                    // forces from the liquid before its step (CFDEMcoupling's order)
  } coupling;

  struct Grid {
    std::array<int64_t, 3> cells = {60, 60, 200};  // [nx, ny, nz]
  } grid;

  struct Domain {
    std::array<double, 3> size = {0.06, 0.06, 0.2};  // m, [Lx, Ly, Lz]; the liquid surface is z = Lz
  } domain;

  std::array<double, 3> gravity = {0.0, 0.0, -9.81};  // m/s²

  struct Dem {
    double linear_drag = 0.0;       // N·s/m per particle (LIGGGHTS fix viscous), a fluid stand-in
    double neighbor_skin = 100e-6;  // m, Verlet skin of the neighbour list
  } dem;

  struct Time {
    double dem_dt = 5e-6;  // s
    double cfd_dt = 5e-4;  // s
  } time;

  struct Run {
    double duration = 5.0;  // s of simulated time after the release
    int64_t seed = 1;
    int64_t threads = 0;  // 0: all cores
  } run;

  struct Output {
    double metrics_every = 0.01;    // s
    double snapshot_every = 0.04;   // s (25 Hz, the camera's frame rate)
    double slice_every = 0.04;      // s
    double field_every = 0.5;       // s
    double checkpoint_every = 0.5;  // s
  } output;

  // The effects the paper leaves out (engine/effect.hpp), by name; a missing entry is off.
  std::map<std::string, EffectSetting> effects;
  // The settings of an effect that is switched on, or nullptr.
  const EffectSetting* effect_setting(const std::string& name) const {
    const auto it = effects.find(name);
    return it != effects.end() && it->second.enabled ? &it->second : nullptr;
  }
  // The strength of an effect that is switched on, or nullptr.
  const double* effect(const std::string& name) const {
    const EffectSetting* s = effect_setting(name);
    return s ? &s->strength : nullptr;
  }

  // Keys given explicitly (file or --set), dotted; the rest took their defaults.
  std::set<std::string> explicit_keys;
  // Directory of the case file; relative paths in the case are relative to it.
  std::string base_dir = ".";

  bool init_from_csv() const { return particles.init != "cylinder"; }
  std::string init_csv_path() const;  // particles.init resolved against base_dir
};

// One documented key of the case.
struct CaseKeyInfo {
  std::string key;
  std::string unit;
  std::string doc;
  std::string default_value;  // as TOML
};

// A `--set dotted.key=value` override. The value text is read as a TOML value; a bare word is a string.
struct CaseOverride {
  std::string key;
  std::string value;
};
CaseOverride parse_override(const std::string& text);  // "a.b=v" → {a.b, v}; throws InputError
// Applies overrides to a case in order (InputError naming an unknown key or a bad value); validate_case after.
void apply_overrides(Case& c, const std::vector<CaseOverride>& overrides);

// Read a case file (may be empty for "all defaults"), apply overrides, validate. Throws InputError with a
// one-line message naming the file position or the key.
Case load_case(const std::string& path, const std::vector<CaseOverride>& overrides = {});
Case case_from_toml_text(const std::string& text, const std::string& source_name,
                         const std::vector<CaseOverride>& overrides = {}, const std::string& base_dir = ".");

// Bounds of the counts a case implies, so that none overflows (validate_case names the key past one).
// Steps of a run (and of a coupling interval): double(step) · dt stays exact (2^53) with room to spare, and no
// run gets near (1e12 steps of one particle is days at this code's rate).
constexpr double kMaxSteps = 1e12;
// Steps of an output interval: one longer than the run means "never after t = 0" (1e9 s is a common way to
// say it), so only the 64-bit step arithmetic (9.2e18) bounds it.
constexpr double kMaxIntervalSteps = 1e18;
constexpr int64_t kMaxParticles = 4294967295;  // particle ids are 32-bit
constexpr int64_t kMaxCells = 2147483647;      // fields and cells are indexed by int
// Characters of a case name: it names a directory, runs/<name>-<UTC time> (NAME_MAX is 255).
constexpr size_t kMaxNameLength = 200;

// Checks ranges and cross-key consistency (time step against the Rayleigh limit, blob inside the tank...).
void validate_case(const Case& c);
// Throws unless dt ≤ 20% of the Rayleigh time of the smallest particle.
void check_dem_time_step(double dt, double min_radius, double density, double youngs, double poisson);

// The resolved case as TOML, every key included, each with its unit and meaning as a comment.
std::string case_to_toml(const Case& c);

// Dotted keys whose values differ between two cases (for --resume).
std::vector<std::string> differing_keys(const Case& a, const Case& b);
std::string key_value_text(const Case& c, const std::string& key);

std::vector<CaseKeyInfo> case_key_table();

}  // namespace cohesim
