// What a format reader hands back before validation and normalisation.
#pragma once
#include <mlsurf/io.h>
#include <mlsurf/types.h>

#include <string>
#include <string_view>

namespace mlsurf::internal {

struct Raw_geometry {
  std::vector<Point> points;
  std::vector<Vector> normals;  ///< empty, or one per point, as read
  /// Polygons fan-triangulated; indices not yet checked against points.
  std::vector<std::array<std::uint32_t, 3>> triangles;
};

/// Each reader parses a whole file held in memory. They throw Error with the
/// path and line; coordinates are not yet checked for finiteness.
Raw_geometry read_off(const std::string& path, std::string_view text);
Raw_geometry read_obj(const std::string& path, std::string_view text);
Raw_geometry read_xyz(const std::string& path, std::string_view text);
Raw_geometry read_ply(const std::string& path, std::string_view text);

/// What read_points() and read_mesh() make of a whole file held in memory,
/// its format taken from `path`'s extension: the reader's geometry with
/// finite coordinates and at least one point (parse_geometry), a valid
/// Point_cloud (parse_points), or a mesh whose faces use existing vertices
/// (parse_mesh). They throw Error; the fuzz targets (test/fuzz) call them.
Raw_geometry parse_geometry(const std::string& path, std::string_view text);
Point_cloud parse_points(const std::string& path, std::string_view text);
Triangle_mesh parse_mesh(const std::string& path, std::string_view text);

/// The file extension of `path`, lower-cased, without the dot ("" if none).
std::string lower_extension(const std::string& path);

/// Appends a fan triangulation of polygon `ids` to `triangles`.
void append_fan(const std::uint32_t* ids, std::size_t n,
                std::vector<std::array<std::uint32_t, 3>>& triangles);

/// Refuses a header count that the file's size cannot possibly hold, before
/// anything is allocated: every record needs at least `min_bytes` bytes.
void check_count_fits(const std::string& path, std::size_t line, const char* what,
                      std::size_t count, std::size_t min_bytes, std::size_t bytes_left);

}  // namespace mlsurf::internal
