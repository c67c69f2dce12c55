// mlsurf viewer: `mlsurf view`, the interactive window and its one-frame
// offscreen mode.
#pragma once
#include "pipeline.h"
#include "scene.h"

#include <functional>
#include <string>

namespace mlsurf::viewer {

struct Viewer_options {
  std::string input = "builtin:torus";  ///< a file, or builtin:NAME[:COUNT]
  /// Reads an input (the CLI's loader: files and builtin shapes). \throws Error
  std::function<Point_cloud(const std::string&)> load;
  Pipeline_parameters parameters;
  std::string second_method;  ///< non-empty: a second pane with this method, same input and camera
  View_settings view;
  bool wireframe = false;
  int width = 1280, height = 800;
  std::string screenshot;  ///< non-empty: render one frame of `view` into this PNG and exit
};

/// The interactive viewer; returns when its window closes. \throws Error
/// when no window can be opened.
void run_viewer(const Viewer_options& options);

/// Runs the pipeline of each pane to the end, renders `options.view`
/// offscreen and writes options.screenshot. \throws Error on any failure,
/// including a pane whose reconstruction failed.
void write_screenshot(const Viewer_options& options);

}  // namespace mlsurf::viewer
