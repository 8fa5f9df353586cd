// Scripts for the desktop app (`cohesim gui --script FILE`): one action a line, run in order, each
// followed by a drawn frame, so a script drives the real window as a user would and screenshots show it.
// `#` starts a comment. Actions:
//   open CASE            load a case file            footage CLIP        load a clip (its .calib.toml beside it)
//   k VALUE              set k (J/m^3) and restart   runs K1 [K2 [K3]]   one to three runs side by side at these k
//   set KEY VALUE        any case key, restart       lesson NAME         a guided preset (what-k-does, ring, drag)
//   temperature 75|80|85 resolution quick|paper     seed N
//   view front|top|3d|slice                          colour uniform|speed|height|cluster|cohesive_force
//   play | pause         step [N]  (N publish intervals of 5 ms simulated, waited for)
//   until T              play until the runs reach T s, then pause
//   scrub T              show the clip at T s since the release (stops following the runs)
//   overlay on|off       the simulated silhouette over the clip
//   frames N             draw N frames
//   fps N [paused]       draw N frames while the runs compute (or paused), print the frame rate
//   screenshot FILE      save the window as PNG, and the panels' places as FILE.panels.json
//   record FILE | stop   a video of the window, one frame per 0.04 s simulated
//   diagnosis FILE       show a diagnosis.json in the Diagnose panel
//   diagnose OUT [ARGS]  diagnose the case against the footage into OUT (cohesim diagnose ARGS), waited for
//   save CASE            write the current case          quit
#pragma once

#include <string>
#include <vector>

namespace cohesim::app::gui {

struct ScriptAction {
  int line = 0;
  std::string verb;
  std::vector<std::string> args;
};

// Reads and checks a script (InputError "FILE:LINE: ..." for an unknown action or a wrong argument count).
std::vector<ScriptAction> read_script(const std::string& path);

}  // namespace cohesim::app::gui
