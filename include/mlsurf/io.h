// mlsurf: reading point clouds and writing meshes and point sets.
#pragma once
#include <mlsurf/types.h>

#include <string>

namespace mlsurf {

/// \brief Reads an oriented or unoriented point cloud.
///
/// The format follows the file extension (case-insensitive):
/// - `.off`: OFF, NOFF, COFF, CNOFF; counts on the header line or the next;
///   `#` comments, CRLF and a missing final newline are accepted; faces are
///   read (to detect truncation) and ignored.
/// - `.obj`: `v` and `vn` lines, paired by order when their counts match.
/// - `.ply`: ascii, binary_little_endian, binary_big_endian; float or double
///   coordinates and normals; other properties and elements are skipped.
/// - `.xyz`, `.pts`, `.txt`: 3 columns (no normals) or 6 columns.
///
/// Normals are normalised; missing, zero or non-finite ones become zero and
/// are counted in Point_cloud::invalid_normals.
///
/// We parse the formats ourselves rather than through CGAL::IO because the
/// errors must name the file, the line and the problem, and absurd header
/// counts must be refused before anything is allocated.
///
/// \throws Error naming the file (and line, for text formats) when the file
///   cannot be read, is truncated, has counts that do not match its data,
///   holds NaN or infinite coordinates, has no points, or has an unknown format.
Point_cloud read_points(const std::string& path);

/// \brief Writes a triangle mesh; `.off`, `.obj` or `.ply` by extension.
/// PLY is binary little-endian unless `ascii` is set, with float coordinates
/// where float holds them to a millionth of the mesh's extent and double
/// where it does not (a mesh far from the origin for its size, or beyond
/// float's range); text formats carry 17 digits. Vertex normals are
/// written when the mesh has them (NOFF, `vn`, PLY nx/ny/nz).
/// The file is written to a temporary name and renamed when complete, so a
/// failure never leaves a partial file behind.
/// \throws Error on an unknown extension or an I/O failure.
void write_mesh(const std::string& path, const Triangle_mesh& mesh, bool ascii = false);

/// True when write_mesh() knows the extension of `path` (.off, .obj, .ply):
/// check it before long work, so a typo fails at once.
bool is_mesh_path(const std::string& path);

/// \brief Reads a triangle mesh from `.off`, `.obj` (faces are fan
/// triangulated) or `.ply`.
/// \throws Error as read_points(), plus face indices out of range.
Triangle_mesh read_mesh(const std::string& path);

/// \brief Writes points in the format of the extension: binary PLY (.ply,
/// float or double as write_mesh() chooses, with optional normals, colours
/// and scan view ids (an `int view` property), each either empty or one per point), "x y z [nx ny nz]" lines
/// (.xyz, .pts, .txt) or an OFF without faces (.off, NOFF with normals);
/// colours and view ids need .ply. Written whole or not at all.
/// \throws Error on an unknown extension, size mismatches or I/O failure.
void write_points(const std::string& path, const std::vector<Point>& points,
                  const std::vector<Vector>& normals = {},
                  const std::vector<Rgb>& colors = {},
                  const std::vector<std::int32_t>& view_ids = {});

/// True when write_points() can write `path` (with colours: .ply only);
/// check it before long work, so a typo fails at once.
bool is_point_path(const std::string& path, bool with_colours = false);

/// \brief Writes `content` to `path` through a temporary file and a rename.
/// \throws Error on I/O failure; the target is then left untouched.
void write_file_atomically(const std::string& path, const std::string& content);

/// \brief Deletes the temporary files of the writes in progress (every
/// writer here goes through write_file_atomically()). Async-signal-safe:
/// for a signal handler that then ends the process.
void remove_unfinished_outputs() noexcept;

/// \brief For programs: on SIGINT, SIGTERM and SIGHUP, remove_unfinished_outputs()
/// and then end as the signal would have (default action, same signal). So
/// a stopped run leaves no partial file behind, and the files it finished
/// are whole. The library itself leaves signals alone; `mlsurf` calls this.
void remove_unfinished_outputs_on_signals();

}  // namespace mlsurf
