#include "render/snapshot.hpp"

#include "engine/errors.hpp"
#include "engine/liquid_output.hpp"

namespace cohesim::render {

Scene snapshot_of(const Simulation& sim) {
  const Case& c = sim.case_data();
  Scene s;
  s.box = {c.domain.size[0], c.domain.size[1], c.domain.size[2]};
  s.time = sim.time();
  const Particles& p = sim.dem().particles();
  s.particles.position = p.position;
  s.particles.radius = p.radius;
  s.particles.velocity = p.velocity;
  s.particles.cohesive_force = sim.dem().cohesive_force_per_particle();
  if (const Coupling* cp = sim.coupling()) {
    const Grid& g = cp->grid();
    LiquidSlice l;
    l.origin = {0.0, 0.5 * g.ny * g.dy, 0.0}, l.dx = g.dx, l.dz = g.dz, l.nx = g.nx, l.nz = g.nz;
    l.velocity = central_slice_velocity(cp->fluid());
    s.slice = std::move(l);
  }
  return s;
}

Scene scene_from_vtu(const VtuData& d, const Vec3& box, double time) {
  Scene s;
  s.box = box, s.time = time;
  s.particles.position = d.points;
  const std::vector<double>* r = d.find("radius");
  if (!r || r->size() != d.points.size()) throw InputError("snapshot without a radius per particle");
  s.particles.radius = *r;
  if (const std::vector<double>* v = d.find("velocity"); v && v->size() == 3 * d.points.size())
    for (size_t i = 0; i < d.points.size(); ++i)
      s.particles.velocity.push_back({(*v)[3 * i], (*v)[3 * i + 1], (*v)[3 * i + 2]});
  if (const std::vector<double>* f = d.find("cohesive_force"); f && f->size() == d.points.size())
    s.particles.cohesive_force = *f;
  return s;
}

LiquidSlice slice_from_vti(const CellImage& img, const std::string& name) {
  const std::vector<double>* u = img.data.find("velocity");
  const size_t n = size_t(img.cells[0]) * size_t(img.cells[2]);
  if (!u || u->size() != 3 * n || img.cells[1] != 0) throw InputError(name + ": not an x-z velocity slice");
  LiquidSlice s;
  s.origin = img.origin, s.dx = img.spacing.x, s.dz = img.spacing.z, s.nx = img.cells[0], s.nz = img.cells[2];
  for (size_t i = 0; i < n; ++i) s.velocity.push_back({(*u)[3 * i], (*u)[3 * i + 1], (*u)[3 * i + 2]});
  return s;
}

}  // namespace cohesim::render
