// `cohesim run CASE.toml [--set key=value]... [--out DIR] [--force] [--resume]`
#include <cstdio>
#include <ctime>
#include <filesystem>

#include "app/cli/commands.hpp"
#include "app/film/view_set.hpp"
#include "engine/case.hpp"
#include "engine/errors.hpp"
#include "engine/run.hpp"
#include "engine/run_manifest.hpp"
#include "engine/simulation.hpp"
#include "render/snapshot.hpp"
#include "video/video_file.hpp"

namespace cohesim::app {
namespace {

struct RunArgs {
  std::string case_file;
  std::vector<std::string> sets;
  std::string out;
  bool force = false, resume = false, quiet = false;
  bool render = false;  // a video of the live state, DIR/render.mp4
  std::string render_views = "front", render_size = "1280x720", render_colour = "uniform";
  double render_fps = 25.0;
};

// `--render`: the live state drawn every 1/fps of simulated time into DIR/render.mp4 (the views side by
// side), without the states being stored. The file appears when the run completes.
class LiveVideo {
 public:
  LiveVideo(const RunArgs& a, const Case& c, const std::string& dir)
      : views_(parse_views(a.render_views), parse_size(a.render_size).first, parse_size(a.render_size).second, {}),
        colour_(parse_colour(a.render_colour)),
        caption_(caption_of(c)),
        path_(dir + "/render.mp4"),
        fps_(a.render_fps) {
    if (!(fps_ > 0) || fps_ > 1000) throw InputError("--render-fps must be in (0, 1000]");
  }
  void frame(const Simulation& sim) {
    render::Scene scene = render::snapshot_of(sim);
    scene.colour = colour_, scene.caption = caption_;
    if (!writer_) writer_ = std::make_unique<video::VideoWriter>(path_, views_.width(), views_.height(), fps_);
    writer_->write(views_.draw(scene).data());
  }
  void finish() {
    if (writer_) writer_->finish();
  }
  double every() const { return 1.0 / fps_; }

 private:
  ViewSet views_;
  render::ColourMode colour_;
  std::string caption_, path_;
  double fps_;
  std::unique_ptr<video::VideoWriter> writer_;
};

std::string default_run_dir(const Case& c) {
  char stamp[32];
  const std::time_t now = std::time(nullptr);
  std::strftime(stamp, sizeof stamp, "%Y%m%dT%H%M%SZ", std::gmtime(&now));
  return "runs/" + c.name + "-" + stamp;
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
  sub->add_flag("--render", args->render, "Also draw the live state into DIR/render.mp4 (no DISPLAY needed)");
  sub->add_option("--render-views", args->render_views, "With --render: front, top, 3d, slice, camera")
      ->capture_default_str();
  sub->add_option("--render-size", args->render_size, "With --render: WIDTHxHEIGHT of each view")
      ->capture_default_str();
  sub->add_option("--render-fps", args->render_fps, "With --render: frames per second of simulated time")
      ->capture_default_str();
  sub->add_option("--render-colour", args->render_colour,
                  "With --render: uniform, speed, height, cluster, cohesive_force")
      ->capture_default_str();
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
    std::unique_ptr<LiveVideo> live;
    if (args->render) {
      live = std::make_unique<LiveVideo>(*args, c, dir);
      options.frame_every = live->every();
      options.on_frame = [&live](const Simulation& sim, double) { live->frame(sim); };
    }
    stop_on_signals();
    const RunStatus status = run_case(c, dir, options);
    if (live && status == RunStatus::completed) {
      live->finish();
      record_in_manifest(dir, {"render.mp4"}, "run --render");
    }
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
