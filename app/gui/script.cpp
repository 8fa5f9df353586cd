#include "app/gui/script.hpp"

#include <fstream>
#include <map>
#include <sstream>

#include "engine/errors.hpp"

namespace cohesim::app::gui {

std::vector<ScriptAction> read_script(const std::string& path) {
  // verb → {fewest, most} arguments
  static const std::map<std::string, std::pair<size_t, size_t>> kArity = {
      {"open", {1, 1}},      {"footage", {1, 1}},     {"k", {1, 1}},          {"runs", {1, 3}}, {"set", {2, 2}},
      {"lesson", {1, 1}},    {"temperature", {1, 1}}, {"resolution", {1, 1}}, {"seed", {1, 1}}, {"view", {1, 1}},
      {"colour", {1, 1}},    {"play", {0, 0}},        {"pause", {0, 0}},      {"step", {0, 1}}, {"until", {1, 1}},
      {"scrub", {1, 1}},     {"overlay", {1, 1}},     {"frames", {1, 1}},     {"fps", {1, 2}},  {"screenshot", {1, 1}},
      {"record", {1, 1}},    {"stop", {0, 0}},        {"save", {1, 1}},       {"quit", {0, 0}}, {"diagnosis", {1, 1}},
      {"diagnose", {1, 20}}, {"model", {1, 1}},
  };
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot read the script");
  std::vector<ScriptAction> actions;
  std::string text;
  for (int line = 1; std::getline(in, text); ++line) {
    if (const auto hash = text.find('#'); hash != std::string::npos) text.erase(hash);
    std::istringstream words(text);
    ScriptAction a;
    a.line = line;
    if (!(words >> a.verb)) continue;
    for (std::string w; words >> w;) a.args.push_back(w);
    const auto it = kArity.find(a.verb);
    if (it == kArity.end()) throw InputError(path + ":" + std::to_string(line) + ": unknown action '" + a.verb + "'");
    const auto [lo, hi] = it->second;
    if (a.args.size() < lo || a.args.size() > hi)
      throw InputError(path + ":" + std::to_string(line) + ": '" + a.verb + "' takes " +
                       (lo == hi ? std::to_string(lo) : std::to_string(lo) + " to " + std::to_string(hi)) +
                       " argument(s), got " + std::to_string(a.args.size()));
    actions.push_back(std::move(a));
  }
  return actions;
}

}  // namespace cohesim::app::gui
