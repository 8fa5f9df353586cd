// What the caller of a workflow (the command line, the desktop app, a test) controls while it runs: a stop it
// may ask for, and where the lines of its progress go.
#pragma once

#include <functional>
#include <string>

#include "app/study/ensemble.hpp"
#include "engine/stop_request.hpp"

namespace cohesim::app {

struct WorkflowControl {
  // Asked: the runs under way checkpoint, no new one starts, and the workflow throws Interrupted; the
  // finished runs stay in the cache, so the same call later resumes.
  StopToken stop;
  std::function<void(const std::string&)> log;  // one line per ensemble event (nullptr: stderr)

  // The ensemble options with this control's stop and log.
  EnsembleOptions applied_to(EnsembleOptions eo) const {
    eo.stop = stop, eo.log = log;
    return eo;
  }
};

}  // namespace cohesim::app
