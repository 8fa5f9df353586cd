#include "render/renderer.hpp"

#include <glad/gl.h>

#include <algorithm>
#include <cmath>

namespace cohesim::render {
namespace {

const char* kSphereVertex = R"(#version 330 core
layout(location = 0) in vec2 corner;   // (±1, ±1)
layout(location = 1) in vec3 centre;   // world, m
layout(location = 2) in float radius;  // m
layout(location = 3) in vec3 colour;
uniform mat4 view, projection;
uniform float grow;  // 1 in orthographic views; perspective silhouettes are larger than r at the centre
out vec3 v_position;                   // camera space, on the quad
flat out vec3 v_centre;
flat out float v_radius;
flat out vec3 v_colour;
void main() {
  vec4 c = view * vec4(centre, 1.0);
  v_position = c.xyz + vec3(corner * radius * grow, 0.0);
  v_centre = c.xyz, v_radius = radius, v_colour = colour;
  gl_Position = projection * vec4(v_position, 1.0);
}
)";

// The view ray through this fragment against the sphere: orthographic rays run along −z, perspective
// ones from the eye. Lambert + Blinn-Phong with a light over the viewer's right shoulder.
const char* kSphereFragment = R"(#version 330 core
in vec3 v_position;
flat in vec3 v_centre;
flat in float v_radius;
flat in vec3 v_colour;
uniform mat4 projection;
uniform bool orthographic;
out vec4 frag;
void main() {
  vec3 o = orthographic ? vec3(v_position.xy, v_centre.z + 2.0 * v_radius) : vec3(0.0);
  vec3 d = orthographic ? vec3(0.0, 0.0, -1.0) : normalize(v_position);
  vec3 oc = o - v_centre;
  float b = dot(oc, d), h = b * b - (dot(oc, oc) - v_radius * v_radius);
  if (h < 0.0) discard;
  vec3 hit = o + (-b - sqrt(h)) * d;
  vec3 n = (hit - v_centre) / v_radius;
  vec3 l = normalize(vec3(0.4, 0.6, 1.0));
  float diffuse = max(dot(n, l), 0.0), specular = pow(max(dot(n, normalize(l - d)), 0.0), 40.0);
  frag = vec4(v_colour * (0.35 + 0.65 * diffuse) + vec3(0.25 * specular), 1.0);
  vec4 clip = projection * vec4(hit, 1.0);
  gl_FragDepth = 0.5 * (clip.z / clip.w) + 0.5;
}
)";

const char* kLineVertex = R"(#version 330 core
layout(location = 0) in vec3 position;
uniform mat4 view, projection;
void main() { gl_Position = projection * view * vec4(position, 1.0); }
)";

const char* kLineFragment = R"(#version 330 core
uniform vec3 colour;
out vec4 frag;
void main() { frag = vec4(colour, 1.0); }
)";

void set_matrix(const GlProgram& p, const char* name, const Eigen::Matrix4d& m) {
  const Eigen::Matrix4f f = m.cast<float>();  // column-major, as GL wants it
  glUniformMatrix4fv(p.uniform(name), 1, GL_FALSE, f.data());
}

struct Instance {
  float centre[3], radius, colour[3];
};

}  // namespace

std::vector<Rgb> particle_colours(const Scene& scene, const Style& style, Range* range) {
  const ParticleCloud& p = scene.particles;
  std::vector<double> q;
  switch (scene.colour) {
    case ColourMode::uniform:
      if (range) *range = {};
      return std::vector<Rgb>(p.size(), style.particle);
    case ColourMode::speed:
      for (size_t i = 0; i < p.size(); ++i) q.push_back(i < p.velocity.size() ? norm(p.velocity[i]) : 0.0);
      break;
    case ColourMode::height:
      for (const Vec3& x : p.position) q.push_back(x.z);
      break;
    case ColourMode::cohesive_force:
      q = p.contact_force;
      q.resize(p.size(), 0.0);
      break;
  }
  const Range r = range_of(q);
  if (range) *range = r;
  std::vector<Rgb> c(p.size());
  for (size_t i = 0; i < p.size(); ++i) c[i] = colour_at(r.hi > r.lo ? (q[i] - r.lo) / (r.hi - r.lo) : 0.5);
  return c;
}

Renderer::Renderer()
    : spheres_(std::make_unique<GlProgram>(kSphereVertex, kSphereFragment)),
      lines_(std::make_unique<GlProgram>(kLineVertex, kLineFragment)) {
  glGenVertexArrays(1, &vao_);
  glBindVertexArray(vao_);
  const float corners[] = {-1, -1, 1, -1, -1, 1, 1, 1};
  glGenBuffers(1, &quad_);
  glBindBuffer(GL_ARRAY_BUFFER, quad_);
  glBufferData(GL_ARRAY_BUFFER, sizeof corners, corners, GL_STATIC_DRAW);
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 2, GL_FLOAT, GL_FALSE, 0, nullptr);
  glGenBuffers(1, &instances_);
  glBindBuffer(GL_ARRAY_BUFFER, instances_);
  const auto stride = GLsizei(sizeof(Instance));
  glEnableVertexAttribArray(1);
  glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, stride, reinterpret_cast<void*>(offsetof(Instance, centre)));
  glEnableVertexAttribArray(2);
  glVertexAttribPointer(2, 1, GL_FLOAT, GL_FALSE, stride, reinterpret_cast<void*>(offsetof(Instance, radius)));
  glEnableVertexAttribArray(3);
  glVertexAttribPointer(3, 3, GL_FLOAT, GL_FALSE, stride, reinterpret_cast<void*>(offsetof(Instance, colour)));
  for (GLuint a = 1; a <= 3; ++a) glVertexAttribDivisor(a, 1);

  glGenVertexArrays(1, &line_vao_);
  glBindVertexArray(line_vao_);
  glGenBuffers(1, &line_vbo_);
  glBindBuffer(GL_ARRAY_BUFFER, line_vbo_);
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 0, nullptr);
  glBindVertexArray(0);
}

Renderer::~Renderer() {
  const GLuint buffers[] = {quad_, instances_, line_vbo_};
  glDeleteBuffers(3, buffers);
  const GLuint arrays[] = {vao_, line_vao_};
  glDeleteVertexArrays(2, arrays);
}

void Renderer::draw(const Scene& scene, const Camera& camera, const Style& style) {
  glViewport(0, 0, camera.width, camera.height);
  glClearColor(style.background[0], style.background[1], style.background[2], 1.0f);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  glEnable(GL_DEPTH_TEST);
  if (style.tank) draw_tank(scene, camera, style);
  draw_particles(scene, camera, style);
  glFinish();
}

void Renderer::draw_particles(const Scene& scene, const Camera& camera, const Style& style) {
  const ParticleCloud& p = scene.particles;
  if (p.size() == 0) return;
  const std::vector<Rgb> colours = particle_colours(scene, style);
  std::vector<Instance> data(p.size());
  for (size_t i = 0; i < p.size(); ++i)
    data[i] = {{float(p.position[i].x), float(p.position[i].y), float(p.position[i].z)},
               float(p.radius[i]),
               {colours[i][0], colours[i][1], colours[i][2]}};
  glUseProgram(spheres_->id());
  set_matrix(*spheres_, "view", camera.view);
  set_matrix(*spheres_, "projection", camera.projection);
  glUniform1f(spheres_->uniform("grow"), camera.orthographic ? 1.0f : 1.5f);
  glUniform1i(spheres_->uniform("orthographic"), camera.orthographic ? 1 : 0);
  glBindVertexArray(vao_);
  glBindBuffer(GL_ARRAY_BUFFER, instances_);
  glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(data.size() * sizeof(Instance)), data.data(), GL_STREAM_DRAW);
  glDrawArraysInstanced(GL_TRIANGLE_STRIP, 0, 4, GLsizei(data.size()));
  glBindVertexArray(0);
}

void Renderer::draw_tank(const Scene& scene, const Camera& camera, const Style& style) {
  const float x = float(scene.box.x), y = float(scene.box.y), z = float(scene.box.z);
  const float c[8][3] = {{0, 0, 0}, {x, 0, 0}, {x, y, 0}, {0, y, 0}, {0, 0, z}, {x, 0, z}, {x, y, z}, {0, y, z}};
  const int edges[12][2] = {{0, 1}, {1, 2}, {2, 3}, {3, 0}, {4, 5}, {5, 6}, {6, 7}, {7, 4}, {0, 4}, {1, 5}, {2, 6}, {3, 7}};
  std::vector<float> v;
  for (const auto& e : edges)
    for (int end : e) v.insert(v.end(), c[end], c[end] + 3);
  glUseProgram(lines_->id());
  set_matrix(*lines_, "view", camera.view);
  set_matrix(*lines_, "projection", camera.projection);
  glUniform3f(lines_->uniform("colour"), style.outline[0], style.outline[1], style.outline[2]);
  glBindVertexArray(line_vao_);
  glBindBuffer(GL_ARRAY_BUFFER, line_vbo_);
  glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(v.size() * sizeof(float)), v.data(), GL_STREAM_DRAW);
  glDrawArrays(GL_LINES, 0, GLsizei(v.size() / 3));
  glBindVertexArray(0);
}

}  // namespace cohesim::render
