// LIGGGHTS interoperability: `cohesim liggghts` writes a case as a LIGGGHTS input (the peer in
// cross-checks), `cohesim convert-dump` turns a LIGGGHTS dump into a particle CSV that a case can start from.
#include <cstdio>

#include "app/cli/commands.hpp"
#include "app/interop/liggghts_export.hpp"
#include "engine/case.hpp"
#include "engine/particle_csv.hpp"
#include "engine/simulation.hpp"

namespace cohesim::app {

Command add_liggghts_command(CLI::App& app) {
  struct Args {
    std::string case_file, out, particles;
    std::vector<std::string> sets;
    LiggghtsOptions options;
  };
  auto a = std::make_shared<Args>();
  auto* sub = app.add_subcommand("liggghts", "Write a case as a LIGGGHTS 3.8 input (in.liggghts + particles.data)");
  sub->add_option("case", a->case_file, "Case file (TOML)")->required();
  sub->add_option("--set", a->sets, "Override a case key: dotted.key=value")->type_name("KEY=VALUE");
  sub->add_option("--out", a->out, "Folder to write into")->required();
  sub->add_option("--particles", a->particles,
                  "Particle CSV to start from (e.g. a run's initial_particles.csv); default: the case's own");
  sub->add_option("--steps", a->options.steps, "Steps to run (default: run.duration / time.dem_dt)");
  sub->add_option("--thermo-every", a->options.thermo_every, "Steps between thermo lines (default: metrics_every)");
  sub->add_option("--processors-x", a->options.processors_x, "MPI ranks along x (processors N 1 1)");
  return [a] {
    std::vector<CaseOverride> overrides;
    for (const auto& s : a->sets) overrides.push_back(parse_override(s));
    const Case c = load_case(a->case_file, overrides);
    const Particles p =
        a->particles.empty() ? initial_particles(c) : read_particle_csv(a->particles, c.particles.density);
    if (!a->particles.empty()) check_start_particles(c, p, a->particles);
    write_liggghts_input(c, p, a->out, a->options);
    std::printf("%s/in.liggghts\n", a->out.c_str());
    return 0;
  };
}

Command add_convert_dump_command(CLI::App& app) {
  struct Args {
    std::string dump, out;
    double density = 853.0;
  };
  auto a = std::make_shared<Args>();
  auto* sub = app.add_subcommand("convert-dump", "Convert the last snapshot of a LIGGGHTS dump to a particle CSV");
  sub->add_option("dump", a->dump, "LIGGGHTS `dump custom` file with x y z radius (and id, density)")->required();
  sub->add_option("--out", a->out, "CSV to write (x_m,y_m,z_m,radius_m,density_kg_m3)")->required();
  sub->add_option("--density", a->density, "Density when the dump has none, kg/m^3");
  return [a] {
    const Particles p = read_liggghts_dump(a->dump, a->density);
    write_particle_csv(a->out, p, "converted from the LIGGGHTS dump " + a->dump);
    std::printf("%zu particles -> %s\n", p.size(), a->out.c_str());
    return 0;
  };
}

}  // namespace cohesim::app
