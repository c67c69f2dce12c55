#include "viewer_app.h"

#include "background_worker.h"
#include "gl_context.h"
#include "picture.h"
#include "renderer.h"

#include <mlsurf/error.h>
#include <mlsurf/io.h>

#include <epoxy/gl.h>
#include <GLFW/glfw3.h>
#include <backends/imgui_impl_glfw.h>
#include <backends/imgui_impl_opengl3.h>
#include <imgui.h>

#include <array>
#include <cstdio>
#include <memory>
#include <optional>

namespace mlsurf::viewer {

namespace {

const char* method_labels[] = {"auto", "constraint", "normal", "imls", "rimls", "apss", "rbf", "csrbf", "mpu", "poisson"};
constexpr int method_count = 10;

int method_index(const std::string& label) {
  for (int i = 0; i < method_count; ++i)
    if (label == method_labels[i]) return i;
  return 0;
}

Pipeline_parameters with_method(Pipeline_parameters parameters, const std::string& method) {
  parameters.set_method(method);
  return parameters;
}

// The side's box: the input points, so both panes frame alike.
Box input_box(const Point_cloud& cloud) { return bounding_box(cloud.points); }

// What a pane shows, in a line: "constraint MLS: 12345 triangles, genus 0".
std::string pane_label(const Pipeline_result& result, const View_settings& view) {
  std::string label = result.method == "poisson" ? "CGAL Poisson"
                      : result.function ? std::string(Mls_options::method_name(result.function->options().method)) + " MLS"
                                        : result.method + " MLS";
  switch (view.view) {
    case View::points:
      if (result.cloud) label = std::to_string(result.cloud->size()) + " points";
      break;
    case View::constraints:
      if (result.function)
        label += ": " + std::to_string(result.function->site_count()) + " constraints";
      break;
    case View::grid: {
      char slice[96] = "";
      if (view.slice.enabled) std::snprintf(slice, sizeof slice, " at %c = %.2f", "ijk"[view.slice.axis], view.slice.position);
      label += std::string(": f") + slice;
      break;
    }
    case View::mesh:
      if (result.mesh) {
        label += ": " + std::to_string(result.mesh->triangles.size()) + " triangles";
        const int genus = result.report.topology.genus();
        if (genus >= 0) label += ", genus " + std::to_string(genus);
      }
      break;
  }
  return label;
}

// One pane: a pipeline on its own thread, its newest result and its GPU buffers.
struct Pane {
  std::unique_ptr<Background_worker> worker;
  std::optional<Pipeline_parameters> requested;
  std::optional<Pipeline_result> result;
  std::unique_ptr<Pane_renderer> renderer;
  std::string note;
  bool dirty = true;  // the GPU buffers lag behind result or view

  void request(const Pipeline_parameters& parameters) {
    if (requested && first_changed_stage(*requested, parameters) == stage_count) return;
    requested = parameters;
    worker->request(parameters);
  }
  void poll() {
    if (auto fresh = worker->take_result()) {
      result = std::move(fresh);
      dirty = true;
    }
  }
  void refresh(const View_settings& view) {
    if (!dirty || !result) return;
    const Pane_content content = build_pane_content(*result, view);
    note = content.note;
    renderer->upload(content);
    dirty = false;
  }
};

class Viewer_app {
 public:
  explicit Viewer_app(const Viewer_options& options)
      : options_(options),
        context_(options.width, options.height, "mlsurf view", true),
        parameters_(options.parameters),
        view_(options.view),
        wireframe_(options.wireframe),
        second_method_(options.second_method.empty() ? 5 : method_index(options.second_method)),
        side_by_side_(!options.second_method.empty()) {
    std::snprintf(path_, sizeof path_, "%s", options.input.c_str());
    std::snprintf(export_path_, sizeof export_path_, "mesh.ply");
    glfwSetWindowUserPointer(context_.window(), this);
    glfwSetDropCallback(context_.window(), [](GLFWwindow* window, int count, const char** paths) {
      if (count > 0) static_cast<Viewer_app*>(glfwGetWindowUserPointer(window))->dropped_ = paths[0];
    });
    // A callback, not polling: a quick tap is pressed and released within one
    // frame. Installed before ImGui's, which chains to it.
    glfwSetKeyCallback(context_.window(), [](GLFWwindow* window, int key, int, int action, int) {
      if (action != GLFW_PRESS || ImGui::GetIO().WantCaptureKeyboard) return;
      auto* app = static_cast<Viewer_app*>(glfwGetWindowUserPointer(window));
      if (key >= GLFW_KEY_1 && key <= GLFW_KEY_4) app->pending_view_ = key - GLFW_KEY_0;
      if (key == GLFW_KEY_R) app->camera_.frame(app->box_);
    });
    IMGUI_CHECKVERSION();
    ImGui::CreateContext();
    ImGui::GetIO().IniFilename = nullptr;  // no imgui.ini left in the user's directory
    ImGui::StyleColorsDark();
    ImGui_ImplGlfw_InitForOpenGL(context_.window(), true);
    ImGui_ImplOpenGL3_Init("#version 330");
    for (Pane& pane : panes_) pane.renderer = std::make_unique<Pane_renderer>();
    load(options.input);
  }

  ~Viewer_app() {
    for (Pane& pane : panes_) pane.worker.reset();  // joins before the GL objects go
    for (Pane& pane : panes_) pane.renderer.reset();
    ImGui_ImplOpenGL3_Shutdown();
    ImGui_ImplGlfw_Shutdown();
    ImGui::DestroyContext();
  }

  void run() {
    GLFWwindow* window = context_.window();
    while (!glfwWindowShouldClose(window)) {
      glfwPollEvents();
      if (!dropped_.empty()) {
        std::snprintf(path_, sizeof path_, "%s", dropped_.c_str());
        load(dropped_);
        dropped_.clear();
      }
      ImGui_ImplOpenGL3_NewFrame();
      ImGui_ImplGlfw_NewFrame();
      ImGui::NewFrame();
      handle_input();
      draw_panel();
      request_work();
      int width = 0, height = 0;
      glfwGetFramebufferSize(window, &width, &height);
      draw_scene(width, height);
      ImGui::Render();
      ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
      glfwSwapBuffers(window);
    }
  }

 private:
  void load(const std::string& input) {
    try {
      Point_cloud cloud = options_.load(input);
      box_ = input_box(cloud);
      camera_.frame(box_);
      for (Pane& pane : panes_) {
        pane.worker.reset();
        pane.worker = std::make_unique<Background_worker>(cloud);
        pane.requested.reset();
        pane.result.reset();
        pane.dirty = true;
      }
      input_ = input;
      load_error_.clear();
    } catch (const std::exception& e) {
      load_error_ = e.what();
    }
  }

  int pane_count() const { return side_by_side_ ? 2 : 1; }

  void request_work() {
    if (!panes_[0].worker) return;
    panes_[0].request(parameters_);
    if (side_by_side_) panes_[1].request(with_method(parameters_, method_labels[second_method_]));
    for (int i = 0; i < pane_count(); ++i) panes_[i].poll();
  }

  void set_view(View view) {
    if (view_.view == view) return;
    view_.view = view;
    for (Pane& pane : panes_) pane.dirty = true;
  }

  void handle_input() {
    GLFWwindow* window = context_.window();
    const ImGuiIO& io = ImGui::GetIO();
    if (pending_view_) set_view(View(pending_view_));
    pending_view_ = 0;
    double x = 0, y = 0;
    glfwGetCursorPos(window, &x, &y);
    if (!io.WantCaptureMouse) {
      int window_height = 1;
      glfwGetWindowSize(window, nullptr, &window_height);
      if (glfwGetMouseButton(window, GLFW_MOUSE_BUTTON_LEFT) == GLFW_PRESS) camera_.rotate(x - mouse_[0], y - mouse_[1]);
      if (glfwGetMouseButton(window, GLFW_MOUSE_BUTTON_RIGHT) == GLFW_PRESS)
        camera_.pan(x - mouse_[0], y - mouse_[1], window_height);
      if (io.MouseWheel != 0) camera_.zoom(io.MouseWheel);
    }
    mouse_ = {x, y};
  }

  void draw_scene(int width, int height) {
    clear_frame(width, height);
    // The panes share what the panel leaves free, in framebuffer pixels.
    const float scale = ImGui::GetIO().DisplayFramebufferScale.x > 0 ? ImGui::GetIO().DisplayFramebufferScale.x : 1;
    const int left = std::min(int(panel_width * scale), width / 2);
    const int pane_width = (width - left) / pane_count();
    Draw_settings settings;
    settings.wireframe = wireframe_;
    settings.point_size = point_size_;
    for (int i = 0; i < pane_count(); ++i) {
      Pane& pane = panes_[i];
      pane.refresh(view_);
      glViewport(left + i * pane_width, 0, pane_width, height);
      pane.renderer->draw(camera_, pane_width, height, settings);
      // The pane's label and note, in window coordinates.
      const ImVec2 corner(float(left + i * pane_width) / scale + 10.0f, 10.0f);
      std::string label = pane.result ? pane_label(*pane.result, view_) : "";
      if (pane.worker && pane.worker->busy()) label += "  [" + pane.worker->progress_text() + "]";
      ImGui::GetForegroundDrawList()->AddText(corner, IM_COL32(255, 255, 255, 255), label.c_str());
      if (!pane.note.empty() && !(pane.worker && pane.worker->busy()))
        ImGui::GetForegroundDrawList()->AddText(ImVec2(corner.x, corner.y + 18), IM_COL32(255, 200, 120, 255),
                                                pane.note.c_str());
    }
  }

  void draw_panel() {
    ImGui::SetNextWindowPos(ImVec2(0, 0), ImGuiCond_Always);
    ImGui::SetNextWindowSize(ImVec2(panel_width, ImGui::GetIO().DisplaySize.y), ImGuiCond_Always);
    ImGui::Begin("mlsurf", nullptr, ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize);
    input_section();
    view_section();
    method_section();
    grid_section();
    normals_section();
    report_section();
    export_section();
    ImGui::End();
  }

  void input_section() {
    ImGui::InputText("input", path_, sizeof path_);
    ImGui::SameLine();
    if (ImGui::Button("load")) load(path_);
    ImGui::TextDisabled("or drop a file onto the window");
    if (!load_error_.empty()) ImGui::TextColored(ImVec4(1, 0.4f, 0.3f, 1), "%s", load_error_.c_str());
  }

  void view_section() {
    if (!ImGui::CollapsingHeader("view (keys 1-4)", ImGuiTreeNodeFlags_DefaultOpen)) return;
    int view = int(view_.view);
    for (int v = 1; v <= 4; ++v) {
      if (v > 1) ImGui::SameLine();
      ImGui::RadioButton(view_name(View(v)), &view, v);
    }
    set_view(View(view));
    bool changed = ImGui::Checkbox("normals", &view_.show_normals);
    ImGui::SameLine();
    ImGui::Checkbox("wireframe", &wireframe_);
    ImGui::SliderFloat("point size", &point_size_, 1, 10);
    changed |= ImGui::Checkbox("slice", &view_.slice.enabled);
    ImGui::SameLine();
    changed |= ImGui::Combo("axis", &view_.slice.axis, "grid i\0grid j\0grid k\0");
    float position = float(view_.slice.position);
    if (ImGui::SliderFloat("slice at", &position, 0, 1)) view_.slice.position = position, changed = true;
    if (changed)
      for (Pane& pane : panes_) pane.dirty = true;
    if (ImGui::Button("reset camera (r)")) camera_.frame(box_);
    ImGui::Checkbox("side by side", &side_by_side_);
    if (side_by_side_) ImGui::Combo("right pane", &second_method_, method_labels, method_count);
  }

  void method_section() {
    if (!ImGui::CollapsingHeader("function", ImGuiTreeNodeFlags_DefaultOpen)) return;
    Mls_options& mls = parameters_.reconstruction.mls;
    int method = method_index(parameters_.method_label());
    if (ImGui::Combo("method", &method, method_labels, method_count)) parameters_.set_method(method_labels[method]);
    int degree = mls.degree + 1;
    if (ImGui::Combo("degree", &degree, "method's own\0" "0\0" "1\0" "2\0")) mls.degree = degree - 1;
    int weight = int(mls.weight.kind);
    if (ImGui::Combo("weight", &weight, "wendland\0gaussian\0inverse distance\0"))
      mls.weight.kind = Weight_function::Kind(weight);
    float radius = float(mls.radius.value);
    if (ImGui::SliderFloat("radius", &radius, 2, 40, "%.1f spacings")) {
      mls.radius.unit = Relative_length::Unit::spacing;
      mls.radius.value = radius;
      parameters_.reconstruction.wider_radii.clear();  // the slider's radius alone, as with --radius
    }
    float epsilon = float(mls.epsilon.value);
    if (ImGui::SliderFloat("epsilon", &epsilon, 0.0005f, 0.05f, "%.4f diagonals", ImGuiSliderFlags_Logarithmic)) {
      mls.epsilon.unit = Relative_length::Unit::diagonal;
      mls.epsilon.value = epsilon;
      mls.max_epsilon_radius = 0;  // the slider's value, as with --epsilon
    }
    ImGui::Checkbox("cap holes", &mls.cap_holes);
    if (ImGui::IsItemHovered())
      ImGui::SetTooltip("cut the fit off across holes in the sample, where the points' winding\n"
                        "number falls below 1/4 (--no-hole-cap turns it off)");
    if (mls.cap_holes) {
      ImGui::Checkbox("fill pockets", &mls.fill_pockets);
      if (ImGui::IsItemHovered())
        ImGui::SetTooltip("fill the fit's outside pockets inside the solid, where the winding\n"
                          "number exceeds 3/4 (--no-pocket-fill turns it off)");
    }
    int search = int(mls.neighbour_search);
    if (ImGui::Combo("neighbours", &search, "kd-tree\0brute force\0"))
      mls.neighbour_search = Point_index::Search(search);
    if (ImGui::IsItemHovered())
      ImGui::SetTooltip("brute force scans every point for every query: the same function, slower by\n"
                        "the tree's gain (the stage times show it); minutes on large clouds");
    float min_component = float(parameters_.reconstruction.min_component);
    if (ImGui::SliderFloat("min component", &min_component, 0, 0.5f, "%.2f of largest"))
      parameters_.reconstruction.min_component = min_component;
  }

  void grid_section() {
    if (!ImGui::CollapsingHeader("grid", ImGuiTreeNodeFlags_DefaultOpen)) return;
    Grid_options& grid = parameters_.reconstruction.grid;
    ImGui::Checkbox("per axis", &per_axis_);
    if (per_axis_) {
      ImGui::InputInt3("cells", grid.resolution.data());
      for (int& r : grid.resolution) r = std::clamp(r, 0, 1024);
    } else {
      int longest = grid.resolution[0];
      if (ImGui::SliderInt("resolution", &longest, 0, 512, longest == 0 ? "auto" : "%d"))
        grid.resolution = {longest, 0, 0};
    }
    int alignment = int(grid.alignment);
    if (ImGui::Combo("alignment", &alignment, "axes\0principal axes\0"))
      grid.alignment = Grid_options::Alignment(alignment);
  }

  void normals_section() {
    if (!ImGui::CollapsingHeader("normals")) return;
    int source = parameters_.estimate_normals ? 1 : 0;
    if (ImGui::Combo("source", &source, "file\0estimated\0")) parameters_.estimate_normals = source == 1;
    Normal_estimation_options& n = parameters_.normals;
    int estimator = int(n.method);
    if (ImGui::Combo("estimator", &estimator, "pca\0jet\0auto\0")) n.method = Normal_estimation_options::Method(estimator);
    // The orientations that need nothing but the points (viewpoint and
    // reference ones are the command line's: --orient).
    using Orientation = Normal_estimation_options::Orientation;
    constexpr Orientation offered[] = {Orientation::automatic, Orientation::mst, Orientation::cgal_mst, Orientation::wnnc,
                                       Orientation::none};
    int orientation = 0;
    for (int o = 0; o < 5; ++o)
      if (n.orientation == offered[o]) orientation = o;
    if (ImGui::Combo("orientation", &orientation, "auto (mst or wnnc)\0mst (seeded)\0CGAL mst\0wnnc (global)\0none\0"))
      n.orientation = offered[orientation];
    ImGui::SliderInt("k", &n.k, 0, 192, n.k == 0 ? "auto" : "%d");
  }

  void report_section() {
    if (!ImGui::CollapsingHeader("stages", ImGuiTreeNodeFlags_DefaultOpen)) return;
    for (int i = 0; i < pane_count(); ++i) {
      const Pane& pane = panes_[i];
      if (!pane.result) {
        ImGui::TextDisabled("%s", pane.worker && pane.worker->busy() ? pane.worker->progress_text().c_str() : "-");
        continue;
      }
      const Pipeline_result& r = *pane.result;
      ImGui::Text("%s", r.method.c_str());
      for (const Stage_timing& t : r.timings)
        ImGui::Text("  %-15s %8.3f s%s", t.name.c_str(), t.seconds, t.cached ? "  (kept)" : "");
      if (r.mesh) ImGui::TextWrapped("  %s", r.report.topology.summary().c_str());
      if (!r.error.empty()) ImGui::TextColored(ImVec4(1, 0.4f, 0.3f, 1), "  %s", r.error.c_str());
    }
  }

  void export_section() {
    if (!ImGui::CollapsingHeader("export")) return;
    ImGui::InputText("file", export_path_, sizeof export_path_);
    for (int i = 0; i < pane_count(); ++i) {
      if (i) ImGui::SameLine();
      const std::string label = i == 0 ? "export left" : "export right";
      if (ImGui::Button(label.c_str())) {
        try {
          if (!panes_[i].result || !panes_[i].result->mesh) throw Error("no mesh yet");
          write_mesh(export_path_, *panes_[i].result->mesh);
          export_message_ = std::string("wrote ") + export_path_;
        } catch (const std::exception& e) {
          export_message_ = e.what();
        }
      }
    }
    ImGui::TextDisabled(".off, .obj or .ply");
    if (!export_message_.empty()) ImGui::TextWrapped("%s", export_message_.c_str());
  }

  static constexpr float panel_width = 350;  // window pixels
  Viewer_options options_;
  Gl_context context_;
  Pipeline_parameters parameters_;
  View_settings view_;
  bool wireframe_;
  int second_method_;
  bool side_by_side_;
  bool per_axis_ = false;
  float point_size_ = 3;
  std::array<Pane, 2> panes_;
  Orbit_camera camera_;
  Box box_;
  std::string input_, load_error_, export_message_, dropped_;
  char path_[1024] = {0}, export_path_[1024] = {0};
  std::array<double, 2> mouse_{0, 0};
  int pending_view_ = 0;  // a view key pressed since the last frame
};

}  // namespace

void run_viewer(const Viewer_options& options) {
  Viewer_app app(options);
  app.run();
}

void write_screenshot(const Viewer_options& options) {
  require_display();  // before the reconstruction, not after
  const Point_cloud cloud = options.load(options.input);
  std::vector<Pipeline_parameters> panes{options.parameters};
  if (!options.second_method.empty()) panes.push_back(with_method(options.parameters, options.second_method));
  std::vector<Pane_content> contents;
  std::vector<std::string> labels;
  for (const Pipeline_parameters& parameters : panes) {
    Pipeline pipeline(cloud);
    const Pipeline_result result = pipeline.run(parameters);
    if (!result.error.empty()) throw Error(parameters.method_label() + ": " + result.error);
    contents.push_back(build_pane_content(result, options.view));
    labels.push_back(pane_label(result, options.view));
  }
  write_png(options.screenshot,
            render_panes(contents, labels, input_box(cloud), options.width, options.height, options.wireframe));
}

}  // namespace mlsurf::viewer
