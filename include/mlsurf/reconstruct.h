// mlsurf: the whole pipeline, points to watertight mesh, behind one call.
#pragma once
#include <mlsurf/band_sharing.h>
#include <mlsurf/grid.h>
#include <mlsurf/internal/grid_values.h>
#include <mlsurf/mesh_topology.h>
#include <mlsurf/mls_implicit_function.h>
#include <mlsurf/outliers.h>
#include <mlsurf/stray_normals.h>
#include <mlsurf/types.h>

#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace mlsurf {

/// Called now and then during long stages with the stage name and the
/// fraction done (0 to 1); returning false cancels (reconstruct_surface then
/// throws Cancelled). Called from the calling thread only.
using Progress = std::function<bool(const std::string& stage, double fraction)>;

struct Reconstruction_options {
  Mls_options mls;
  Grid_options grid;
  /// Remove components with fewer than this fraction of the largest one's
  /// triangles. On by default at 0.1, as MeshLab does: marching cubes on an MLS
  /// function leaves small shells where few samples are in support; a real
  /// part of a shape is rarely a tenth of the main one. 0 keeps everything.
  double min_component = 0.1;
  /// Remove outliers (remove_outliers()) before the fit. The fit, the hole
  /// cap and min_component keep the stray points' blobs out of the mesh,
  /// but each leaves a small bump where it lies near the surface (100k
  /// bunny samples with 1% uniform outliers: Chamfer-L1 1.85e-05 without the
  /// removal, 1.44e-05 with it, 1.41e-05 for no outliers; doc/scans.md).
  bool remove_outliers = true;
  Outlier_options outliers;
  /// Replace the given normals that stray (replace_stray_normals()) before
  /// the fit: a scan's per-view normals where misregistered views overlap
  /// at an edge or a thin part, each of which grows a handle or a burr
  /// (daratech scanned from 10 views, four seeds: genus 8, 9, 7 and 10
  /// with them, the reference's 7 on all four without; doc/scans.md).
  bool replace_stray_normals = true;
  Stray_normal_options stray_normals;
  /// Newton projection of the vertices onto f = 0 (off by default: linear
  /// interpolation on a grid finer than the spacing is already within the
  /// MLS surface's own accuracy).
  bool project = false;
  /// Bound on |∇f| that lets nodes far from the zero set be interpolated
  /// from a sparser lattice of exact values (see evaluate_bricks). MLS
  /// functions are close to a signed distance (|∇f| ≈ 1) where they matter;
  /// 2 leaves a margin of two. 0 evaluates every band node.
  double lipschitz = 2.0;
  /// Vertex normals from ∇f, refitting f at every vertex, instead of central
  /// differences on the grid (compute_grid_normals). Off by default: the grid's
  /// are within about a degree on a grid finer than the spacing, at a small
  /// fraction of the cost (hound.off, resolution 200: 1.07 s against 0.01 s).
  bool exact_normals = false;
  /// Upper bound on the grid's memory in bytes (0: none): the band's bricks,
  /// their shell and the region labels, the largest allocation of a run.
  /// Checked before anything is allocated; a grid that needs more fails with
  /// an Error that names the resolution that fits.
  std::size_t memory_limit = 0;
  /// Where the mesh has small handles, fit again at wider radii
  /// (widen_radius_stage()). The handles a fit grows where sheets nearly
  /// touch or a scan's views disagree are small, and a wider support closes
  /// them: hound.off genus 20, 6, 0 at 6, 8, 10 spacings. First the widest
  /// factor is fitted around the handles alone and blended into the first
  /// fit there (Reconstruction_report::refit_radius); it is kept where it
  /// closes every handle, and where it closes none they are the shape's.
  /// Where it closes some, the whole cloud is refitted at each factor in
  /// turn, keeping a wider run while it has fewer handles and stopping at
  /// the first that has not or at genus 0, and the run with the fewer
  /// handles of the two searches is kept (a 10-view scan of daratech:
  /// genus 9, blended 7, whole 7 at 8 spacings). A mesh whose handles are
  /// all wider than two of the widest supports (internal::Small_handles),
  /// the shape's own tunnels as on a torus or fertility, is not refitted.
  /// It costs nothing on a mesh of genus 0 or without small handles.
  /// Applies to constraint MLS, RIMLS, APSS and csrbf (rbf and mpu have no
  /// radius; normal MLS and IMLS, degree-0 fits, shrink thin parts as it
  /// grows); empty: off. Leave it empty when the radius is given, to fit at
  /// that radius alone.
  std::vector<double> wider_radii = {4.0 / 3, 5.0 / 3};
  /// Return f (Reconstruction::function) and the sampled grid
  /// (Reconstruction::values) with the mesh. Off, reconstruct_surface()
  /// frees f before marching cubes (unless `project` or `exact_normals`
  /// still need it) and the grid before the topology check, so the run
  /// never holds f, the grid and the mesh at once (1M points at resolution
  /// 512: a peak of about 430 MiB instead of 560).
  bool keep_function = false;
  bool keep_grid = false;
  int threads = 0;     ///< worker threads of every stage, the function's construction too (0: all cores); the result does not depend on them
  bool dense = false;  ///< evaluate every grid node exactly (reference mode; memory ∝ R³)
  /// The run shared with other processes that run the same reconstruction
  /// on the same input (mlsurf-mpi), and the tiles of this process's part
  /// of the band: see Band_sharing.
  Band_sharing band_sharing;
  Progress progress;

  void validate() const;  ///< \throws Error
  /// band_sharing with its tiles resolved for a cloud of `points`: the
  /// automatic count (Band_sharing::tiles_for()) for a local fit, 1 for
  /// rbf, csrbf, mpu and the brute-force search, which have no sites to
  /// split; and where tiles are automatic, 1 where f is used after the band
  /// (keep_function, project, exact_normals), which an index of every site
  /// answers faster.
  Band_sharing band_sharing_for(std::size_t points) const;
};

struct Stage_time {
  std::string name;
  double seconds = 0;
  /// The process's peak resident memory when the stage ended (0 where the
  /// kernel does not tell): its rise from the stage before is what the
  /// stage added to the peak.
  std::size_t peak_bytes = 0;
};

/// Everything a person or a script wants to know about one run.
struct Reconstruction_report {
  std::string method;                 ///< the method fitted (the one chosen, for Method::automatic)
  bool automatic_method = false;      ///< chosen from the noise (Mls_options::Method::automatic)
  /// The noise σ where estimate_noise() found noise, else 0; and how its
  /// scatter grew from 24 to 96 neighbours (0: not estimated).
  double noise = 0, noise_growth = 0;
  /// Mls_implicit_function_3::normal_disagreement(): above
  /// inconsistent_normals, the normals look wrongly oriented in places.
  double normal_disagreement = 0;
  static constexpr double inconsistent_normals = 0.1;
  std::size_t points = 0;
  std::size_t constraints = 0;        ///< fitted sites (3N − 2·dropped for constraint MLS; N for normal MLS)
  std::size_t dropped_offsets = 0;
  /// Method rbf: its centres, the largest constraint residual and the
  /// accuracy asked for (absolute), and the fits solved.
  std::size_t rbf_centres = 0;
  double rbf_residual = 0, rbf_accuracy = 0;
  int rbf_rounds = 0;
  /// Method mpu: its fitted cells, those that fit a crease or a corner,
  /// their largest fitting error, the tolerance asked for (absolute), and
  /// the deepest level.
  std::size_t mpu_cells = 0, mpu_sharp_cells = 0;
  double mpu_error = 0, mpu_tolerance = 0;
  int mpu_depth = 0;
  /// Method csrbf: the solve's iterations and relative residual.
  int csrbf_iterations = 0;
  double csrbf_residual = 0;
  double mean_spacing = 0, diagonal = 0, radius = 0, support = 0;
  /// Where Reconstruction_options::wider_radii ran: each radius fitted, the
  /// first run's included, with its mesh's genus; `radius` is the one kept.
  struct Radius_trial {
    double radius = 0;
    int genus = 0;
    bool blended = false;  ///< fitted around the handles alone and blended in (refit_radius)
  };
  std::vector<Radius_trial> radius_trials;
  /// Windows in which the first mesh has a small handle
  /// (internal::Small_handles): none, and the wider radii are not tried.
  std::size_t handle_windows = 0;
  /// Where a wider radius was kept: that radius (0: none), fitted in the
  /// `refit_bricks` band bricks around the handle windows alone and blended
  /// into the first fit there (internal::Handle_refit); `radius` and
  /// `support` stay the first fit's.
  double refit_radius = 0;
  std::size_t refit_bricks = 0;
  double hole_margin = 0;             ///< δ of the hole cap; 0 when it is off
  std::array<int, 3> grid_cells{0, 0, 0};
  std::size_t grid_nodes = 0;         ///< all nodes of the grid
  std::size_t band_nodes = 0;         ///< nodes of the band's bricks
  std::size_t evaluations = 0;        ///< full evaluations of f on the grid (see evaluate_bricks)
  std::size_t band_bricks = 0;
  int band_parts = 1;                 ///< processes that shared the band's evaluation (Band_sharing)
  /// A shared run's part or a run in tiles: the sites it indexed, those
  /// near its own bricks, counted once per tile (0 where it indexed every
  /// site, as one process does).
  std::size_t part_sites = 0;
  /// The tiles this process filled its bricks in (Band_sharing::tiles; 1:
  /// at once), and the most sites one of them indexed (part_sites: all of
  /// them together).
  int tiles = 1;
  std::size_t tile_sites_most = 0;
  std::size_t hole_front_bricks = 0;  ///< of band_bricks, those that close holes wider than the band
  std::size_t grid_memory_bytes = 0;
  std::size_t merged_duplicates = 0;   ///< points merged into another at the same position (merge_duplicate_points)
  std::size_t removed_outliers = 0;    ///< points removed before the fit (remove_outliers)
  std::size_t replaced_normals = 0;    ///< stray normals replaced before the fit (replace_stray_normals)
  std::size_t removed_components = 0;
  /// Far-field pockets beyond every site's support whose sign was turned
  /// (see remove_far_field_pockets()).
  std::size_t far_field_pockets = 0;
  /// Peak resident memory of the process (see peak_memory_bytes()); for
  /// Poisson, of its worker process, which shares the caller's pages.
  std::size_t peak_memory_bytes = 0;
  std::vector<Stage_time> stages;
  Mesh_topology topology;
  double total_seconds() const;
  std::string to_json() const;
};

struct Reconstruction {
  Triangle_mesh mesh;
  Reconstruction_report report;
  std::shared_ptr<const Mls_implicit_function_3> function;  ///< with Reconstruction_options::keep_function
  std::shared_ptr<Grid_values> values;  ///< the sampled grid, with Reconstruction_options::keep_grid
};

/// \brief Merges duplicates, removes outliers and replaces stray normals where asked (clean_stage()), builds the MLS function, samples it on the band of a grid,
/// extracts the zero set with marching_cubes(), removes small components,
/// optionally projects, and computes vertex normals (grid differences, or ∇f).
/// \throws Error for input no closed surface can come from (see
///   require_reconstructible()) or invalid options; Cancelled on request.
Reconstruction reconstruct_surface(const Point_cloud& cloud, const Reconstruction_options& options = {});

/// \name The stages of reconstruct_surface()
/// For callers that keep early stages while later options change: the viewer
/// refits nothing when only the resolution changes, and resamples nothing
/// when only the small-component threshold does. Each stage fills its part of
/// `report` and appends its stage times. The same \throws as above.
/// @{
/// Merges duplicate points and, with options.remove_outliers, removes
/// outliers, and with options.replace_stray_normals replaces stray normals:
/// the cloud that the later stages take. That is `input` itself
/// where nothing had to go, else `cleaned`, which then holds the copy.
/// With `sorted`, the points its screens sorted and indexed go there when
/// the cloud returned has them (no outlier went), for fit_stage() to take.
const Point_cloud& clean_stage(const Point_cloud& input, const Reconstruction_options& options,
                               Reconstruction_report& report, Point_cloud& cleaned,
                               std::shared_ptr<const internal::Sorted_points>* sorted = nullptr);
/// Builds f from the points (uses options.mls), from `sorted` (clean_stage()'s)
/// where given rather than sorting and indexing them again.
std::shared_ptr<const Mls_implicit_function_3> fit_stage(const Point_cloud& cloud,
                                                         const Reconstruction_options& options,
                                                         Reconstruction_report& report,
                                                         std::shared_ptr<const internal::Sorted_points> sorted = nullptr);
/// Samples f on the band of a grid laid over the points (options.grid,
/// lipschitz, dense, memory_limit, threads).
std::shared_ptr<Grid_values> sample_stage(const Point_cloud& cloud, const Mls_implicit_function_3& function,
                                          const Reconstruction_options& options, Reconstruction_report& report);
/// Marching cubes, small components, projection, vertex normals, topology.
Triangle_mesh mesh_stage(const Grid_values& values, const Mls_implicit_function_3& function,
                         const Reconstruction_options& options, Reconstruction_report& report);
/// Where `result`'s mesh has handles and options.wider_radii asks for it,
/// fits `cloud` (clean_stage()'s) at wider radii as options.wider_radii
/// says: blended into `result.values` around the small handles, in place,
/// then where that closes some of them but not all, whole runs. Keeps the
/// run with fewer handles (function, values, mesh and report), adding the
/// retries' time as the stage "wider_radii". Returns whether `result`
/// changed; where it did not, its grid is as it was. A wider run that
/// fails (over options.memory_limit, say) ends its search.
/// \throws Error where `result` lacks its grid, or its function while
///   options.project or exact_normals need it.
bool widen_radius_stage(const Point_cloud& cloud, const Reconstruction_options& options, Reconstruction& result);
/// @}

}  // namespace mlsurf
