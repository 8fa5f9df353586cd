// Case keys: the table that maps each dotted key to a field of Case, with its unit and meaning; reading
// TOML text and `--set` overrides through it; writing the resolved case back as TOML.
#include "engine/case.hpp"

#include <toml++/toml.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <sstream>
#include <variant>

#include "engine/effect.hpp"
#include "engine/errors.hpp"

namespace cohesim {
namespace {

using Vec3d = std::array<double, 3>;
using Vec3i = std::array<int64_t, 3>;
using Accessor =
    std::variant<std::function<double&(Case&)>, std::function<int64_t&(Case&)>, std::function<bool&(Case&)>,
                 std::function<std::string&(Case&)>, std::function<Vec3d&(Case&)>, std::function<Vec3i&(Case&)>>;

struct CaseKey {
  std::string key;
  std::string unit;
  std::string doc;
  Accessor access;
};

template <class S, class T>
CaseKey key(const char* name, S Case::*section, T S::*field, const char* unit, const char* doc) {
  return {name, unit, doc, std::function<T&(Case&)>([=](Case& c) -> T& { return (c.*section).*field; })};
}
template <class T>
CaseKey top_key(const char* name, T Case::*field, const char* unit, const char* doc) {
  return {name, unit, doc, std::function<T&(Case&)>([=](Case& c) -> T& { return c.*field; })};
}

// The single list of case keys. Defaults live in Case's member initialisers; the reason for each
// default is written here, next to the key, and echoed into every run directory.
const std::vector<CaseKey>& keys() {
  using C = Case;
  static const std::vector<CaseKey> table = {
      top_key("name", &C::name, "", "case name, used for the default run directory; default: the file's stem"),
      key("particles.init", &C::particles, &C::Particles::init, "",
          "\"cylinder\": pack particles.count spheres in the blob cylinder; or a CSV path "
          "(x_m,y_m,z_m,radius_m[,density_kg_m3]) relative to the case file"),
      key("particles.count", &C::particles, &C::Particles::count, "", "number of particles; paper: about 6000"),
      key("particles.diameter", &C::particles, &C::Particles::diameter, "m", "particle diameter; Table 1, 85 C"),
      key("particles.density", &C::particles, &C::Particles::density, "kg/m^3", "particle density; Table 1, 85 C"),
      key("particles.blob_diameter", &C::particles, &C::Particles::blob_diameter, "m",
          "diameter of the sampler cylinder the blob is packed in; paper: D = 0.01 m"),
      key("particles.blob_height", &C::particles, &C::Particles::blob_height, "m",
          "height of the sampler cylinder; paper: H = 0.01 m"),
      key("particles.blob_top_depth", &C::particles, &C::Particles::blob_top_depth, "m",
          "depth of the cylinder's top below the liquid surface; an assumption, the paper only says "
          "the blob starts submerged"),
      key("contact.youngs_modulus", &C::contact, &C::Contact::youngs_modulus, "Pa",
          "Young's modulus; not in the paper. 1 MPa: the resting sjkr2 pair force at 1 MPa is the order "
          "of Table 4's cohesive force per contact, and dt = 5e-6 s stays ~12% of the Rayleigh time"),
      key("contact.poisson", &C::contact, &C::Contact::poisson, "", "Poisson ratio; 0.3, a typical polymer value"),
      key("contact.restitution", &C::contact, &C::Contact::restitution, "",
          "coefficient of restitution in (0, 1]; 0.5: collisions in the liquid are strongly damped "
          "(Stokes numbers 2-8), LIGGGHTS needs e > 0.05"),
      key("contact.friction", &C::contact, &C::Contact::friction, "",
          "Coulomb friction coefficient; 0.3, a common DEM value for polymer spheres"),
      key("contact.rolling_friction", &C::contact, &C::Contact::rolling_friction, "",
          "EPSD2 rolling friction coefficient; 0 switches rolling resistance off (the paper has none)"),
      key("cohesion.model", &C::cohesion, &C::Cohesion::model, "",
          "none | sjkr | sjkr2 (the paper: SJKR2, A = 2 pi delta (2 R*))"),
      key("cohesion.k", &C::cohesion, &C::Cohesion::k, "J/m^3",
          "cohesion energy density, F = k A; the paper brackets 4000-5000"),
      key("cohesion.walls", &C::cohesion, &C::Cohesion::walls, "",
          "whether particles also stick to the tank walls; off: the paper does not say"),
      key("fluid.enabled", &C::fluid, &C::Fluid::enabled, "",
          "couple the liquid (CFD-DEM); off: DEM only, with gravity and dem.linear_drag standing in"),
      key("fluid.density", &C::fluid, &C::Fluid::density, "kg/m^3", "liquid density; Table 1, 85 C"),
      key("fluid.viscosity", &C::fluid, &C::Fluid::viscosity, "Pa s",
          "dynamic viscosity; Table 1, 85 C (labelled kinematic there, but the unit is mPa s)"),
      key("fluid.open_top", &C::fluid, &C::Fluid::open_top, "",
          "the top is the liquid surface at atmospheric pressure (the paper); false: a closed lid"),
      key("fluid.free_slip_walls", &C::fluid, &C::Fluid::free_slip_walls, "",
          "walls without friction for the liquid (mirror images: an unbounded suspension); false: no slip, the glass "
          "tank"),
      key("fluid.divergence_tolerance", &C::fluid, &C::Fluid::divergence_tolerance, "1/s",
          "RMS of div(eps u) + d eps/dt left by the pressure solver; 1e-4 = 1e-6 of the 100/s velocity gradients "
          "of the blob's wake"),
      key("fluid.min_void_fraction", &C::fluid, &C::Fluid::min_void_fraction, "",
          "a cell whose void fraction falls below this stops the run (random close packing leaves 0.36)"),
      key("fluid.dev2_stress", &C::fluid, &C::Fluid::dev2_stress, "",
          "keep the viscous stress's div(eps nu dev2(grad u^T)) part, as CFDEMcoupling's divVoidfractionTau; "
          "off: div(eps nu grad u) only, the same where eps is uniform and div u = 0"),
      key("fluid.void_fraction_rate", &C::fluid, &C::Fluid::void_fraction_rate, "",
          "continuity with the particles' volume, d eps/dt + div(eps u) = 0; false: div(eps u) = 0, "
          "CFDEMcoupling's default (useDDTvoidfraction off, cfdemCloud.C)"),
      key("fluid.time_scheme", &C::fluid, &C::Fluid::time_scheme, "",
          "time scheme of the momentum equation: adams-bashforth (explicit, second order) or euler (first order, "
          "implicit in convection and diffusion: OpenFOAM's Euler ddt, as CFDEMcoupling's tutorials)"),
      key("fluid.convection", &C::fluid, &C::Fluid::convection, "",
          "convection scheme of the momentum equation: upwind3 (third-order upwind-biased) or limited-linear "
          "(TVD, OpenFOAM's limitedLinear 1, per velocity component)"),
      key("coupling.drag", &C::coupling, &C::Coupling::drag, "", "drag closure: difelice (the paper's) or none"),
      key("coupling.pressure_gradient", &C::coupling, &C::Coupling::pressure_gradient, "",
          "pressure-gradient force -V_p grad p (model A)"),
      key("coupling.viscous", &C::coupling, &C::Coupling::viscous, "", "viscous force V_p mu laplacian(u)"),
      key("coupling.buoyancy", &C::coupling, &C::Coupling::buoyancy, "",
          "buoyancy -rho_f V_p g (the liquid carries only the dynamic pressure)"),
      key("coupling.drag_every_dem_step", &C::coupling, &C::Coupling::drag_every_dem_step, "",
          "re-evaluate the drag every DEM step against the frozen liquid velocity (default: held for the "
          "coupling interval, as CFDEMcoupling)"),
      key("coupling.smoothing_length", &C::coupling, &C::Coupling::smoothing_length, "m",
          "smoothing length of the void fraction (about two particle diameters)"),
      key("coupling.sampling", &C::coupling, &C::Coupling::sampling, "",
          "liquid velocity, void fraction and pressure gradient at a particle: spline (quadratic B-spline over "
          "3 x 3 x 3 cells) or cell (the values of the cell holding its centre, CFDEMcoupling's interpolation "
          "off); the drag goes back to the liquid with the same weights"),
      key("coupling.void_fraction_deposit", &C::coupling, &C::Coupling::void_fraction_deposit, "",
          "where each of a particle's 29 volume points goes: linear (the 8 nearest cell centres) or cell (the "
          "one cell holding it, CFDEMcoupling's divided model)"),
      key("coupling.lagged_forces", &C::coupling, &C::Coupling::lagged_forces, "",
          "forces on the particles from the liquid before its step, one CFD step behind (CFDEMcoupling's "
          "order); false: from the liquid just computed"),
      key("grid.cells", &C::grid, &C::Grid::cells, "", "CFD cells [nx, ny, nz]; paper: 60 x 60 x 200"),
      key("domain.size", &C::domain, &C::Domain::size, "m", "tank [Lx, Ly, Lz]; the liquid surface is z = Lz"),
      top_key("gravity", &C::gravity, "m/s^2",
              "gravitational acceleration; with the fluid off there is no buoyancy, so set a reduced one"),
      key("dem.linear_drag", &C::dem, &C::Dem::linear_drag, "N s/m",
          "uniform linear drag per particle, F = -c v (LIGGGHTS fix viscous), a stand-in for the liquid"),
      key("dem.neighbor_skin", &C::dem, &C::Dem::neighbor_skin, "m",
          "Verlet skin of the neighbour list: pairs closer than r_i + r_j + skin are listed"),
      key("time.dem_dt", &C::time, &C::Time::dem_dt, "s", "DEM time step; Table 1"),
      key("time.cfd_dt", &C::time, &C::Time::cfd_dt, "s", "CFD time step; Table 1"),
      key("run.duration", &C::run, &C::Run::duration, "s", "simulated time after the release; paper: 5 s"),
      key("run.seed", &C::run, &C::Run::seed, "", "seed of the random packing"),
      key("run.threads", &C::run, &C::Run::threads, "",
          "OpenMP threads; 0: all cores (at most one per 2000 particles). Results do not depend on it"),
      key("output.metrics_every", &C::output, &C::Output::metrics_every, "s", "interval of metrics.csv rows"),
      key("output.snapshot_every", &C::output, &C::Output::snapshot_every, "s",
          "interval of particle snapshots; 0.04 s = the camera's 25 frames/s"),
      key("output.slice_every", &C::output, &C::Output::slice_every, "s", "interval of liquid slices (x-z plane)"),
      key("output.field_every", &C::output, &C::Output::field_every, "s", "interval of full liquid fields"),
      key("output.checkpoint_every", &C::output, &C::Output::checkpoint_every, "s", "interval of checkpoints"),
  };
  static const std::vector<CaseKey> with_effects = [] {
    std::vector<CaseKey> all = table;
    // Two keys per registered effect and one per option; reading one makes the effect's entry with its
    // defaults.
    for (const EffectInfo& e : effect_registry()) {
      auto entry = [&e](Case& c) -> EffectSetting& {
        auto [it, made] = c.effects.try_emplace(e.name, EffectSetting{false, e.default_strength, {}});
        if (made)
          for (const EffectOption& o : e.options) it->second.options.emplace_back(o.name, o.default_value);
        return it->second;
      };
      all.push_back({"effects." + e.name + ".enabled", "",
                     std::string(e.measurement ? "measurement: " : "") + e.what + "; off by default",
                     std::function<bool&(Case&)>([entry](Case& c) -> bool& { return entry(c).enabled; })});
      all.push_back({"effects." + e.name + ".strength", e.unit, "strength of " + e.name + " when enabled",
                     std::function<double&(Case&)>([entry](Case& c) -> double& { return entry(c).strength; })});
      for (size_t i = 0; i < e.options.size(); ++i)
        all.push_back(
            {"effects." + e.name + "." + e.options[i].name, e.options[i].unit, e.options[i].doc,
             std::function<double&(Case&)>([entry, i](Case& c) -> double& { return entry(c).options[i].second; })});
    }
    return all;
  }();
  return with_effects;
}

const CaseKey* find_key(const std::string& name) {
  for (const auto& k : keys())
    if (k.key == name) return &k;
  return nullptr;
}

size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<size_t> row(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    size_t diag = row[0];
    row[0] = i;
    for (size_t j = 1; j <= b.size(); ++j) {
      size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diag = up;
    }
  }
  return row[b.size()];
}

std::string unknown_key_message(const std::string& name) {
  std::string msg = "unknown key '" + name + "'";
  const CaseKey* best = nullptr;
  size_t best_d = 4;
  for (const auto& k : keys()) {
    size_t d = edit_distance(name, k.key);
    if (k.key.rfind(name, 0) == 0) d = 1;  // a truncated key
    if (d < best_d) best_d = d, best = &k;
  }
  if (best) msg += " (did you mean '" + best->key + "'?)";
  return msg;
}

std::string where(const toml::node& node, const std::string& source) {
  const auto& b = node.source().begin;
  if (b.line == 0) return source + ": ";
  return source + ":" + std::to_string(b.line) + ":" + std::to_string(b.column) + ": ";
}

const char* type_name(const toml::node& n) {
  switch (n.type()) {
    case toml::node_type::string:
      return "a string";
    case toml::node_type::integer:
      return "an integer";
    case toml::node_type::floating_point:
      return "a float";
    case toml::node_type::boolean:
      return "a boolean";
    case toml::node_type::array:
      return "an array";
    case toml::node_type::table:
      return "a table";
    default:
      return "a date or time";
  }
}

std::string format_double(double v) {
  char buf[64];
  auto [end, ec] = std::to_chars(buf, buf + sizeof buf, v);
  std::string s(buf, end);
  if (s.find_first_of(".eni") == std::string::npos) s += ".0";  // keep it a TOML float
  return s;
}

// TOML integers are 64-bit.
constexpr const char* kMaxInteger = "9223372036854775807";

bool read_number(const toml::node& n, double& out) {
  if (auto v = n.as_floating_point()) return out = v->get(), true;
  if (auto v = n.as_integer()) return out = double(v->get()), true;
  return false;
}

// Stores a TOML value into the field behind `k`; throws with a message naming the key and the position.
void assign(Case& c, const CaseKey& k, const toml::node& n, const std::string& origin) {
  auto fail = [&](const char* expected) {
    throw InputError(origin + "key '" + k.key + "' must be " + expected + ", not " + type_name(n));
  };
  std::visit(
      [&](auto& access) {
        auto& field = access(c);
        using T = std::decay_t<decltype(field)>;
        if constexpr (std::is_same_v<T, double>) {
          if (!read_number(n, field)) fail("a number");
        } else if constexpr (std::is_same_v<T, int64_t>) {
          if (auto v = n.as_integer())
            field = v->get();
          else if (auto f = n.as_floating_point())
            throw InputError(origin + "key '" + k.key + "' must be an integer (at most " + kMaxInteger + "), not " +
                             format_double(f->get()));
          else
            fail("an integer");
        } else if constexpr (std::is_same_v<T, bool>) {
          if (auto v = n.as_boolean())
            field = v->get();
          else
            fail("true or false");
        } else if constexpr (std::is_same_v<T, std::string>) {
          if (auto v = n.as_string())
            field = v->get();
          else
            fail("a string");
        } else if constexpr (std::is_same_v<T, Vec3d>) {
          const toml::array* a = n.as_array();
          if (!a || a->size() != 3) fail("an array of 3 numbers");
          for (size_t i = 0; i < 3; ++i)
            if (!read_number(*a->get(i), field[i])) fail("an array of 3 numbers");
        } else if constexpr (std::is_same_v<T, Vec3i>) {
          const toml::array* a = n.as_array();
          if (!a || a->size() != 3) fail("an array of 3 integers");
          for (size_t i = 0; i < 3; ++i) {
            auto v = a->get(i)->as_integer();
            if (!v && a->get(i)->as_floating_point())
              throw InputError(origin + "key '" + k.key + "' must be an array of 3 integers (each at most " +
                               kMaxInteger + "), not " + format_double(a->get(i)->as_floating_point()->get()));
            if (!v) fail("an array of 3 integers");
            field[i] = v->get();
          }
        }
      },
      k.access);
}

void read_table(Case& c, const toml::table& t, const std::string& prefix, const std::string& source) {
  for (auto&& [name, node] : t) {
    std::string dotted = prefix.empty() ? std::string(name.str()) : prefix + "." + std::string(name.str());
    const CaseKey* k = find_key(dotted);
    if (!k && node.is_table()) {
      read_table(c, *node.as_table(), dotted, source);
      continue;
    }
    if (!k) throw InputError(where(node, source) + unknown_key_message(dotted));
    assign(c, *k, node, where(node, source));
    c.explicit_keys.insert(dotted);
  }
}

std::string quote(const std::string& s) {
  std::string out = "\"";
  for (char ch : s) {
    if (ch == '"' || ch == '\\') out += '\\';
    out += ch;
  }
  return out + "\"";
}

std::string value_text(Case& c, const CaseKey& k) {
  return std::visit(
      [&](auto& access) -> std::string {
        auto& f = access(c);
        using T = std::decay_t<decltype(f)>;
        if constexpr (std::is_same_v<T, double>)
          return format_double(f);
        else if constexpr (std::is_same_v<T, int64_t>)
          return std::to_string(f);
        else if constexpr (std::is_same_v<T, bool>)
          return f ? "true" : "false";
        else if constexpr (std::is_same_v<T, std::string>)
          return quote(k.key == "particles.init" && c.init_from_csv() ? c.init_csv_path() : f);
        else {
          std::string s = "[";
          for (size_t a = 0; a < 3; ++a) {
            if (a) s += ", ";
            if constexpr (std::is_same_v<T, Vec3d>)
              s += format_double(f[a]);
            else
              s += std::to_string(f[a]);
          }
          return s + "]";
        }
      },
      k.access);
}

std::string stem_of(const std::string& path) { return std::filesystem::path(path).stem().string(); }

}  // namespace

std::string Case::init_csv_path() const {
  std::filesystem::path p(particles.init);
  if (p.is_relative()) p = std::filesystem::path(base_dir) / p;
  return p.lexically_normal().string();
}

CaseOverride parse_override(const std::string& text) {
  auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0) throw InputError("--set '" + text + "': expected dotted.key=value");
  std::string key = text.substr(0, eq), value = text.substr(eq + 1);
  auto trim = [](std::string& s) {
    s.erase(0, s.find_first_not_of(" \t"));
    s.erase(s.find_last_not_of(" \t") + 1);
  };
  trim(key), trim(value);
  if (value.empty()) throw InputError("--set " + key + ": empty value");
  return {key, value};
}

void apply_overrides(Case& c, const std::vector<CaseOverride>& overrides) {
  for (const auto& o : overrides) {
    const CaseKey* k = find_key(o.key);
    if (!k) throw InputError("--set " + o.key + ": " + unknown_key_message(o.key));
    // The value is read as TOML; anything that is not a TOML value (a bare word) is taken as a string.
    toml::table holder;
    try {
      holder = toml::parse("v = " + o.value);
    } catch (const toml::parse_error& e) {
      // A number TOML cannot hold (an integer beyond 64 bits, a malformed exponent) is not a bare word.
      const size_t digit = o.value.find_first_not_of("+-");
      if (digit != std::string::npos && digit <= 1 && std::isdigit(static_cast<unsigned char>(o.value[digit])))
        throw InputError("--set " + o.key + ": '" + o.value + "' is not a number TOML can hold (" +
                         std::string(e.description()) + "; integers are at most " + kMaxInteger + ")");
      holder = toml::table{{"v", o.value}};
    }
    assign(c, *k, *holder.get("v"), "--set " + o.key + ": ");
    c.explicit_keys.insert(o.key);
  }
}

Case case_from_toml_text(const std::string& text, const std::string& source_name,
                         const std::vector<CaseOverride>& overrides, const std::string& base_dir) {
  Case c;
  c.name = stem_of(source_name);
  c.base_dir = base_dir;
  toml::table t;
  try {
    t = toml::parse(text, source_name);
  } catch (const toml::parse_error& e) {
    const auto& b = e.source().begin;
    throw InputError(source_name + ":" + std::to_string(b.line) + ":" + std::to_string(b.column) +
                     ": malformed TOML: " + std::string(e.description()));
  } catch (const std::exception& e) {  // toml++ throws std::length_error on some malformed input
    throw InputError(source_name + ": malformed TOML (" + std::string(e.what()) + ")");
  }
  read_table(c, t, "", source_name);
  apply_overrides(c, overrides);
  validate_case(c);
  return c;
}

Case load_case(const std::string& path, const std::vector<CaseOverride>& overrides) {
  // A directory opens as an empty stream: it would read as "all defaults".
  if (std::filesystem::is_directory(path)) throw InputError(path + ": is a directory, not a case file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot read the case file");
  std::stringstream ss;
  ss << in.rdbuf();
  if (in.bad()) throw InputError(path + ": cannot read the case file");
  return case_from_toml_text(ss.str(), path, overrides, std::filesystem::absolute(path).parent_path().string());
}

std::string case_to_toml(const Case& c_in) {
  Case c = c_in;
  std::ostringstream out;
  out << "# Resolved case: every key with the value this run used (defaults included).\n";
  // Top-level keys first (TOML puts them before any table), then the tables in the key table's order.
  std::vector<std::string> sections = {""};
  for (const auto& k : keys()) {
    auto dot = k.key.find('.');
    std::string sec = dot == std::string::npos ? "" : k.key.substr(0, dot);
    if (std::find(sections.begin(), sections.end(), sec) == sections.end()) sections.push_back(sec);
  }
  for (const auto& sec : sections) {
    if (!sec.empty()) out << "\n[" << sec << "]\n";
    for (const auto& k : keys()) {
      auto dot = k.key.find('.');
      if ((dot == std::string::npos ? "" : k.key.substr(0, dot)) != sec) continue;
      const std::string leaf = dot == std::string::npos ? k.key : k.key.substr(dot + 1);
      // With a CSV packing, count and diameter come from the file: echo them as comments.
      const bool from_csv = c.init_from_csv() && (k.key == "particles.count" || k.key == "particles.diameter");
      out << (from_csv ? "# " : "") << leaf << " = " << value_text(c, k) << "  # ";
      if (!k.unit.empty()) out << "[" << k.unit << "] ";
      out << k.doc << "\n";
    }
  }
  return out.str();
}

std::vector<std::string> differing_keys(const Case& a_in, const Case& b_in) {
  Case a = a_in, b = b_in;
  std::vector<std::string> out;
  for (const auto& k : keys())
    if (value_text(a, k) != value_text(b, k)) out.push_back(k.key);
  return out;
}

std::string key_value_text(const Case& c_in, const std::string& name) {
  Case c = c_in;
  const CaseKey* k = find_key(name);
  if (!k) throw InputError(unknown_key_message(name));
  return value_text(c, *k);
}

std::vector<CaseKeyInfo> case_key_table() {
  Case defaults;
  std::vector<CaseKeyInfo> out;
  for (const auto& k : keys()) out.push_back({k.key, k.unit, k.doc, value_text(defaults, k)});
  return out;
}

}  // namespace cohesim
