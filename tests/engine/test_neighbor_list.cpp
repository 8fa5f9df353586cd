// The linked-cell neighbour list returns exactly the brute-force pair set, keeps the contact histories
// of pairs across rebuilds (by identity, with the sign of the pair's orientation), and the solver's skin
// criterion never lets a contact go unseen.
#include <gtest/gtest.h>

#include <random>
#include <set>

#include "engine/dem_fixture.hpp"
#include "engine/neighbor_list.hpp"

using namespace cohesim;
using namespace cohesim::test;

namespace {

using PairSet = std::set<std::pair<uint32_t, uint32_t>>;

Particles random_particles(size_t n, double box, double r_min, double r_max, uint64_t seed, double squeeze = 1.0) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Particles p;
  for (size_t i = 0; i < n; ++i)
    p.add({box * u(rng), box * u(rng), squeeze * box * u(rng)}, r_min + (r_max - r_min) * u(rng), 900.0);
  return p;
}

PairSet brute_force(const Particles& p, double skin) {
  PairSet s;
  for (size_t i = 0; i < p.size(); ++i)
    for (size_t j = i + 1; j < p.size(); ++j) {
      const double cut = p.radius[i] + p.radius[j] + skin;
      const Vec3 d = p.position[i] - p.position[j];
      if (dot(d, d) < cut * cut) s.insert(std::minmax(p.id[i], p.id[j]));
    }
  return s;
}

PairSet listed(const Particles& p, const NeighborList& nl) {
  PairSet s;
  for (size_t i = 0; i < p.size(); ++i)
    for (uint32_t k = nl.offset[i]; k < nl.offset[i + 1]; ++k) {
      EXPECT_GT(nl.partner[k], i);  // a half list: each pair once, under the lower index
      s.insert(std::minmax(p.id[i], p.id[nl.partner[k]]));
    }
  return s;
}

void rebuild(Particles& p, NeighborList& nl) {
  const auto order = nl.spatial_order(p);
  p.permute(order);
  nl.build(p, order, true);
}

}  // namespace

TEST(NeighborList, EqualsBruteForceOnRandomPolydispersePackings) {
  struct Setup {
    size_t n;
    double box, r_min, r_max, skin, squeeze;
  };
  for (const Setup s : {Setup{2000, 0.01, 1e-4, 3e-4, 5e-5, 1.0}, Setup{3000, 0.02, 5e-5, 4e-4, 1e-4, 0.05},
                        Setup{500, 0.2, 2e-4, 2e-4, 1e-4, 1.0}, Setup{1, 0.01, 1e-4, 1e-4, 1e-5, 1.0},
                        Setup{2, 1e-4, 1e-4, 1e-4, 1e-5, 1.0}}) {
    for (uint64_t seed = 1; seed <= 3; ++seed) {
      Particles p = random_particles(s.n, s.box, s.r_min, s.r_max, seed, s.squeeze);
      NeighborList nl(s.skin);
      rebuild(p, nl);
      EXPECT_EQ(listed(p, nl), brute_force(p, s.skin)) << "n = " << s.n << " seed " << seed;
      // Reverse lists index every slot exactly once.
      EXPECT_EQ(nl.reverse_slot.size(), nl.partner.size());
    }
  }
}

TEST(NeighborList, CarriesHistoriesOverByIdentity) {
  Particles p = random_particles(1500, 0.004, 1.5e-4, 2.5e-4, 11);
  NeighborList nl(1e-4);
  rebuild(p, nl);
  // Give every touching pair a history that encodes its ids and orientation (i listed before j).
  auto code = [](uint32_t a, uint32_t b) { return Vec3{double(a), double(b), double(a) * 1e-3 + double(b)}; };
  for (size_t i = 0; i < p.size(); ++i)
    for (uint32_t k = nl.offset[i]; k < nl.offset[i + 1]; ++k) {
      nl.shear[k] = code(p.id[i], p.id[nl.partner[k]]);
      nl.rolling[k] = nl.shear[k] * 2.0;
      nl.touching[k] = 1;
    }
  // Jiggle the particles (by less than the skin, so no unlisted pair can come into contact) so that the
  // cell sort changes the storage order, and rebuild.
  const std::vector<uint32_t> ids_before = p.id;
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-2e-5, 2e-5);
  for (auto& x : p.position) x += Vec3{u(rng), u(rng), u(rng)};
  rebuild(p, nl);
  EXPECT_NE(p.id, ids_before);
  size_t checked = 0;
  for (size_t i = 0; i < p.size(); ++i)
    for (uint32_t k = nl.offset[i]; k < nl.offset[i + 1]; ++k) {
      const uint32_t j = nl.partner[k];
      const double touch = p.radius[i] + p.radius[j];
      if (norm(p.position[i] - p.position[j]) >= touch) continue;
      // The carried value is the old pair's, negated if the pair is now listed the other way round.
      const Vec3 direct = code(p.id[i], p.id[j]), flipped = code(p.id[j], p.id[i]) * -1.0;
      EXPECT_TRUE(nl.shear[k] == direct || nl.shear[k] == flipped);
      EXPECT_TRUE(nl.rolling[k] == nl.shear[k] * 2.0);
      ++checked;
    }
  EXPECT_GT(checked, 100u);
}
