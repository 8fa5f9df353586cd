// The desktop app's guided presets for teaching: each sets up one to three runs side by side (the paper's
// case with a few keys changed), the view and the colouring that show the point, and a short explanation.
#pragma once

#include <string>
#include <vector>

#include "engine/case.hpp"

namespace cohesim::app::gui {

struct LessonRun {
  std::string label;                    // above its view
  std::vector<CaseOverride> overrides;  // on the current case
  std::string model = {};               // "physical" or "as-published": that preset's keys first; "": as it is
};

struct Lesson {
  std::string name;    // for scripts: "what-k-does"
  std::string title;   // "What does k do?"
  std::string text;    // the explanation, a few sentences
  std::string view;    // front | top | 3d | slice
  std::string colour;  // uniform | speed | height | cluster | cohesive_force
  double field_mm;     // height of the field of view (0: the whole tank)
  std::vector<LessonRun> runs;
};

const std::vector<Lesson>& lessons();
const Lesson* find_lesson(const std::string& name);

}  // namespace cohesim::app::gui
