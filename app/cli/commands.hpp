// The subcommands of `cohesim`. Each adds itself to the CLI11 app and returns the exit status it ran with.
#pragma once

#include <CLI/CLI.hpp>
#include <functional>

namespace cohesim::app {

using Command = std::function<int()>;

// SIGINT and SIGTERM ask the command to stop (request_stop: a run checkpoints at its next chunk, a study keeps
// its finished runs); a second SIGINT ends it at once.
void stop_on_signals();

Command add_run_command(CLI::App& app);
Command add_keys_command(CLI::App& app);
Command add_liggghts_command(CLI::App& app);
Command add_convert_dump_command(CLI::App& app);
Command add_validate_command(CLI::App& app);
Command add_render_command(CLI::App& app);
Command add_measure_command(CLI::App& app);
Command add_compare_command(CLI::App& app);
Command add_synth_command(CLI::App& app);
Command add_gui_command(CLI::App& app);
Command add_calibrate_command(CLI::App& app);
Command add_effects_command(CLI::App& app);
Command add_diagnose_command(CLI::App& app);

}  // namespace cohesim::app
