// `cohesim run CASE.toml [--set key=value]... [--out DIR] [--force] [--resume]`
#include <csignal>
#include <cstdio>
#include <ctime>
#include <filesystem>

#include "app/commands.hpp"
#include "engine/case.hpp"
#include "engine/errors.hpp"
#include "engine/run.hpp"

namespace cohesim::app {
namespace {

struct RunArgs {
  std::string case_file;
  std::vector<std::string> sets;
  std::string out;
  bool force = false, resume = false, quiet = false;
};

std::string default_run_dir(const Case& c) {
  char stamp[32];
  const std::time_t now = std::time(nullptr);
  std::strftime(stamp, sizeof stamp, "%Y%m%dT%H%M%SZ", std::gmtime(&now));
  return "runs/" + c.name + "-" + stamp;
}

void on_signal(int) {
  request_stop();
  std::signal(SIGINT, SIG_DFL);  // a second Ctrl-C ends at once
}

}  // namespace

Command add_run_command(CLI::App& app) {
  auto args = std::make_shared<RunArgs>();
  auto* sub = app.add_subcommand("run", "Run a case into a run directory (metrics.csv, snapshots, checkpoint)");
  sub->add_option("case", args->case_file, "Case file (TOML); every key it leaves out takes its default")->required();
  sub->add_option("--set", args->sets, "Override a case key: dotted.key=value (value read as TOML)")
      ->type_name("KEY=VALUE");
  sub->add_option("--out", args->out, "Run directory (default: runs/<case name>-<UTC time>/)");
  sub->add_flag("--force", args->force, "Replace an existing run directory");
  sub->add_flag("--resume", args->resume, "Continue the run directory's checkpoint (run.duration may grow)");
  sub->add_flag("--quiet", args->quiet, "No progress line");
  sub->footer("Interrupting (Ctrl-C, SIGTERM) writes a checkpoint; --resume continues it bit for bit.");
  return [args] {
    if (args->force && args->resume) throw InputError("--force and --resume exclude each other");
    std::vector<CaseOverride> overrides;
    for (const auto& s : args->sets) overrides.push_back(parse_override(s));
    const Case c = load_case(args->case_file, overrides);
    if (args->resume && args->out.empty()) throw InputError("--resume needs --out DIR, the run to continue");
    const std::string dir = args->out.empty() ? default_run_dir(c) : args->out;
    RunOptions options;
    options.mode = args->resume ? DirectoryMode::resume : args->force ? DirectoryMode::replace : DirectoryMode::fresh;
    options.progress = !args->quiet;
    std::signal(SIGINT, on_signal);
    std::signal(SIGTERM, on_signal);
    const RunStatus status = run_case(c, dir, options);
    if (status == RunStatus::interrupted) {
      std::fprintf(stderr, "cohesim: interrupted; continue with: cohesim run %s --out %s --resume\n",
                   args->case_file.c_str(), dir.c_str());
      return 130;
    }
    std::printf("%s\n", dir.c_str());
    return 0;
  };
}

}  // namespace cohesim::app
