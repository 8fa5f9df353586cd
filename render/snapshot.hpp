// The read-only snapshot the renderer draws, taken from a live simulation (copies: drawing never reads the
// solver's memory while it runs) or from a run directory's stored snapshots.
#pragma once

#include <optional>
#include <string>

#include "engine/simulation.hpp"
#include "engine/vtk_writer.hpp"
#include "render/scene.hpp"

namespace cohesim::render {

// Particles (position, radius, velocity) and, with the liquid on, its central x–z slice.
Scene snapshot_of(const Simulation& sim);

// From stored files: a particle snapshot (.vtu) and optionally a liquid slice (.vti). Throws InputError
// naming the file when it is not what cohesim writes.
Scene scene_from_vtu(const VtuData& particles, const Vec3& box, double time);
LiquidSlice slice_from_vti(const CellImage& image, const std::string& name);

}  // namespace cohesim::render
