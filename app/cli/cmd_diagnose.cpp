// `cohesim diagnose CASE --against TABLE|CLIP [--against ...] [--effects all|LIST]`: the diagnose workflow
// (app/workflows/diagnose.hpp) on this process's MPI world, stopped by SIGINT or SIGTERM (its finished runs
// stay in the cache), its summary printed.
//
//   DIR/diagnosis.json, DIR/report.md and its plots (app/film/diagnosis_report.hpp)

#include <cstdio>
#include <memory>

#include "app/cli/commands.hpp"
#include "app/study/mpi_world.hpp"
#include "app/workflows/diagnose.hpp"

namespace cohesim::app {

Command add_diagnose_command(CLI::App& app) {
  auto* sub = app.add_subcommand(
      "diagnose",
      "Where a case and an experiment disagree, which left-out effect explains it, how far the gap shrinks");
  auto o = std::make_shared<DiagnoseOptions>();
  add_diagnose_options(*sub, *o);
  return [o] {
    MpiWorld world;
    stop_on_signals();
    for (const std::string& line : diagnosis_summary(run_diagnosis(*o, world))) std::printf("%s\n", line.c_str());
    return 0;
  };
}

}  // namespace cohesim::app
