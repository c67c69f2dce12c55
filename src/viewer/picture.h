// mlsurf viewer: pictures without a screen. One frame of a view rendered
// into an offscreen framebuffer and written as PNG.
#pragma once
#include "scene.h"

#include <string>
#include <vector>

namespace mlsurf::viewer {

/// An RGB image, rows top to bottom.
struct Image {
  int width = 0, height = 0;
  std::vector<unsigned char> rgb;
};

/// Writes `image` as PNG, whole or not at all. \throws Error on failure.
void write_png(const std::string& path, const Image& image);
/// \throws Error when the file is not a readable PNG.
Image read_png(const std::string& path);

/// The share of pixels that differ from the background colour.
double object_coverage(const Image& image);

/// \throws Error unless both sides are within 16..8192 pixels.
void require_picture_size(int width, int height);

/// \brief Renders each pane's content side by side (one camera framed on
/// `box`) into a width × height image, each with its label (and note) in
/// its top-left corner. Opens a hidden GL context.
/// \throws Error when there is no display (see Gl_context).
Image render_panes(const std::vector<Pane_content>& panes, const std::vector<std::string>& labels, const Box& box,
                   int width, int height, bool wireframe = false);

/// A shaded picture of a mesh, the way `mlsurf compare` puts one into its
/// report; `frame` is the box the camera frames (the same for every method).
void write_mesh_picture(const std::string& path, const Triangle_mesh& mesh, const Box& frame, int width = 480,
                        int height = 360);

}  // namespace mlsurf::viewer
