// The desktop app's Diagnose panel: a gap diagnosis (`cohesim diagnose`, app/film/diagnosis_report.hpp) of the
// case against the loaded footage, shown as
//   - the residual map: each observable's standardised residual before and after the leading candidate,
//     one coloured cell each (blue below the prediction, red above, white inside the noise), and for a clip
//     the image of where the silhouettes differ;
//   - the ranked effects: strength and interval, gap reduction, the criterion, whether it explains the gap;
//   - the before/after curves of each metric: measured, the prediction at k alone, with the leading effect.
// A diagnosis runs in this process on a worker thread (app/workflows/diagnose.hpp), so that the window keeps
// drawing; Cancel stops it as SIGTERM stops `cohesim diagnose`, its finished runs kept in the run cache, so
// that a second diagnosis against the same case is quick. One made before is opened from its diagnosis.json.
#pragma once

#include <atomic>
#include <mutex>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>

#include "render/render_target.hpp"

namespace cohesim::app::gui {

class DiagnosePanel {
 public:
  DiagnosePanel() = default;
  ~DiagnosePanel();  // cancels a running diagnosis (its finished runs stay in the cache)
  DiagnosePanel(const DiagnosePanel&) = delete;
  DiagnosePanel& operator=(const DiagnosePanel&) = delete;

  // Shows a diagnosis.json (InputError naming the file and what is wrong with it).
  void open(const std::string& diagnosis_json);
  // Starts the diagnosis `cohesim diagnose CASE --against AGAINST --out OUT ARGS` would make (InputError for
  // bad options, or when one is running).
  void start(const std::string& case_file, const std::string& against, const std::string& out, const std::string& args);
  // The options ARGS checked as start() takes them, before anything is written (InputError). The panel shows a
  // diagnosis.json, so it refuses --power: a power table alone is the command line's, and every report has one.
  static void check(const std::string& args);
  // Asks a running diagnosis to stop: its runs under way checkpoint, and it ends as cancelled.
  void cancel();
  // Waits for a running diagnosis and opens its result (InputError when it failed or was cancelled).
  void wait();
  bool running() const;
  bool empty() const { return d_.is_null() && !running(); }
  // One line: the verdict and the leading candidate, or the running diagnosis's last line.
  std::string summary() const;
  // The panel's contents, inside a window the caller has begun.
  void draw();

 private:
  void finish_if_done();

  nlohmann::json d_;
  std::string file_;
  render::Texture map_;
  bool has_map_ = false;

  mutable std::mutex mutex_;  // guards the fields below, shared with the worker
  std::thread worker_;
  bool busy_ = false, done_ = false;
  std::string failure_;  // why the last diagnosis did not finish ("" when it did)
  std::string last_line_, result_;
  std::atomic<bool> cancel_{false};
};

}  // namespace cohesim::app::gui
