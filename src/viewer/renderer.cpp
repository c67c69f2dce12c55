#include "renderer.h"

#include <mlsurf/error.h>

#include <epoxy/gl.h>

#include <string>

namespace mlsurf::viewer {

namespace {

const char* colored_vertex_shader = R"(#version 330 core
layout(location = 0) in vec3 position;
layout(location = 1) in vec3 color;
uniform mat4 mvp;
uniform float point_size;
out vec3 v_color;
void main() { gl_Position = mvp * vec4(position, 1.0); gl_PointSize = point_size; v_color = color; }
)";
const char* colored_fragment_shader = R"(#version 330 core
in vec3 v_color;
out vec4 frag;
void main() { frag = vec4(v_color, 1.0); }
)";
// Two-sided headlight shading: a slice or an open Poisson surface shows its back.
const char* mesh_vertex_shader = R"(#version 330 core
layout(location = 0) in vec3 position;
layout(location = 1) in vec3 normal;
uniform mat4 mvp;
uniform mat4 view;
out vec3 v_normal;
void main() { gl_Position = mvp * vec4(position, 1.0); v_normal = mat3(view) * normal; }
)";
const char* mesh_fragment_shader = R"(#version 330 core
in vec3 v_normal;
uniform vec3 color;
out vec4 frag;
void main() {
  vec3 n = normalize(v_normal);
  float front = gl_FrontFacing ? 1.0 : 0.6;
  float light = 0.25 + 0.75 * abs(n.z);
  float highlight = pow(abs(n.z), 40.0) * 0.25;
  frag = vec4(front * (light * color + highlight), 1.0);
}
)";

GLuint compile(GLenum type, const char* source) {
  const GLuint shader = glCreateShader(type);
  glShaderSource(shader, 1, &source, nullptr);
  glCompileShader(shader);
  GLint ok = 0;
  glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    char log[1024];
    glGetShaderInfoLog(shader, sizeof log, nullptr, log);
    throw Error(std::string("viewer: shader compilation failed: ") + log);
  }
  return shader;
}

GLuint link(const char* vertex, const char* fragment) {
  const GLuint program = glCreateProgram();
  const GLuint vs = compile(GL_VERTEX_SHADER, vertex), fs = compile(GL_FRAGMENT_SHADER, fragment);
  glAttachShader(program, vs);
  glAttachShader(program, fs);
  glLinkProgram(program);
  glDeleteShader(vs);
  glDeleteShader(fs);
  GLint ok = 0;
  glGetProgramiv(program, GL_LINK_STATUS, &ok);
  if (!ok) throw Error("viewer: shader program failed to link");
  return program;
}

// A vertex array with two float3 attributes (and optional indices).
struct Buffer_set {
  GLuint vao = 0, attributes[2] = {0, 0}, indices = 0;
  GLsizei count = 0;
  Buffer_set() {
    glGenVertexArrays(1, &vao);
    glGenBuffers(2, attributes);
    glGenBuffers(1, &indices);
  }
  ~Buffer_set() {
    glDeleteBuffers(2, attributes);
    glDeleteBuffers(1, &indices);
    glDeleteVertexArrays(1, &vao);
  }
  void upload(const std::vector<float>& a, const std::vector<float>& b, const std::vector<std::uint32_t>* index) {
    glBindVertexArray(vao);
    const std::vector<float>* data[2] = {&a, &b};
    for (GLuint slot = 0; slot < 2; ++slot) {
      glBindBuffer(GL_ARRAY_BUFFER, attributes[slot]);
      glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(data[slot]->size() * sizeof(float)), data[slot]->data(), GL_STATIC_DRAW);
      glEnableVertexAttribArray(slot);
      glVertexAttribPointer(slot, 3, GL_FLOAT, GL_FALSE, 0, nullptr);
    }
    if (index) {
      glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, indices);
      glBufferData(GL_ELEMENT_ARRAY_BUFFER, GLsizeiptr(index->size() * sizeof(std::uint32_t)), index->data(),
                   GL_STATIC_DRAW);
      count = GLsizei(index->size());
    } else {
      count = GLsizei(a.size() / 3);
    }
    glBindVertexArray(0);
  }
};

}  // namespace

struct Pane_renderer::Gpu {
  GLuint colored = link(colored_vertex_shader, colored_fragment_shader);
  GLuint shaded = link(mesh_vertex_shader, mesh_fragment_shader);
  Buffer_set points, lines, mesh;
  ~Gpu() {
    glDeleteProgram(colored);
    glDeleteProgram(shaded);
  }
};

Pane_renderer::Pane_renderer() : gpu_(std::make_unique<Gpu>()) {}
Pane_renderer::~Pane_renderer() = default;

void Pane_renderer::upload(const Pane_content& content) {
  gpu_->points.upload(content.points.positions, content.points.colors, nullptr);
  gpu_->lines.upload(content.lines.positions, content.lines.colors, nullptr);
  gpu_->mesh.upload(content.mesh.positions, content.mesh.normals, &content.mesh.indices);
}

void clear_frame(int width, int height) {
  glViewport(0, 0, width, height);
  glClearColor(palette::background[0], palette::background[1], palette::background[2], 1);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
}

void Pane_renderer::draw(const Orbit_camera& camera, int width, int height, const Draw_settings& settings) const {
  const Eigen::Matrix4f view = camera.view();
  const Eigen::Matrix4f mvp = camera.projection(double(width) / std::max(height, 1)) * view;
  glEnable(GL_DEPTH_TEST);
  glEnable(GL_PROGRAM_POINT_SIZE);

  if (gpu_->mesh.count > 0) {
    glUseProgram(gpu_->shaded);
    glUniformMatrix4fv(glGetUniformLocation(gpu_->shaded, "mvp"), 1, GL_FALSE, mvp.data());
    glUniformMatrix4fv(glGetUniformLocation(gpu_->shaded, "view"), 1, GL_FALSE, view.data());
    glBindVertexArray(gpu_->mesh.vao);
    glEnable(GL_POLYGON_OFFSET_FILL);
    glPolygonOffset(1, 1);  // the wireframe drawn next stays on top
    glUniform3f(glGetUniformLocation(gpu_->shaded, "color"), 0.78f, 0.72f, 0.62f);
    glDrawElements(GL_TRIANGLES, gpu_->mesh.count, GL_UNSIGNED_INT, nullptr);
    glDisable(GL_POLYGON_OFFSET_FILL);
    if (settings.wireframe) {
      glPolygonMode(GL_FRONT_AND_BACK, GL_LINE);
      glUniform3f(glGetUniformLocation(gpu_->shaded, "color"), 0.1f, 0.1f, 0.1f);
      glDrawElements(GL_TRIANGLES, gpu_->mesh.count, GL_UNSIGNED_INT, nullptr);
      glPolygonMode(GL_FRONT_AND_BACK, GL_FILL);
    }
  }
  glUseProgram(gpu_->colored);
  glUniformMatrix4fv(glGetUniformLocation(gpu_->colored, "mvp"), 1, GL_FALSE, mvp.data());
  glUniform1f(glGetUniformLocation(gpu_->colored, "point_size"), settings.point_size);
  if (gpu_->lines.count > 0) {
    glBindVertexArray(gpu_->lines.vao);
    glDrawArrays(GL_LINES, 0, gpu_->lines.count);
  }
  if (gpu_->points.count > 0) {
    glBindVertexArray(gpu_->points.vao);
    glDrawArrays(GL_POINTS, 0, gpu_->points.count);
  }
  glBindVertexArray(0);
  glUseProgram(0);
}

}  // namespace mlsurf::viewer
