// A linked GLSL program, built from vertex and fragment sources; errors carry the compiler's log.
#pragma once

#include <string>

namespace cohesim::render {

class GlProgram {
 public:
  GlProgram(const char* vertex_source, const char* fragment_source);
  ~GlProgram();
  GlProgram(const GlProgram&) = delete;
  GlProgram& operator=(const GlProgram&) = delete;
  unsigned id() const { return id_; }
  int uniform(const char* name) const;

 private:
  unsigned id_ = 0;
};

}  // namespace cohesim::render
