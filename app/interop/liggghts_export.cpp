#include "app/interop/liggghts_export.hpp"

#include <cmath>
#include <filesystem>
#include <sstream>

#include "engine/errors.hpp"
#include "engine/file_util.hpp"

namespace cohesim::app {
namespace {

std::string num(double v) {
  std::ostringstream s;
  s.precision(17);
  s << v;
  return s.str();
}

}  // namespace

void write_liggghts_input(const Case& c, const Particles& p, const std::string& dir, const LiggghtsOptions& opt) {
  const auto& ct = c.contact;
  if (ct.restitution <= 0.05)
    throw InputError(
        "LIGGGHTS refuses a coefficient of restitution <= 0.05 (contact.restitution = " + num(ct.restitution) + ")");
  const double lx = c.domain.size[0], ly = c.domain.size[1], lz = c.domain.size[2];
  const double dt = c.time.dem_dt;
  const int64_t steps = opt.steps > 0 ? opt.steps : std::llround(c.run.duration / dt);
  const int64_t thermo =
      opt.thermo_every > 0 ? opt.thermo_every : std::max<int64_t>(1, std::llround(c.output.metrics_every / dt));
  std::string cohesion;
  if (c.cohesion.model != "none") cohesion = " cohesion " + c.cohesion.model;
  const std::string rolling = ct.rolling_friction > 0 ? " rolling_friction epsd2" : "";
  const std::string pair_model = "model hertz tangential history" + cohesion + rolling;
  const std::string wall_model =
      "model hertz tangential history" + (c.cohesion.walls ? cohesion : std::string()) + rolling;

  std::ostringstream data;
  data.precision(17);
  data << "LIGGGHTS data file written by cohesim from case " << c.name << "\n\n"
       << p.size() << " atoms\n1 atom types\n\n"
       << "0 " << num(lx) << " xlo xhi\n0 " << num(ly) << " ylo yhi\n0 " << num(lz) << " zlo zhi\n\nAtoms\n\n";
  std::vector<size_t> by_id(p.size());
  for (size_t i = 0; i < p.size(); ++i) by_id[p.id[i]] = i;
  for (size_t k = 0; k < by_id.size(); ++k) {  // atom-ID atom-type diameter density x y z
    const size_t i = by_id[k];
    data << k + 1 << " 1 " << 2.0 * p.radius[i] << " " << p.density[i] << " " << p.position[i].x << " "
         << p.position[i].y << " " << p.position[i].z << "\n";
  }

  const double g = std::sqrt(c.gravity[0] * c.gravity[0] + c.gravity[1] * c.gravity[1] + c.gravity[2] * c.gravity[2]);
  std::ostringstream in;
  in << "# LIGGGHTS 3.8 input written by cohesim from case " << c.name << ": the same particles, contact law,\n"
     << "# walls, body forces and time step. Thermo columns: step, time, pair coordination, mean pair overlap,\n"
     << "# mass centre z and vz, kinetic energy (translation + rotation).\n"
     << "atom_style granular\natom_modify map array\nboundary f f f\nnewton off\ncommunicate single vel yes\n"
     << "units si\n"
     << "processors " << (opt.processors_x > 0 ? std::to_string(opt.processors_x) : std::string("*")) << " 1 1\n"
     << "read_data particles.data\n"
     << "neighbor " << num(c.dem.neighbor_skin) << " bin\nneigh_modify delay 0\n";
  if (ct.youngs_modulus < 5e6) in << "soft_particles yes  # LIGGGHTS refuses Y < 5 MPa without it\n";
  in << "fix m1 all property/global youngsModulus peratomtype " << num(ct.youngs_modulus) << "\n"
     << "fix m2 all property/global poissonsRatio peratomtype " << num(ct.poisson) << "\n"
     << "fix m3 all property/global coefficientRestitution peratomtypepair 1 " << num(ct.restitution) << "\n"
     << "fix m4 all property/global coefficientFriction peratomtypepair 1 " << num(ct.friction) << "\n";
  if (!cohesion.empty())
    in << "fix m5 all property/global cohesionEnergyDensity peratomtypepair 1 " << num(c.cohesion.k) << "\n";
  if (!rolling.empty())
    in << "fix m6 all property/global coefficientRollingFriction peratomtypepair 1 " << num(ct.rolling_friction)
       << "\n";
  in << "pair_style gran " << pair_model << "\npair_coeff * *\n"
     << "timestep " << num(dt) << "\n";
  const char* names[] = {"x0", "x1", "y0", "y1", "z0", "z1"};
  const char* planes[] = {"xplane", "xplane", "yplane", "yplane", "zplane", "zplane"};
  const double at[] = {0.0, lx, 0.0, ly, 0.0, lz};
  for (int w = 0; w < 6; ++w)
    in << "fix wall_" << names[w] << " all wall/gran " << wall_model << " primitive type 1 " << planes[w] << " "
       << num(at[w]) << "\n";
  if (g > 0)
    in << "fix gravity all gravity " << num(g) << " vector " << num(c.gravity[0] / g) << " " << num(c.gravity[1] / g)
       << " " << num(c.gravity[2] / g) << "\n";
  if (c.dem.linear_drag > 0) in << "fix drag all viscous " << num(c.dem.linear_drag) << "\n";
  in << "fix integrate all nve/sphere\n"
     << "compute contacts all contact/atom\n"
     << "compute coordination all reduce ave c_contacts\n"
     << "compute pairs all pair/gran/local delta\n"
     << "compute mean_overlap all reduce ave c_pairs[1]\n"
     << "compute translation all ke\ncompute rotation all erotate/sphere\n"
     << "variable cz equal xcm(all,z)\nvariable vz equal vcm(all,z)\n"
     << "variable energy equal c_translation+c_rotation\n"
     << "thermo_style custom step time c_coordination c_mean_overlap v_cz v_vz v_energy\n"
     << "thermo_modify norm no lost error\n"
     << "thermo_modify format float %.10g\n"
     << "thermo " << thermo << "\n"
     << "run " << steps << "\n";

  make_directories(dir);
  write_file_atomically(dir + "/particles.data", data.str());
  write_file_atomically(dir + "/in.liggghts", in.str());
}

}  // namespace cohesim::app
