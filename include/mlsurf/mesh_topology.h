// mlsurf: is a triangle mesh closed, manifold and oriented, and of which genus?
#pragma once
#include <mlsurf/types.h>

#include <string>
#include <vector>

namespace mlsurf {

struct Mesh_topology {
  std::size_t vertices = 0;   ///< vertices used by some triangle
  std::size_t triangles = 0;
  std::size_t edges = 0;
  std::size_t boundary_edges = 0;        ///< in exactly one triangle
  std::size_t non_manifold_edges = 0;    ///< in three or more triangles
  std::size_t misoriented_edges = 0;     ///< two triangles traverse it in the same direction
  std::size_t non_manifold_vertices = 0; ///< whose triangle fan is not one disk
  std::size_t degenerate_triangles = 0;  ///< a repeated vertex index, or zero area
  std::size_t components = 0;            ///< connected by shared edges
  std::vector<int> component_genus;      ///< per component, −1 where it is not closed
  int euler_characteristic = 0;          ///< V − E + F

  bool closed() const { return boundary_edges == 0 && triangles > 0; }
  bool edge_manifold() const { return non_manifold_edges == 0; }
  bool manifold() const { return non_manifold_edges == 0 && non_manifold_vertices == 0; }
  bool oriented() const { return misoriented_edges == 0; }
  /// Closed, manifold, consistently oriented, no degenerate triangle.
  bool watertight() const { return closed() && manifold() && oriented() && degenerate_triangles == 0; }
  /// Sum of the component genera, or −1 when some component is not closed.
  int genus() const;
  std::string summary() const;  ///< one line for people
  /// One-line JSON object: counts, closed, edge_manifold, manifold, oriented, components, genus.
  std::string to_json() const;
};

/// `threads`: worker threads (0: all cores); the result does not depend on them.
Mesh_topology analyze_topology(const Triangle_mesh& mesh, int threads = 0);

}  // namespace mlsurf
