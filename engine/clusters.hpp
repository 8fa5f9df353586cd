// Clusters of particles in contact: the connected components of the graph whose edges join particles
// closer than r_i + r_j (+ gap), found with a cell list and union–find. The blob, the fragments it sheds
// and the lone particles, from positions and radii alone (a live state or a stored snapshot).
#pragma once

#include <vector>

#include "engine/vec3.hpp"

namespace cohesim {

// A label per particle: 0 for the largest cluster, 1 for the next, ... (ties by the lowest particle
// index), so labels are stable from one state to the next while the clusters keep their ranks.
std::vector<int> cluster_labels(const std::vector<Vec3>& position, const std::vector<double>& radius, double gap = 0.0);

}  // namespace cohesim
