#include "picture.h"

#include "gl_context.h"
#include "renderer.h"

#include <mlsurf/error.h>
#include <mlsurf/io.h>

#include <backends/imgui_impl_opengl3.h>
#include <epoxy/gl.h>
#include <imgui.h>
#include <stb/stb_image.h>
#include <stb/stb_image_write.h>

#include <cmath>
#include <fstream>
#include <iterator>

namespace mlsurf::viewer {

void write_png(const std::string& path, const Image& image) {
  std::string bytes;
  auto append = [](void* context, void* data, int size) {
    static_cast<std::string*>(context)->append(static_cast<const char*>(data), std::size_t(size));
  };
  if (!stbi_write_png_to_func(append, &bytes, image.width, image.height, 3, image.rgb.data(), 3 * image.width))
    throw Error(path + ": cannot encode the PNG image");
  write_file_atomically(path, bytes);
}

Image read_png(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  int width = 0, height = 0, channels = 0;
  unsigned char* pixels = stbi_load_from_memory(reinterpret_cast<const unsigned char*>(bytes.data()),
                                                int(bytes.size()), &width, &height, &channels, 3);
  if (!pixels) throw Error(path + ": not a readable PNG image");
  Image image{width, height, std::vector<unsigned char>(pixels, pixels + std::size_t(width) * height * 3)};
  stbi_image_free(pixels);
  return image;
}

double object_coverage(const Image& image) {
  std::size_t object = 0;
  const std::size_t n = std::size_t(image.width) * std::size_t(image.height);
  for (std::size_t i = 0; i < n; ++i)
    for (int c = 0; c < 3; ++c)
      if (std::abs(int(image.rgb[3 * i + c]) - int(std::lround(255 * palette::background[c]))) > 3) {
        ++object;
        break;
      }
  return n ? double(object) / double(n) : 0;
}

void require_picture_size(int width, int height) {
  if (width < 16 || height < 16 || width > 8192 || height > 8192)
    throw Error("a picture's sides must each be 16..8192 pixels, got " + std::to_string(width) + "x" +
                std::to_string(height));
}

namespace {

// A multisampled framebuffer, resolved into a plain one for reading back.
class Offscreen_target {
 public:
  Offscreen_target(int width, int height) : width_(width), height_(height) {
    glGenFramebuffers(2, framebuffers_);
    glGenRenderbuffers(3, renderbuffers_);
    glBindRenderbuffer(GL_RENDERBUFFER, renderbuffers_[0]);
    glRenderbufferStorageMultisample(GL_RENDERBUFFER, 4, GL_RGB8, width, height);
    glBindRenderbuffer(GL_RENDERBUFFER, renderbuffers_[1]);
    glRenderbufferStorageMultisample(GL_RENDERBUFFER, 4, GL_DEPTH_COMPONENT24, width, height);
    glBindFramebuffer(GL_FRAMEBUFFER, framebuffers_[0]);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, renderbuffers_[0]);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, renderbuffers_[1]);
    require_complete();
    glBindRenderbuffer(GL_RENDERBUFFER, renderbuffers_[2]);
    glRenderbufferStorage(GL_RENDERBUFFER, GL_RGB8, width, height);
    glBindFramebuffer(GL_FRAMEBUFFER, framebuffers_[1]);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, renderbuffers_[2]);
    require_complete();
    glBindFramebuffer(GL_FRAMEBUFFER, framebuffers_[0]);
  }
  ~Offscreen_target() {
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    glDeleteRenderbuffers(3, renderbuffers_);
    glDeleteFramebuffers(2, framebuffers_);
  }

  Image read() const {
    glBindFramebuffer(GL_READ_FRAMEBUFFER, framebuffers_[0]);
    glBindFramebuffer(GL_DRAW_FRAMEBUFFER, framebuffers_[1]);
    glBlitFramebuffer(0, 0, width_, height_, 0, 0, width_, height_, GL_COLOR_BUFFER_BIT, GL_NEAREST);
    glBindFramebuffer(GL_READ_FRAMEBUFFER, framebuffers_[1]);
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    Image image{width_, height_, std::vector<unsigned char>(std::size_t(width_) * height_ * 3)};
    std::vector<unsigned char> rows(image.rgb.size());
    glReadPixels(0, 0, width_, height_, GL_RGB, GL_UNSIGNED_BYTE, rows.data());
    const std::size_t stride = std::size_t(width_) * 3;
    for (int y = 0; y < height_; ++y)  // OpenGL's rows run bottom to top
      std::copy_n(rows.begin() + std::ptrdiff_t(stride * std::size_t(height_ - 1 - y)), stride,
                  image.rgb.begin() + std::ptrdiff_t(stride * std::size_t(y)));
    return image;
  }

 private:
  static void require_complete() {
    if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
      throw Error("viewer: the offscreen framebuffer is incomplete (OpenGL driver without multisampling?)");
  }
  int width_, height_;
  GLuint framebuffers_[2] = {0, 0}, renderbuffers_[3] = {0, 0, 0};
};

// Text over the picture through Dear ImGui's OpenGL back end alone: no
// window back end is needed to draw one frame of text.
void draw_labels(const std::vector<std::string>& labels, const std::vector<Pane_content>& panes, int width,
                 int height) {
  ImGui::CreateContext();
  ImGuiIO& io = ImGui::GetIO();
  io.IniFilename = nullptr;
  io.DisplaySize = ImVec2(float(width), float(height));
  ImGui_ImplOpenGL3_Init("#version 330");
  ImGui_ImplOpenGL3_NewFrame();
  ImGui::NewFrame();
  const float pane_width = float(width) / float(panes.size());
  for (std::size_t i = 0; i < panes.size(); ++i) {
    const ImVec2 corner(float(i) * pane_width + 8, 6);
    if (i < labels.size())
      ImGui::GetForegroundDrawList()->AddText(corner, IM_COL32(235, 235, 235, 255), labels[i].c_str());
    if (!panes[i].note.empty())
      ImGui::GetForegroundDrawList()->AddText(ImVec2(corner.x, corner.y + 16), IM_COL32(255, 200, 120, 255),
                                              panes[i].note.c_str());
  }
  ImGui::Render();
  glViewport(0, 0, width, height);
  ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
  ImGui_ImplOpenGL3_Shutdown();
  ImGui::DestroyContext();
}

}  // namespace

Image render_panes(const std::vector<Pane_content>& panes, const std::vector<std::string>& labels, const Box& box,
                   int width, int height, bool wireframe) {
  require_picture_size(width, height);
  if (panes.empty()) throw Error("nothing to render");
  Gl_context context(64, 64, "mlsurf", false);
  Offscreen_target target(width, height);
  clear_frame(width, height);
  Orbit_camera camera;
  camera.frame(box);
  const int pane_width = width / int(panes.size());
  for (std::size_t i = 0; i < panes.size(); ++i) {
    Pane_renderer renderer;
    renderer.upload(panes[i]);
    glViewport(int(i) * pane_width, 0, pane_width, height);
    Draw_settings settings;
    settings.wireframe = wireframe;
    settings.point_size = std::max(2.0f, float(height) / 300.0f);
    renderer.draw(camera, pane_width, height, settings);
  }
  draw_labels(labels, panes, width, height);
  glFinish();
  return target.read();
}

void write_mesh_picture(const std::string& path, const Triangle_mesh& mesh, const Box& frame, int width,
                        int height) {
  Pane_content content;
  content.mesh = mesh_buffers(mesh);
  write_png(path, render_panes({content}, {}, frame, width, height));
}

}  // namespace mlsurf::viewer
