// `cohesim calibrate CASE --against TABLE|CLIP`: the calibrate workflow (app/workflows/calibrate.hpp) on this
// process's MPI world, stopped by SIGINT or SIGTERM (its finished runs stay in the cache), its result printed.

#include <cstdio>
#include <memory>

#include "app/cli/commands.hpp"
#include "app/study/mpi_world.hpp"
#include "app/workflows/calibrate.hpp"

namespace cohesim::app {

Command add_calibrate_command(CLI::App& app) {
  auto* sub = app.add_subcommand(
      "calibrate",
      "Find k from an experiment: run the case on a grid of k and seeds, set it against a velocity table or a clip");
  auto o = std::make_shared<CalibrateOptions>();
  add_calibrate_options(*sub, *o);
  return [o] {
    MpiWorld world;
    stop_on_signals();
    for (const std::string& line : calibration_summary(run_calibration(*o, world))) std::printf("%s\n", line.c_str());
    return 0;
  };
}

}  // namespace cohesim::app
