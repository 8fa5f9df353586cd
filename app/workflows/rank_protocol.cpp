#include "app/workflows/rank_protocol.hpp"

#include <cmath>

#include "app/study/read_again.hpp"

namespace cohesim::app {

Asked told_to_ranks(const MpiWorld& world, const Asked& mine, const std::vector<const EffectInfo*>& physical) {
  const bool root = world.rank() == 0;
  const int kind = world.sum(root ? (!mine.again.empty() ? 1 : !mine.more_packings.empty() ? 2 : 0) : 0);
  Asked told;
  for (size_t q = 0; kind != 0 && q < physical.size(); ++q) {
    const double step = read_again_step(*physical[q]);
    if (kind == 1)
      told.again.push_back(world.sum(root ? int(std::lround(mine.again[q] / step)) : 0) * step);
    else
      told.more_packings.push_back(world.sum(root && mine.more_packings[q] ? 1 : 0) != 0);
  }
  return told;
}

}  // namespace cohesim::app
