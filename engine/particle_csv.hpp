// Particle files: CSV with the header x_m,y_m,z_m,radius_m and an optional density_kg_m3 column
// (columns in any order, '#' comment lines allowed), and LIGGGHTS custom dumps converted to it.
#pragma once

#include <istream>
#include <string>

#include "engine/particles.hpp"

namespace cohesim {

// Reads particles in file order (ids 0..N−1). Density comes from the file or `default_density`.
Particles read_particle_csv(const std::string& path, double default_density);
// The same from a stream; `source` names it in the messages.
Particles read_particle_csv(std::istream& in, const std::string& source, double default_density);
// The same from the file's text; `path` names it in messages.
Particles parse_particle_csv(const std::string& text, const std::string& path, double default_density);

// Writes positions, radii and densities in id order, exactly (17 significant digits), atomically.
void write_particle_csv(const std::string& path, const Particles& p, const std::string& comment = "");
std::string particle_csv_text(const Particles& p, const std::string& comment = "");

// Reads the last snapshot of a LIGGGHTS `dump custom` file with columns including x y z radius
// (and optionally id, density).
Particles read_liggghts_dump(const std::string& path, double default_density);

}  // namespace cohesim
