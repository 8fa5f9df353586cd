#include "render/renderer.hpp"

#include <glad/gl.h>

#include "engine/clusters.hpp"
#include "render/figure.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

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
  // h = r² − (distance from the centre to the ray)², from the ray's perpendicular: b² − |oc|² would cancel
  // in single precision when the eye is far (|oc|² ~ 0.25 m² against r² ~ 1e-8 m² at 0.5 m).
  float b = dot(oc, d);
  vec3 perp = oc - b * d;
  float h = v_radius * v_radius - dot(perp, perp);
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

const char* kTexturedVertex = R"(#version 330 core
layout(location = 0) in vec3 position;
layout(location = 1) in vec2 uv;
uniform mat4 view, projection;
out vec2 v_uv;
void main() { v_uv = uv; gl_Position = projection * view * vec4(position, 1.0); }
)";

const char* kTexturedFragment = R"(#version 330 core
in vec2 v_uv;
uniform sampler2D image;
out vec4 frag;
void main() { frag = vec4(texture(image, v_uv).rgb, 1.0); }
)";

// A quad in pixel coordinates (origin top-left) with texture coordinates.
const char* kScreenVertex = R"(#version 330 core
layout(location = 0) in vec3 position;  // pixel x, y (z unused)
layout(location = 1) in vec2 uv;
uniform vec2 size;
out vec2 v_uv;
void main() { v_uv = uv; gl_Position = vec4(2.0 * position.x / size.x - 1.0, 1.0 - 2.0 * position.y / size.y, 0.0, 1.0); }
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
      q = p.cohesive_force;
      q.resize(p.size(), 0.0);
      break;
    case ColourMode::cluster: {
      // The largest cluster (the blob) in the particle colour, the fragments in a cycle of distinct
      // colours, lone particles light grey. The "range" is the number of clusters.
      static const Rgb kCycle[8] = {{0.89f, 0.10f, 0.11f}, {0.22f, 0.49f, 0.72f}, {0.30f, 0.69f, 0.29f},
                                    {0.60f, 0.31f, 0.64f}, {1.00f, 0.50f, 0.00f}, {0.65f, 0.34f, 0.16f},
                                    {0.97f, 0.51f, 0.75f}, {0.10f, 0.60f, 0.60f}};
      const std::vector<int> label = cluster_labels(p.position, p.radius);
      std::vector<size_t> size;
      for (int l : label) {
        if (size_t(l) >= size.size()) size.resize(size_t(l) + 1, 0);
        ++size[size_t(l)];
      }
      if (range) *range = {0.0, double(size.size())};
      std::vector<Rgb> c(p.size());
      for (size_t i = 0; i < p.size(); ++i) {
        const int l = label[i];
        c[i] = l == 0 ? style.particle : size[size_t(l)] == 1 ? Rgb{0.75f, 0.75f, 0.75f} : kCycle[size_t(l - 1) % 8];
      }
      return c;
    }
  }
  const Range r = style.value_range.hi > style.value_range.lo ? style.value_range : range_of(q);
  if (range) *range = r;
  std::vector<Rgb> c(p.size());
  for (size_t i = 0; i < p.size(); ++i) c[i] = colour_at(r.hi > r.lo ? (q[i] - r.lo) / (r.hi - r.lo) : 0.5);
  return c;
}

std::vector<double> slice_speeds(const LiquidSlice& s) {
  std::vector<double> v(s.velocity.size());
  for (size_t i = 0; i < v.size(); ++i) v[i] = norm(s.velocity[i]);
  return v;
}

Renderer::Renderer()
    : spheres_(std::make_unique<GlProgram>(kSphereVertex, kSphereFragment)),
      lines_(std::make_unique<GlProgram>(kLineVertex, kLineFragment)),
      textured_(std::make_unique<GlProgram>(kTexturedVertex, kTexturedFragment)),
      screen_(std::make_unique<GlProgram>(kScreenVertex, kTexturedFragment)),
      overlay_(std::make_unique<Overlay>()) {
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

  glGenVertexArrays(1, &tex_vao_);
  glBindVertexArray(tex_vao_);
  glGenBuffers(1, &tex_vbo_);
  glBindBuffer(GL_ARRAY_BUFFER, tex_vbo_);
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 5 * sizeof(float), nullptr);
  glEnableVertexAttribArray(1);
  glVertexAttribPointer(1, 2, GL_FLOAT, GL_FALSE, 5 * sizeof(float), reinterpret_cast<void*>(3 * sizeof(float)));
  glBindVertexArray(0);
  glGenTextures(1, &texture_);
  glGenTextures(1, &image_texture_);
}

Renderer::~Renderer() {
  const GLuint buffers[] = {quad_, instances_, line_vbo_, tex_vbo_};
  glDeleteBuffers(4, buffers);
  const GLuint arrays[] = {vao_, line_vao_, tex_vao_};
  glDeleteVertexArrays(3, arrays);
  glDeleteTextures(1, &texture_);
  glDeleteTextures(1, &image_texture_);
}

void Renderer::draw_image(const Image& image, float x0, float y0, float x1, float y1, int width, int height,
                          bool linear) {
  if (image.width <= 0 || image.height <= 0) return;
  glBindTexture(GL_TEXTURE_2D, image_texture_);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  glTexImage2D(GL_TEXTURE_2D, 0, GL_RGB8, image.width, image.height, 0, GL_RGB, GL_UNSIGNED_BYTE, image.rgb.data());
  const GLint filter = linear ? GL_LINEAR : GL_NEAREST;
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, filter);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, filter);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  // The image's rows run top to bottom, so its first row (v = 0) goes to the top edge y0.
  const float quad[] = {x0, y0, 0, 0, 0, x1, y0, 0, 1, 0, x0, y1, 0, 0, 1, x1, y1, 0, 1, 1};
  glViewport(0, 0, width, height);
  glDisable(GL_DEPTH_TEST);
  glUseProgram(screen_->id());
  glUniform2f(screen_->uniform("size"), float(width), float(height));
  glUniform1i(screen_->uniform("image"), 0);
  glActiveTexture(GL_TEXTURE0);
  glBindVertexArray(tex_vao_);
  glBindBuffer(GL_ARRAY_BUFFER, tex_vbo_);
  glBufferData(GL_ARRAY_BUFFER, sizeof quad, quad, GL_STREAM_DRAW);
  glDrawArrays(GL_TRIANGLE_STRIP, 0, 4);
  glBindVertexArray(0);
  glEnable(GL_DEPTH_TEST);
}

void Renderer::draw(const Scene& scene, const Camera& camera, const Style& style) {
  glViewport(0, 0, camera.width, camera.height);
  glClearColor(style.background[0], style.background[1], style.background[2], 1.0f);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  glEnable(GL_DEPTH_TEST);
  // The slice under everything (the paper's Fig. 9 draws the particles over the liquid).
  if (scene.slice) draw_slice(*scene.slice, camera, style);
  if (style.tank) draw_tank(scene, camera, style);
  draw_particles(scene, camera, style);
  if (style.annotations) draw_annotations(scene, camera, style);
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
  const int edges[12][2] = {{0, 1}, {1, 2}, {2, 3}, {3, 0}, {4, 5}, {5, 6},
                            {6, 7}, {7, 4}, {0, 4}, {1, 5}, {2, 6}, {3, 7}};
  std::vector<float> v;
  for (const auto& e : edges)
    for (int end : e) v.insert(v.end(), c[end], c[end] + 3);
  draw_lines(v, camera, style.outline);
}

void Renderer::draw_lines(const std::vector<float>& xyz, const Camera& camera, const Rgb& colour) {
  if (xyz.empty()) return;
  glUseProgram(lines_->id());
  set_matrix(*lines_, "view", camera.view);
  set_matrix(*lines_, "projection", camera.projection);
  glUniform3f(lines_->uniform("colour"), colour[0], colour[1], colour[2]);
  glBindVertexArray(line_vao_);
  glBindBuffer(GL_ARRAY_BUFFER, line_vbo_);
  glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(xyz.size() * sizeof(float)), xyz.data(), GL_STREAM_DRAW);
  glDrawArrays(GL_LINES, 0, GLsizei(xyz.size() / 3));
  glBindVertexArray(0);
}

void Renderer::draw_slice(const LiquidSlice& s, const Camera& camera, const Style& style) {
  if (s.nx <= 0 || s.nz <= 0 || s.velocity.size() != size_t(s.nx) * size_t(s.nz)) return;
  // |u| through the colour map, one texel a cell (nearest: the cells stay visible), rows bottom up.
  const std::vector<double> speed = slice_speeds(s);
  const Range r = style.value_range.hi > style.value_range.lo ? style.value_range : range_of(speed);
  std::vector<uint8_t> texels(speed.size() * 3);
  for (size_t i = 0; i < speed.size(); ++i) {
    const Rgb c = colour_at(r.hi > r.lo ? (speed[i] - r.lo) / (r.hi - r.lo) : 0.0);  // clamped to [0, 1]
    for (size_t a = 0; a < 3; ++a) texels[3 * i + a] = uint8_t(std::lround(255.0f * c[a]));
  }
  glBindTexture(GL_TEXTURE_2D, texture_);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  glTexImage2D(GL_TEXTURE_2D, 0, GL_RGB8, s.nx, s.nz, 0, GL_RGB, GL_UNSIGNED_BYTE, texels.data());
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  const float x0 = float(s.origin.x), x1 = float(s.origin.x + s.nx * s.dx), y = float(s.origin.y),
              z0 = float(s.origin.z), z1 = float(s.origin.z + s.nz * s.dz);
  const float quad[] = {x0, y, z0, 0, 0, x1, y, z0, 1, 0, x0, y, z1, 0, 1, x1, y, z1, 1, 1};
  glUseProgram(textured_->id());
  set_matrix(*textured_, "view", camera.view);
  set_matrix(*textured_, "projection", camera.projection);
  glUniform1i(textured_->uniform("image"), 0);
  glActiveTexture(GL_TEXTURE0);
  glBindVertexArray(tex_vao_);
  glBindBuffer(GL_ARRAY_BUFFER, tex_vbo_);
  glBufferData(GL_ARRAY_BUFFER, sizeof quad, quad, GL_STREAM_DRAW);
  glDepthMask(GL_FALSE);  // under the particles, whichever side of the plane they are
  glDrawArrays(GL_TRIANGLE_STRIP, 0, 4);
  // Arrows (u_x, u_z) from the centres of every `step`-th cell, the fastest as long as `step` cells.
  if (style.arrows_across > 0 && r.hi > 0.0) {
    const int step = std::max(1, s.nx / style.arrows_across);
    const double scale = step * std::min(s.dx, s.dz) / r.hi;
    std::vector<float> v;
    for (int k = step / 2; k < s.nz; k += step)
      for (int i = step / 2; i < s.nx; i += step) {
        const Vec3& u = s.at(i, k);
        const double ax = s.origin.x + (i + 0.5) * s.dx, az = s.origin.z + (k + 0.5) * s.dz;
        const double bx = ax + u.x * scale, bz = az + u.z * scale;
        const double hx = (ax - bx) * 0.3, hz = (az - bz) * 0.3;  // the head: two strokes back at ±30°
        const double c30 = 0.866, s30 = 0.5;
        const float pts[] = {float(ax), y,
                             float(az), float(bx),
                             y,         float(bz),
                             float(bx), y,
                             float(bz), float(bx + c30 * hx - s30 * hz),
                             y,         float(bz + s30 * hx + c30 * hz),
                             float(bx), y,
                             float(bz), float(bx + c30 * hx + s30 * hz),
                             y,         float(bz - s30 * hx + c30 * hz)};
        if (u.x * u.x + u.z * u.z > 1e-4 * r.hi * r.hi) v.insert(v.end(), pts, pts + 18);
      }
    draw_lines(v, camera, style.ink);
  }
  glDepthMask(GL_TRUE);
  glBindVertexArray(0);
}

void Renderer::legend(const Range& r, const std::string& label, const Camera& camera, const Style& style) {
  const float h = float(camera.height), w = float(camera.width);
  const float text = std::max(10.0f, 0.022f * h);
  const float x1 = w - 0.03f * w, x0 = x1 - std::max(8.0f, 0.015f * w);
  draw_colour_bar(*overlay_, x0, x1, 0.12f * h, 0.6f * h, r, label, text, style.ink);
}

void Renderer::draw_annotations(const Scene& scene, const Camera& camera, const Style& style) {
  const float h = float(camera.height), w = float(camera.width);
  const float text = std::max(10.0f, 0.028f * h);
  char caption[160];
  std::snprintf(caption, sizeof caption, "t = %.2f s%s%s", scene.time, scene.caption.empty() ? "" : "   ",
                scene.caption.c_str());
  overlay_->text(0.02f * w, 0.02f * h, caption, text, style.ink);
  // A 10 mm scale bar where the scale is the same everywhere (orthographic views).
  if (camera.orthographic) {
    const float px = float(0.01 * camera.pixels_per_metre(scene.box * 0.5));
    const float x0 = 0.02f * w, y = h - 0.04f * h;
    overlay_->rect(x0, y - 2, x0 + px, y + 2, style.ink);
    overlay_->text(x0, y - 1.5f * text, "10 mm", text, style.ink);
  }
  if (scene.slice) {
    legend(style.value_range.hi > style.value_range.lo ? style.value_range : range_of(slice_speeds(*scene.slice)),
           "|u| (m/s)", camera, style);
  } else if (scene.colour != ColourMode::uniform && scene.colour != ColourMode::cluster) {
    Range r;
    particle_colours(scene, style, &r);
    const char* label = scene.colour == ColourMode::speed    ? "|v| (m/s)"
                        : scene.colour == ColourMode::height ? "z (m)"
                                                             : "F_coh (N)";
    legend(r, label, camera, style);
  }
  overlay_->flush(camera.width, camera.height);
}

}  // namespace cohesim::render
