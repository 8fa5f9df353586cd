// cohesim: one executable, one subcommand per job. Exit status: 0 success, 2 bad input, 1 failure,
// 130 interrupted (the run can be resumed).
#include <CLI/CLI.hpp>
#include <csignal>
#include <cstdio>
#include <exception>
#include <map>
#include <new>

#include "app/cli/commands.hpp"
#include "engine/errors.hpp"
#include "engine/stop_request.hpp"
#include "engine/version.hpp"

namespace cohesim::app {
namespace {

void on_signal(int) {
  request_stop();
  std::signal(SIGINT, SIG_DFL);  // a second Ctrl-C ends at once
}

}  // namespace

void stop_on_signals() {
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
}

}  // namespace cohesim::app

int main(int argc, char** argv) {
  CLI::App app{"cohesim: a laboratory for cohesive particle sedimentation (CFD-DEM, rendering, footage analysis)"};
  app.set_version_flag("--version", std::string("cohesim ") + cohesim::kCohesimVersion);
  app.require_subcommand(1);
  std::map<CLI::App*, cohesim::app::Command> commands;
  auto add = [&](cohesim::app::Command cmd) { commands[app.get_subcommands({}).back()] = std::move(cmd); };
  add(cohesim::app::add_run_command(app));
  add(cohesim::app::add_keys_command(app));
  add(cohesim::app::add_liggghts_command(app));
  add(cohesim::app::add_convert_dump_command(app));
  add(cohesim::app::add_validate_command(app));
  add(cohesim::app::add_render_command(app));
  add(cohesim::app::add_measure_command(app));
  add(cohesim::app::add_compare_command(app));
  add(cohesim::app::add_synth_command(app));
  add(cohesim::app::add_calibrate_command(app));
  add(cohesim::app::add_effects_command(app));
  add(cohesim::app::add_diagnose_command(app));
  add(cohesim::app::add_gui_command(app));
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "cohesim: error: %s (see cohesim --help)\n", e.what());
    return 2;
  }
  try {
    for (auto* sub : app.get_subcommands())
      if (commands.count(sub)) return commands[sub]();
    return 2;
  } catch (const cohesim::Interrupted& e) {
    std::fprintf(stderr, "cohesim: %s\n", e.what());
    return 130;
  } catch (const cohesim::InputError& e) {
    std::fprintf(stderr, "cohesim: error: %s\n", e.what());
    return 2;
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr,
                 "cohesim: error: out of memory: the machine cannot hold this case (lower grid.cells or "
                 "particles.count, or run it on a larger machine)\n");
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "cohesim: error: %s\n", cohesim::one_line(e.what()).c_str());
    return 1;
  }
}
