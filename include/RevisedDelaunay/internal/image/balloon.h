// The balloon (Cohen 1991; paper §3.1): an icosphere inflated inside the
// organ until it hugs the boundary, re-meshed as it grows, never allowed to
// self-intersect.
#ifndef REVISED_DELAUNAY_INTERNAL_BALLOON_H
#define REVISED_DELAUNAY_INTERNAL_BALLOON_H

#include <RevisedDelaunay/Errors.h>
#include <RevisedDelaunay/Surface_mesh_3.h>
#include <RevisedDelaunay/internal/image/iso_surface.h>
#include <RevisedDelaunay/internal/image/label_volume.h>

#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Polygon_mesh_processing/compute_normal.h>
#include <CGAL/Polygon_mesh_processing/measure.h>
#include <CGAL/Polygon_mesh_processing/remesh.h>
#include <CGAL/Polygon_mesh_processing/repair_degeneracies.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <CGAL/Polygon_mesh_processing/tangential_relaxation.h>
#include <CGAL/Real_timer.h>
#include <CGAL/box_intersection_d.h>
#include <CGAL/boost/graph/generators.h>
#include <CGAL/boost/graph/iterator.h>
#include <CGAL/subdivision_method_3.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstddef>
#include <limits>
#include <optional>
#include <utility>
#include <vector>

namespace RevisedDelaunay {

/// Parameters of the balloon (see doc/image_segmentation.md for their role).
struct Balloon_parameters
{
  /// Edge length the balloon is re-meshed to at the end, in world units; 0
  /// means twice the mean voxel spacing.
  double target_edge_length = 0;
  /// Budget of iterations over all resolution levels.
  int max_iterations = 600;
  /// Coarser levels before the target one, each twice the edge length of the
  /// next: the balloon grows fast while coarse and refines once it is near
  /// the boundary.
  int coarse_levels = 3;
  /// Re-mesh (split, collapse, flip, relax) every so many iterations.
  int remesh_every = 4;
  /// Largest step of a vertex, as a fraction of its shortest incident edge.
  double max_step = 0.3;
  /// Weight of the internal force: the tangential part of the umbrella
  /// operator (keeps vertices evenly spread) ...
  double tangential_smoothing = 0.4;
  /// ... and its normal part (curvature flow, keeps the front smooth).
  double normal_smoothing = 0.05;
  /// Standard deviation, in voxels, of the Gaussian that smooths the label.
  /// At 1 voxel a sheet one voxel thick (a rim of the organ's last slice)
  /// falls under the level 0.5 and the balloon misses it; 0.5 keeps more of
  /// it but gives worse triangles (doc/image_segmentation.md).
  double sigma = 1.0;
  /// A level has converged when the RMS normal step falls below this
  /// fraction of its edge length.
  double tolerance = 0.02;
  /// Final fit to the label at voxel resolution: after the balloon has
  /// settled in the smoothed field, `fit_iterations` more iterations (re-meshed
  /// every `remesh_every`) in the field of `sharp_indicator()`, whose level 0.5
  /// is the label boundary itself, so that sheets and rims too thin to survive
  /// the smoothing attract the front; 0 skips the fit.
  int fit_iterations = 60;
  /// Width of that field's ramp (its value is 0.5 +- distance / (2 width)),
  /// in mean voxel spacings.
  double fit_width = 2.0;
  /// During the fit, triangles near thin features of the label (where it and
  /// the smoothed field's level differ by more than `fine_gap` voxels, within
  /// `fine_radius` voxels of there) are re-meshed to `fine_edge_ratio` times
  /// the target edge length, so that the front can form rims one voxel thick.
  double fine_edge_ratio = 0.5;
  double fine_gap = 1.0;
  double fine_radius = 3.0;
  /// Last of all, after butterfly subdivision: the pull to the label
  /// boundary (`pull_to_label_boundary()`). The points of the label boundary
  /// farther than `pull_distance` voxels from the surface, and the surface's
  /// vertices farther than that from the label boundary, pull the surface
  /// toward them, after it has been refined around them to edges of
  /// `pull_edge_ratio` mean voxel spacings; at most `pull_rounds` rounds, 0
  /// skips the pull.
  double pull_distance = 1.0;
  int pull_rounds = 5;
  double pull_edge_ratio = 0.5;
};

/// What the pull to the label boundary did (distances in voxels, each axis
/// divided by its spacing; "far" means farther than `pull_distance`).
struct Boundary_pull_report
{
  int rounds = 0;                        ///< rounds that refined and moved the surface
  std::size_t far_label_before = 0;      ///< label-boundary points far from the surface, before ...
  std::size_t far_label_after = 0;       ///< ... and after
  std::size_t far_surface_before = 0;    ///< surface vertices far from the label boundary, before ...
  std::size_t far_surface_after = 0;     ///< ... and after
  double label_to_surface_before = 0;    ///< largest distance of a label-boundary point to the surface
  double label_to_surface_after = 0;     ///< (after: over all points if nothing was left far, else near the pulled places)
  std::size_t refined_faces = 0;         ///< faces re-meshed finer around far points, summed over rounds
  std::size_t moved_vertices = 0;        ///< vertex moves kept
  std::size_t rejected_moves = 0;        ///< vertex moves undone to prevent a self-intersection or fold
  std::size_t rejected_refinements = 0;  ///< local re-meshings undone for the same reason
};

/// What the balloon did.
struct Balloon_report
{
  int iterations = 0;
  int levels = 0;
  int remeshes = 0;
  bool converged = false;
  bool cancelled = false;
  std::size_t rejected_moves = 0;   ///< vertex moves undone to prevent a self-intersection or fold
  std::size_t rejected_remeshes = 0; ///< re-meshings undone for the same reason
  int fit_iterations = 0;           ///< iterations of the final fit to the label
  double seed[3] = {0, 0, 0};
  double initial_radius = 0;
  Boundary_pull_report pull;        ///< the last step, after butterfly subdivision
};

namespace internal {

/// Smallest angle of a triangle of `tm`, degrees.
inline double smallest_angle(const Surface_mesh_3& tm, Surface_mesh_3::Face_index fd)
{
  const auto h = halfedge(fd, tm);
  const Surface_kernel::Point_3 p[3] = {tm.point(source(h, tm)), tm.point(target(h, tm)),
                                        tm.point(target(next(h, tm), tm))};
  double best = 180;
  for(int i = 0; i < 3; ++i)
  {
    const Surface_kernel::Vector_3 a = p[(i + 1) % 3] - p[i], b = p[(i + 2) % 3] - p[i];
    const double c = (a * b) / std::sqrt(a.squared_length() * b.squared_length());
    best = std::min(best, std::acos(std::max(-1.0, std::min(1.0, c))) * 180.0 / CGAL_PI);
  }
  return best;
}

/*!
 * Marks in `bad` (by vertex index) the vertices of the faces of `tm` that
 * intersect a face of `changed`; true if there is any. Only pairs with a
 * face of `changed` are tested: the rest of `tm` is assumed free of
 * self-intersections, so this is the whole test after a local change, at the
 * cost of the changed part (plus one pass over the face boxes).
 */
template <class TriangleMesh>
bool self_intersections_near(const TriangleMesh& tm, const std::vector<Surface_mesh_3::Face_index>& changed,
                             std::vector<char>& bad)
{
  namespace PMP = CGAL::Polygon_mesh_processing;
  using face_descriptor = Surface_mesh_3::Face_index;
  using Box = CGAL::Box_intersection_d::Box_with_info_d<double, 3, face_descriptor>;
  if(changed.empty())
    return false;
  const auto box_of = [&](face_descriptor fd) {
    CGAL::Bbox_3 b;
    for(auto v : vertices_around_face(halfedge(fd, tm), tm))
      b += tm.point(v).bbox();
    return Box(b, fd);
  };
  std::vector<Box> near, all;
  near.reserve(changed.size());
  all.reserve(num_faces(tm));
  for(face_descriptor fd : changed)
    near.push_back(box_of(fd));
  for(face_descriptor fd : faces(tm))
    all.push_back(box_of(fd));
  std::vector<char> in_range(tm.number_of_faces() + tm.number_of_removed_faces(), 0);
  std::vector<face_descriptor> range;
  for(face_descriptor fd : changed)
    if(!in_range[std::size_t(fd)])
      in_range[std::size_t(fd)] = 1, range.push_back(fd);
  CGAL::box_intersection_d(near.begin(), near.end(), all.begin(), all.end(), [&](const Box&, const Box& b) {
    if(!in_range[std::size_t(b.info())])
      in_range[std::size_t(b.info())] = 1, range.push_back(b.info());
  });
  std::vector<std::pair<face_descriptor, face_descriptor>> pairs;
  PMP::self_intersections(range, tm, std::back_inserter(pairs));
  for(const auto& fp : pairs)
    for(face_descriptor fd : {fp.first, fp.second})
      for(auto v : vertices_around_face(halfedge(fd, tm), tm))
        bad[std::size_t(v)] = 1;
  return !pairs.empty();
}

/// The corners of a face, sorted (so that a rotation of them compares equal).
inline std::array<Surface_kernel::Point_3, 3> sorted_corners(const Surface_mesh_3& tm, Surface_mesh_3::Face_index fd)
{
  const auto h = halfedge(fd, tm);
  std::array<Surface_kernel::Point_3, 3> c = {
    {tm.point(source(h, tm)), tm.point(target(h, tm)), tm.point(target(next(h, tm), tm))}};
  std::sort(c.begin(), c.end());
  return c;
}

/*!
 * A record of every face's corners (a face property, so that it follows the
 * faces through garbage collection), to tell after a local edit (re-meshing,
 * collapses, relaxation) which faces are new or moved: those whose corners
 * differ, new faces having no record.
 */
class Face_snapshot
{
public:
  using Corners = std::array<Surface_kernel::Point_3, 3>;
  explicit Face_snapshot(Surface_mesh_3& tm) : m_tm(tm)
  {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    const Surface_kernel::Point_3 none(nan, nan, nan); // equal to no point
    m_map = tm.add_property_map<Surface_mesh_3::Face_index, Corners>("f:rd_snapshot", Corners{{none, none, none}}).first;
    for(auto fd : faces(tm))
      m_map[fd] = sorted_corners(tm, fd);
  }
  Face_snapshot(const Face_snapshot&) = delete;
  Face_snapshot& operator=(const Face_snapshot&) = delete;
  ~Face_snapshot() { m_tm.remove_property_map(m_map); }

  /// The faces that are new or whose corners moved since the snapshot.
  std::vector<Surface_mesh_3::Face_index> changed() const
  {
    std::vector<Surface_mesh_3::Face_index> out;
    for(auto fd : faces(m_tm))
      if(m_map[fd] != sorted_corners(m_tm, fd))
        out.push_back(fd);
    return out;
  }
  /// Whether the edit made the surface self-intersect (the surface at the
  /// snapshot being free of self-intersections).
  bool self_intersects() const
  {
    std::vector<char> bad(m_tm.number_of_vertices() + m_tm.number_of_removed_vertices(), 0);
    return self_intersections_near(m_tm, changed(), bad);
  }

private:
  Surface_mesh_3& m_tm;
  Surface_mesh_3::Property_map<Surface_mesh_3::Face_index, Corners> m_map;
};

/*!
 * Improves the triangles of `tm` with an angle under `min_angle` degrees:
 * needles lose their short edge (collapse, edges up to `collapse_length`),
 * caps are flipped (PMP's `remove_almost_degenerate_faces()`), and the
 * vertices of what is left, with their 1-rings, are relaxed in their tangent
 * planes. Undone entirely if it makes the surface self-intersect (tested on
 * the changed faces: `tm` is free of self-intersections on entry). Returns the
 * number of triangles still under `min_angle`.
 */
template <class TriangleMesh>
std::size_t improve_triangle_shapes(TriangleMesh& tm, double min_angle, double collapse_length)
{
  namespace PMP = CGAL::Polygon_mesh_processing;
  using face_descriptor = Surface_mesh_3::Face_index;
  using vertex_descriptor = Surface_mesh_3::Vertex_index;
  const auto bad_faces = [&]() {
    std::vector<face_descriptor> bad;
    for(face_descriptor fd : faces(tm))
      if(smallest_angle(tm, fd) < min_angle)
        bad.push_back(fd);
    return bad;
  };
  tm.collect_garbage();
  std::vector<face_descriptor> bad = bad_faces();
  if(bad.empty())
    return 0;
  const Surface_mesh_3 backup = tm;
  bool broken = false;
  {
    const Face_snapshot before(tm);
    // a needle: longest / shortest edge over 1 / (2 sin(min_angle / 2)), the
    // ratio of the isosceles triangle of apex min_angle; a cap: an angle over 120
    const double needle = 1.0 / (2.0 * std::sin(0.5 * min_angle * CGAL_PI / 180.0));
    for(int round = 0; round < 4 && !bad.empty(); ++round)
    {
      PMP::experimental::remove_almost_degenerate_faces(bad, tm, std::cos(120.0 * CGAL_PI / 180.0), needle,
                                                        collapse_length);
      tm.collect_garbage();
      std::vector<char> mark(num_vertices(tm), 0);
      for(face_descriptor fd : bad_faces())
        for(vertex_descriptor v : vertices_around_face(halfedge(fd, tm), tm))
        {
          mark[std::size_t(v)] = 1;
          for(vertex_descriptor w : vertices_around_target(halfedge(v, tm), tm))
            mark[std::size_t(w)] = 1;
        }
      std::vector<vertex_descriptor> relax;
      for(vertex_descriptor v : vertices(tm))
        if(mark[std::size_t(v)])
          relax.push_back(v);
      if(!relax.empty())
        PMP::tangential_relaxation(relax, tm, CGAL::parameters::number_of_iterations(3));
      bad = bad_faces();
    }
    // only the changed faces can intersect: `tm` was free of them on entry
    broken = before.self_intersects();
  }
  if(broken || !CGAL::is_valid_polygon_mesh(tm))
  {
    tm = backup;
    return bad_faces().size();
  }
  return bad.size();
}


/*!
 * \brief Inflates a balloon from `center` (radius `radius`) in the field `f`
 * (the smoothed indicator of the organ, 1 inside, 0 outside) until its
 * vertices sit on the level 0.5.
 *
 * Forces on a vertex p of outward normal n and shortest incident edge l:
 * - inflation pressure: a step of `max_step * l` along +n where f(p) > 0.5
 *   (inside the organ) and along -n where f(p) < 0.5;
 * - image force: near the boundary, where the gradient of f is significant,
 *   the step along n is the Newton step (0.5 - f) / (grad f . n) to the level
 *   0.5, so the front stops at the boundary instead of overshooting it;
 * - internal force: the tangential part of the umbrella operator, plus a
 *   small part of its normal component.
 * The whole step is capped at `max_step * l`. A step that folds a triangle or
 * creates a self-intersection is undone for the vertices involved (their
 * 1-rings) and the test is repeated, so every accepted state is free of
 * self-intersections; the same holds for re-meshing.
 *
 * Last, the fit: the same forces in the field `fit` (when given), whose
 * level 0.5 is the label boundary at voxel resolution (`sharp_indicator()`):
 * smoothing rounds off thin rims and narrow clefts of the label, which the
 * front, already near them, then follows.
 */
template <class Visitor>
Surface_mesh_3 inflate_balloon(const Field_sampler& f, const Field_sampler* fit, const std::vector<std::uint8_t>* fine,
                               const Volume_kernel::Point_3& center, double radius, const Balloon_parameters& prm,
                               Balloon_report& report, Visitor& visitor)
{
  namespace PMP = CGAL::Polygon_mesh_processing;
  using Point = Surface_kernel::Point_3;
  using Vector = Surface_kernel::Vector_3;
  using vertex_descriptor = Surface_mesh_3::Vertex_index;
  using face_descriptor = Surface_mesh_3::Face_index;

  const double target_length = prm.target_edge_length;
  Surface_mesh_3 tm;
  CGAL::make_icosahedron(tm, center, radius);
  // Loop subdivision projected back to the sphere, to the first level's edge
  // length (at least one step, so that the start is round).
  const double first = target_length * std::pow(2.0, prm.coarse_levels);
  for(int s = 0; s < 8; ++s)
  {
    double mean = 0;
    for(auto e : edges(tm))
      mean += PMP::edge_length(halfedge(e, tm), tm);
    mean /= double(num_edges(tm));
    if(s > 0 && mean <= first)
      break;
    CGAL::Subdivision_method_3::Loop_subdivision(tm);
    for(vertex_descriptor v : vertices(tm))
    {
      const Vector d = tm.point(v) - center;
      tm.point(v) = center + d * (radius / std::sqrt(d.squared_length()));
    }
  }

  std::vector<Point> old_positions;
  const auto intersecting_vertices = [&](std::vector<char>& bad) {
    std::vector<std::pair<face_descriptor, face_descriptor>> pairs;
    PMP::self_intersections(tm, std::back_inserter(pairs));
    for(const auto& fp : pairs)
      for(face_descriptor fd : {fp.first, fp.second})
        for(vertex_descriptor v : vertices_around_face(halfedge(fd, tm), tm))
          bad[std::size_t(v)] = 1;
    return !pairs.empty();
  };

  // Is the face in the fine region (by its centroid's voxel)?
  const Label_volume& vol = f.volume();
  const auto in_fine_region = [&](face_descriptor fd) {
    const auto h = halfedge(fd, tm);
    const Point c = CGAL::centroid(tm.point(source(h, tm)), tm.point(target(h, tm)), tm.point(target(next(h, tm), tm)));
    long idx[3];
    for(int a = 0; a < 3; ++a)
    {
      idx[a] = long(std::floor((c[a] - vol.origin[a]) / vol.spacing[a] + 0.5));
      if(idx[a] < 0 || idx[a] >= vol.n[a])
        return false;
    }
    return (*fine)[std::size_t(vol.id(idx[0], idx[1], idx[2]))] != 0;
  };
  bool adaptive = false; // the fit's two edge lengths
  const auto remesh = [&](double length, unsigned rounds) {
    Surface_mesh_3 backup = tm;
    const auto np = CGAL::parameters::number_of_iterations(rounds).number_of_relaxation_steps(3);
    if(adaptive)
    {
      // Each size re-meshes its own faces. CGAL 5.5's re-meshing of a face
      // subset assumes a patch border of simple loops: a set pinched at a
      // vertex breaks its walk along the border, so it is unpinched first;
      // and collapsing a border edge can shrink a hole of the patch to one
      // face, whose next border collapse mislabels the merged edges (an
      // assertion, or a wrong border without assertions), so border edges
      // are only split, never collapsed (holes never shrink).
      const auto patch = [&](bool fine_side) {
        tm.collect_garbage(); // the faces are indexed densely
        std::vector<char> in(num_faces(tm), 0);
        for(face_descriptor fd : faces(tm))
          in[std::size_t(fd)] = in_fine_region(fd) == fine_side;
        unpinch_face_set(tm, in);
        std::vector<face_descriptor> selected;
        for(face_descriptor fd : faces(tm))
          if(in[std::size_t(fd)])
            selected.push_back(fd);
        return selected;
      };
      PMP::isotropic_remeshing(patch(false), length, tm, np.collapse_constraints(false));
      PMP::isotropic_remeshing(patch(true), length * prm.fine_edge_ratio, tm, np.collapse_constraints(false));
    }
    else
      PMP::isotropic_remeshing(faces(tm), length, tm, np);
    tm.collect_garbage();
    ++report.remeshes;
    if(PMP::does_self_intersect(tm))
    {
      tm = std::move(backup);
      ++report.rejected_remeshes;
    }
  };

  // One iteration in the field `*field`: returns the RMS normal step, and the
  // largest one in `largest`.
  const Field_sampler* field = &f;
  double largest = 0;
  const auto iterate = [&](double level_length) {
    auto vnormals = tm.add_property_map<vertex_descriptor, Vector>("v:balloon_normal", CGAL::NULL_VECTOR).first;
    PMP::compute_vertex_normals(tm, vnormals);
    const std::size_t nv = num_vertices(tm);
    std::vector<Vector> step(nv, CGAL::NULL_VECTOR);
    double sum_sq = 0;
    largest = 0;
    for(vertex_descriptor v : vertices(tm))
    {
      const Point& p = tm.point(v);
      const Vector n = vnormals[v];
      double lmin = std::numeric_limits<double>::infinity();
      Vector umbrella = CGAL::NULL_VECTOR;
      int valence = 0;
      for(vertex_descriptor w : vertices_around_target(halfedge(v, tm), tm))
      {
        const Vector d = tm.point(w) - p;
        lmin = std::min(lmin, std::sqrt(d.squared_length()));
        umbrella = umbrella + d;
        ++valence;
      }
      umbrella = umbrella / double(std::max(valence, 1));
      const double cap = prm.max_step * std::min(lmin, level_length);
      std::array<double, 3> g;
      const double value = (*field)(p, g);
      const double gn = g[0] * n.x() + g[1] * n.y() + g[2] * n.z();
      double t;
      if(gn < -1e-3 / level_length) // image force: Newton step to the level 0.5
        t = (0.5 - value) / gn;
      else // pressure, signed by the image
        t = value >= 0.5 ? cap : -cap;
      t = std::max(-cap, std::min(cap, t));
      const double un = umbrella * n;
      const Vector ut = umbrella - un * n;
      Vector s = t * n + prm.tangential_smoothing * ut + prm.normal_smoothing * un * n;
      const double len = std::sqrt(s.squared_length());
      if(len > cap)
        s = s * (cap / len);
      step[std::size_t(v)] = s;
      sum_sq += t * t;
      largest = std::max(largest, std::abs(t));
    }
    tm.remove_property_map(vnormals);

    // Face normals before the move, to detect folds.
    std::vector<Vector> before(num_faces(tm));
    for(face_descriptor fd : faces(tm))
      before[std::size_t(fd)] = PMP::compute_face_normal(fd, tm);
    old_positions.assign(nv, Point(CGAL::ORIGIN)); // every entry is set below
    for(vertex_descriptor v : vertices(tm))
    {
      old_positions[std::size_t(v)] = tm.point(v);
      tm.point(v) = tm.point(v) + step[std::size_t(v)];
    }
    std::vector<char> bad(nv, 0);
    for(int round = 0; round < 6; ++round)
    {
      std::fill(bad.begin(), bad.end(), 0);
      bool any = false;
      for(face_descriptor fd : faces(tm))
      {
        const auto h = halfedge(fd, tm);
        const Vector nf = CGAL::cross_product(tm.point(target(h, tm)) - tm.point(source(h, tm)),
                                              tm.point(target(next(h, tm), tm)) - tm.point(source(h, tm)));
        if(nf * before[std::size_t(fd)] <= 0)
        {
          any = true;
          for(vertex_descriptor v : vertices_around_face(h, tm))
            bad[std::size_t(v)] = 1;
        }
      }
      if(!any && !PMP::does_self_intersect(tm))
        break;
      if(round == 5)
      {
        // give up on this iteration's moves
        for(vertex_descriptor v : vertices(tm))
          tm.point(v) = old_positions[std::size_t(v)];
        report.rejected_moves += nv;
        break;
      }
      if(!any)
        intersecting_vertices(bad);
      // undo the offending vertices and their 1-rings
      std::vector<char> ring = bad;
      for(vertex_descriptor v : vertices(tm))
        if(bad[std::size_t(v)])
          for(vertex_descriptor w : vertices_around_target(halfedge(v, tm), tm))
            ring[std::size_t(w)] = 1;
      for(vertex_descriptor v : vertices(tm))
        if(ring[std::size_t(v)] && tm.point(v) != old_positions[std::size_t(v)])
        {
          tm.point(v) = old_positions[std::size_t(v)];
          ++report.rejected_moves;
        }
    }
    return std::sqrt(sum_sq / double(nv));
  };

  report.converged = false;
  report.levels = 0;
  int done = 0;
  const int budget = std::max(prm.max_iterations, 1);
  visitor.on_progress("balloon", 0, std::size_t(budget));
  for(int level = prm.coarse_levels; level >= 0 && done < budget; --level)
  {
    const double length = target_length * std::pow(2.0, level);
    ++report.levels;
    // A level never asks for fewer than ~200 triangles, so that a small
    // start is not collapsed by the re-meshing.
    const auto level_edge = [&]() {
      const double area = CGAL::to_double(PMP::area(tm));
      return std::max(target_length, std::min(length, std::sqrt(area / (0.433 * 200))));
    };
    remesh(level_edge(), 2);
    bool level_converged = false;
    // each level gets its share of what is left of the budget
    const int level_end = done + (budget - done) / (level + 1);
    for(int it = 1; done < level_end; ++it)
    {
      const double l = level_edge();
      const double rms = iterate(l);
      ++done;
      visitor.on_progress("balloon", std::size_t(done), std::size_t(budget));
      if(visitor.should_stop())
      {
        report.cancelled = true;
        report.iterations = done;
        return tm;
      }
      // converged once the front no longer moves at this level's final size
      if(rms < prm.tolerance * l && l >= length * 0.999 && it > 2)
      {
        level_converged = true;
        break;
      }
      if(it % std::max(prm.remesh_every, 1) == 0)
        remesh(l, 1);
    }
    report.converged = level_converged && level == 0;
  }
  // The fit to the label at voxel resolution, re-meshed as the front moves
  // into what the smoothing had rounded off.
  if(fit && prm.fit_iterations > 0)
  {
    field = fit;
    adaptive = fine != nullptr && prm.fine_edge_ratio > 0 && prm.fine_edge_ratio < 1;
    remesh(target_length, 2);
    for(int it = 1; it <= prm.fit_iterations; ++it)
    {
      iterate(target_length);
      ++report.fit_iterations;
      if(visitor.should_stop())
      {
        report.cancelled = true;
        report.iterations = done;
        return tm;
      }
      // the fit changes the front locally: it is done when no vertex moves
      if(largest < prm.tolerance * target_length && it > 2)
        break;
      if(it % std::max(prm.remesh_every, 1) == 0)
        remesh(target_length, 1);
    }
  }
  // Final shaping at the target length, then let the front settle on the
  // boundary again without re-meshing.
  remesh(target_length, 3);
  for(int it = 0; it < 20 && done < budget + 20; ++it, ++done)
    if(iterate(target_length) < prm.tolerance * target_length)
      break;
  report.iterations = done;
  // the two edge lengths of the fit meet with a few poor triangles
  if(adaptive)
    improve_triangle_shapes(tm, 25.0, target_length);
  return tm;
}


/// The faces of a surface in voxel units, as an AABB tree for distance
/// queries (all of them, or those that a filter keeps).
struct Voxel_surface_tree
{
  using K = Surface_kernel;
  using Triangle = K::Triangle_3;
  using Primitive = CGAL::AABB_triangle_primitive<K, std::vector<Triangle>::const_iterator>;
  using Tree = CGAL::AABB_tree<CGAL::AABB_traits<K, Primitive>>;
  std::vector<Triangle> soup;
  std::vector<Surface_mesh_3::Face_index> face;
  Tree tree;
  double longest_edge = 0; ///< of the faces kept

  template <class ToVoxel, class Keep>
  void build(const Surface_mesh_3& tm, const ToVoxel& to_voxel, const Keep& keep)
  {
    soup.clear();
    face.clear();
    double l2 = 0;
    for(auto fd : faces(tm))
    {
      const auto h = halfedge(fd, tm);
      const Triangle t(to_voxel(tm.point(source(h, tm))), to_voxel(tm.point(target(h, tm))),
                       to_voxel(tm.point(target(next(h, tm), tm))));
      if(!keep(t))
        continue;
      for(int i = 0; i < 3; ++i)
        l2 = std::max(l2, CGAL::squared_distance(t[i], t[(i + 1) % 3]));
      soup.push_back(t);
      face.push_back(fd);
    }
    longest_edge = std::sqrt(l2);
    tree.clear();
    tree.insert(soup.cbegin(), soup.cend());
    if(!soup.empty())
      tree.accelerate_distance_queries();
  }
  Surface_mesh_3::Face_index face_of(std::vector<Triangle>::const_iterator it) const
  {
    return face[std::size_t(it - soup.cbegin())];
  }
};

/*!
 * \brief The pull to the label boundary: the last step of the balloon, after
 * butterfly subdivision, for what the fields' forces leave (one-slice steps
 * that the front approaches as a chamfer, rims thinner than its triangles).
 *
 * The label boundary is the marching iso-surface of `v` (through the
 * midpoints between inside and outside voxel centres); distances are in
 * voxels (each axis divided by its spacing). Each round:
 * 1. finds the label-boundary points (the iso-surface's vertices) farther
 *    than `distance` from the surface, the far points, and the surface's
 *    vertices farther than it from the label boundary, the far vertices;
 * 2. re-meshes the faces within two voxels of them (of a far point's closest
 *    surface point) to edges of `fine_length` (world units) so that the
 *    surface can bend there; undone if it self-intersects;
 * 3. moves the surface toward them, in three steps: a far point q at
 *    distance d from its closest surface point c asks for the displacement
 *    (q - c)(1 - distance / (2 d)) at c (q ends at half the pull distance),
 *    a far vertex likewise toward its closest label-boundary point; the
 *    vertices within max(1.5, 2 |displacement|) voxels (at most 2) take it
 *    with a smooth fall-off, averaged over the requests that reach them.
 *    Moves that fold a triangle or make the surface self-intersect are undone
 *    for the vertices involved and their 1-rings (`self_intersections_near()`)
 *    and the test repeats: every accepted state is free of self-intersections;
 * 4. improves the triangles under `min_angle` (`improve_triangle_shapes()`).
 * It stops when nothing is far, or after `rounds` rounds. The first search
 * tests every label-boundary point and surface vertex; those after the moves
 * of a round, the label points that were then within half `distance` of
 * being far and the vertices, both within 2.5 voxels of a place that was
 * pulled (where the surface changed); when they find nothing, a search of
 * everything confirms it, so that the counts after are over everything then.
 */
template <class TriangleMesh>
Boundary_pull_report pull_to_label_boundary(TriangleMesh& tm, const Label_volume& v, double distance,
                                            int rounds, double fine_length, double min_angle)
{
  namespace PMP = CGAL::Polygon_mesh_processing;
  using K = Surface_kernel;
  using Point = K::Point_3;
  using Vector = K::Vector_3;
  using Triangle = K::Triangle_3;
  using vertex_descriptor = Surface_mesh_3::Vertex_index;
  using face_descriptor = Surface_mesh_3::Face_index;
  Boundary_pull_report report;
  tm.collect_garbage();
  if(rounds <= 0 || v.count == 0 || is_empty(tm))
    return report;

  // Voxel units: voxel centre (i, j, k) of the crop is the point (i, j, k).
  const auto to_voxel = [&](const Point& p) {
    return Point((p.x() - v.origin[0]) / v.spacing[0], (p.y() - v.origin[1]) / v.spacing[1],
                 (p.z() - v.origin[2]) / v.spacing[2]);
  };
  const auto to_world = [&](const Vector& d) {
    return Vector(d.x() * v.spacing[0], d.y() * v.spacing[1], d.z() * v.spacing[2]);
  };
  std::vector<Volume_kernel::Point_3> boundary_points;
  std::vector<std::array<std::size_t, 3>> boundary_triangles;
  marching_tetrahedra(v, boundary_points, boundary_triangles);
  std::vector<Point> label_points;
  label_points.reserve(boundary_points.size());
  for(const auto& p : boundary_points)
    label_points.push_back(to_voxel(p));
  // Whether a point is within `distance` of the label boundary, by an upper
  // bound of its distance: the midpoints of the mixed axis edges of voxel
  // centres are on the boundary (every cube edge is an edge of the 5-tet
  // split of marching_tetrahedra()); those of its cell first, then of the
  // 4 x 4 x 4 centres around it. False: do not know.
  const auto near_label = [&](const Point& u) {
    long i0[3];
    for(int a = 0; a < 3; ++a)
      i0[a] = long(std::floor(u[a]));
    const double d2 = distance * distance;
    const auto mixed_edge_near = [&](long i, long j, long k, int a) {
      long q[3] = {i, j, k};
      if(!v.inside(q[0], q[1], q[2]) == !v.inside(q[0] + (a == 0), q[1] + (a == 1), q[2] + (a == 2)))
        return false;
      double m[3] = {double(i), double(j), double(k)};
      m[a] += 0.5;
      return (u[0] - m[0]) * (u[0] - m[0]) + (u[1] - m[1]) * (u[1] - m[1]) + (u[2] - m[2]) * (u[2] - m[2]) <= d2;
    };
    for(int a = 0; a < 3; ++a)
      for(int c = 0; c < 4; ++c)
      {
        long p[3] = {i0[0], i0[1], i0[2]};
        p[(a + 1) % 3] += c & 1;
        p[(a + 2) % 3] += c >> 1;
        if(mixed_edge_near(p[0], p[1], p[2], a))
          return true;
      }
    for(long k = i0[2] - 1; k <= i0[2] + 2; ++k)
      for(long j = i0[1] - 1; j <= i0[1] + 2; ++j)
        for(long i = i0[0] - 1; i <= i0[0] + 2; ++i)
          for(int a = 0; a < 3; ++a)
            if(mixed_edge_near(i, j, k, a))
              return true;
    return false;
  };

  // Where the surface was pulled, on the voxel grid of the crop: 2 within
  // `inner` voxels (max norm) of a pulled place (searched again), 1 within
  // `outer` (in the local tree).
  const double inner = 2.5, outer = 5.5;
  std::vector<std::uint8_t> pulled(v.size(), 0);
  const auto pulled_at = [&](const Point& u) {
    long i[3];
    for(int a = 0; a < 3; ++a)
    {
      i[a] = long(std::floor(u[a] + 0.5));
      if(i[a] < 0 || i[a] >= v.n[a])
        return 0;
    }
    return int(pulled[std::size_t(v.id(i[0], i[1], i[2]))]);
  };
  const auto mark_pulled = [&](const Point& c) {
    long lo[3], hi[3];
    for(int a = 0; a < 3; ++a)
    {
      lo[a] = std::max(0L, long(std::ceil(c[a] - outer)));
      hi[a] = std::min(v.n[a] - 1, long(std::floor(c[a] + outer)));
    }
    for(long k = lo[2]; k <= hi[2]; ++k)
      for(long j = lo[1]; j <= hi[1]; ++j)
        for(long i = lo[0]; i <= hi[0]; ++i)
        {
          std::uint8_t& g = pulled[std::size_t(v.id(i, j, k))];
          const double dm =
            std::max({std::abs(double(i) - c[0]), std::abs(double(j) - c[1]), std::abs(double(k) - c[2])});
          g = std::max(g, std::uint8_t(dm <= inner ? 2 : 1));
        }
  };

  // A request: move the surface at `at` (voxel units) by `by`, spreading
  // from the vertices of `from`.
  struct Request
  {
    Point at;
    Vector by;
    face_descriptor from;
  };
  const double goal = 0.5 * distance; // where a far element should end
  std::vector<std::size_t> candidates; // label points worth testing again
  Voxel_surface_tree local, whole;
  bool whole_valid = false;
  std::size_t far_label = 0, far_surface = 0;
  double worst_label = 0;
  // Searches the far points and vertices: everywhere (`all`), or near the
  // pulled places; `local` then holds the faces there.
  const auto find_far = [&](bool all) {
    std::vector<Request> requests;
    far_label = far_surface = 0;
    worst_label = 0;
    whole_valid = false;
    if(all)
      local.build(tm, to_voxel, [](const Triangle&) { return true; });
    else
      local.build(tm, to_voxel, [&](const Triangle& t) { return pulled_at(t[0]) || pulled_at(t[1]) || pulled_at(t[2]); });
    // a point within `inner` of a pulled place is at least `sure` from the
    // faces left out of `local`
    const double sure = outer - inner - local.longest_edge;
    const auto closest = [&](const Point& q) {
      if(!local.soup.empty())
      {
        const auto cp = local.tree.closest_point_and_primitive(q);
        if(all || (sure > 0 && CGAL::squared_distance(q, cp.first) <= sure * sure))
          return std::make_pair(cp.first, local.face_of(cp.second));
      }
      if(!whole_valid)
      {
        whole.build(tm, to_voxel, [](const Triangle&) { return true; });
        whole_valid = true;
      }
      const auto cp = whole.tree.closest_point_and_primitive(q);
      return std::make_pair(cp.first, whole.face_of(cp.second));
    };
    if(all)
    {
      candidates.resize(label_points.size());
      for(std::size_t i = 0; i < label_points.size(); ++i)
        candidates[i] = i;
    }
    std::vector<std::size_t> kept;
    for(std::size_t i : candidates)
    {
      const Point& q = label_points[i];
      if(!all && pulled_at(q) != 2)
      {
        kept.push_back(i); // not tested: unchanged there
        continue;
      }
      const auto cp = closest(q);
      const double d = std::sqrt(CGAL::squared_distance(q, cp.first));
      worst_label = std::max(worst_label, d);
      if(d > goal)
        kept.push_back(i);
      if(d > distance)
      {
        ++far_label;
        requests.push_back({cp.first, (q - cp.first) * (1 - goal / d), cp.second});
      }
    }
    candidates.swap(kept);
    std::vector<vertex_descriptor> unsure;
    for(vertex_descriptor w : vertices(tm))
      if((all || pulled_at(to_voxel(tm.point(w))) == 2) && !near_label(to_voxel(tm.point(w))))
        unsure.push_back(w);
    if(!unsure.empty())
    {
      // the label boundary's triangles with a vertex within `reach` voxels
      // (max norm) of an unsure vertex; an answer nearer than reach - 1 (a
      // triangle spans less than a voxel) is the true one, a farther one is
      // far anyway and still a point of the boundary to aim at
      const double reach = distance + 2;
      std::vector<std::uint8_t> near(v.size(), 0);
      for(vertex_descriptor w : unsure)
      {
        const Point c = to_voxel(tm.point(w));
        long lo[3], hi[3];
        for(int a = 0; a < 3; ++a)
        {
          lo[a] = std::max(0L, long(std::ceil(c[a] - reach)));
          hi[a] = std::min(v.n[a] - 1, long(std::floor(c[a] + reach)));
        }
        for(long k = lo[2]; k <= hi[2]; ++k)
          for(long j = lo[1]; j <= hi[1]; ++j)
            for(long i = lo[0]; i <= hi[0]; ++i)
              near[std::size_t(v.id(i, j, k))] = 1;
      }
      const auto near_at = [&](const Point& u) {
        for(int a = 0; a < 3; ++a)
          if(u[a] < 0 || u[a] > double(v.n[a] - 1))
            return false;
        return near[std::size_t(v.id(long(u[0]), long(u[1]), long(u[2])))] != 0; // the cell's first corner
      };
      std::vector<Triangle> label_soup;
      for(const auto& t : boundary_triangles)
        if(near_at(label_points[t[0]]) || near_at(label_points[t[1]]) || near_at(label_points[t[2]]))
        {
          const Triangle tr(label_points[t[0]], label_points[t[1]], label_points[t[2]]);
          if(!tr.is_degenerate())
            label_soup.push_back(tr);
        }
      if(!label_soup.empty())
      {
        Voxel_surface_tree::Tree label_tree(label_soup.cbegin(), label_soup.cend());
        label_tree.accelerate_distance_queries();
        for(vertex_descriptor w : unsure)
        {
          const Point p = to_voxel(tm.point(w));
          const Point c = label_tree.closest_point(p);
          const double d = std::sqrt(CGAL::squared_distance(p, c));
          if(d > distance)
          {
            ++far_surface;
            requests.push_back({p, (c - p) * (1 - goal / d), face(halfedge(w, tm), tm)});
          }
        }
      }
    }
    return requests;
  };

  // Moves the surface as the requests ask; returns the vertex moves kept.
  const auto move = [&](const std::vector<Request>& requests) {
    const std::size_t nv = num_vertices(tm);
    std::vector<Vector> sum(nv, CGAL::NULL_VECTOR);
    std::vector<double> weight(nv, 0), top(nv, 0);
    std::vector<std::size_t> stamp(nv, 0);
    std::vector<vertex_descriptor> touched, front;
    std::size_t visit = 0;
    for(const Request& r : requests)
    {
      const double radius = std::min(2.0, std::max(1.5, 2 * std::sqrt(r.by.squared_length())));
      ++visit;
      front.clear();
      for(vertex_descriptor w : vertices_around_face(halfedge(r.from, tm), tm))
        stamp[std::size_t(w)] = visit, front.push_back(w);
      // breadth first over the vertices within `radius` of r.at
      for(std::size_t k = 0; k < front.size(); ++k)
      {
        const vertex_descriptor w = front[k];
        const double t = std::sqrt(CGAL::squared_distance(to_voxel(tm.point(w)), r.at)) / radius;
        if(t >= 1 && k >= 3)
          continue;
        const double wt = t < 1 ? (1 - t * t) * (1 - t * t) : 0;
        if(wt > 0)
        {
          if(weight[std::size_t(w)] == 0)
            touched.push_back(w);
          sum[std::size_t(w)] = sum[std::size_t(w)] + wt * r.by;
          weight[std::size_t(w)] += wt;
          top[std::size_t(w)] = std::max(top[std::size_t(w)], wt);
        }
        for(vertex_descriptor u : vertices_around_target(halfedge(w, tm), tm))
          if(stamp[std::size_t(u)] != visit)
            stamp[std::size_t(u)] = visit, front.push_back(u);
      }
    }
    if(touched.empty())
      return std::size_t(0);
    const auto normal = [&](face_descriptor fd) {
      const auto h = halfedge(fd, tm);
      const Point& a = tm.point(source(h, tm));
      return CGAL::cross_product(tm.point(target(h, tm)) - a, tm.point(target(next(h, tm), tm)) - a);
    };
    std::vector<Vector> before(num_faces(tm), CGAL::NULL_VECTOR);
    std::vector<char> face_mark(num_faces(tm), 0);
    std::vector<face_descriptor> moved_faces;
    std::vector<Point> old_position(nv);
    for(vertex_descriptor w : touched)
    {
      for(face_descriptor fd : faces_around_target(halfedge(w, tm), tm))
        if(!face_mark[std::size_t(fd)])
        {
          face_mark[std::size_t(fd)] = 1;
          moved_faces.push_back(fd);
          before[std::size_t(fd)] = normal(fd);
        }
      const std::size_t i = std::size_t(w);
      old_position[i] = tm.point(w);
      tm.point(w) = tm.point(w) + to_world(sum[i] * (top[i] / weight[i]));
    }
    const auto moved = [&](vertex_descriptor w) {
      return weight[std::size_t(w)] > 0 && tm.point(w) != old_position[std::size_t(w)];
    };
    std::vector<char> bad(nv, 0);
    std::size_t kept = touched.size();
    for(int round = 0; round < 6; ++round)
    {
      std::fill(bad.begin(), bad.end(), 0);
      std::vector<face_descriptor> live; // the faces with a moved vertex
      bool any = false;
      for(face_descriptor fd : moved_faces)
      {
        bool m = false;
        for(vertex_descriptor w : vertices_around_face(halfedge(fd, tm), tm))
          m = m || moved(w);
        if(!m)
          continue;
        live.push_back(fd);
        if(normal(fd) * before[std::size_t(fd)] <= 0) // folded
        {
          any = true;
          for(vertex_descriptor w : vertices_around_face(halfedge(fd, tm), tm))
            bad[std::size_t(w)] = 1;
        }
      }
      if(!any)
        any = self_intersections_near(tm, live, bad);
      if(!any)
        break;
      // undo the offending vertices and their 1-rings (all of them at the end)
      std::vector<char> ring = bad;
      for(vertex_descriptor w : touched)
        if(bad[std::size_t(w)])
          for(vertex_descriptor u : vertices_around_target(halfedge(w, tm), tm))
            ring[std::size_t(u)] = 1;
      for(vertex_descriptor w : touched)
        if((ring[std::size_t(w)] || round == 5) && moved(w))
        {
          tm.point(w) = old_position[std::size_t(w)];
          ++report.rejected_moves;
          --kept;
        }
    }
    return kept;
  };

  std::vector<Request> requests = find_far(true);
  report.far_label_before = far_label;
  report.far_surface_before = far_surface;
  report.label_to_surface_before = worst_label;
  // rounds while something is far; once the local searches find nothing,
  // one search everywhere confirms it (or gives the next round its work)
  bool confirmed = true;
  for(int round = 0;; ++round)
  {
    if(requests.empty() && !confirmed)
    {
      requests = find_far(true);
      confirmed = true;
    }
    if(requests.empty() || round == rounds)
      break;
    confirmed = false;
    ++report.rounds;
    // 1. finer triangles around the far elements
    std::vector<char> mark(num_faces(tm), 0);
    std::vector<face_descriptor> region;
    std::vector<std::vector<Triangle>::const_iterator> hits;
    for(const Request& r : requests)
    {
      mark_pulled(r.at);
      const double h = 2.0;
      hits.clear();
      local.tree.all_intersected_primitives(
        CGAL::Bbox_3(r.at.x() - h, r.at.y() - h, r.at.z() - h, r.at.x() + h, r.at.y() + h, r.at.z() + h),
        std::back_inserter(hits));
      for(const auto& it : hits)
        mark[std::size_t(local.face_of(it))] = 1;
    }
    unpinch_face_set(tm, mark);
    for(face_descriptor fd : faces(tm))
      if(mark[std::size_t(fd)])
        region.push_back(fd);
    {
      const Surface_mesh_3 backup = tm;
      bool broken = false;
      {
        const Face_snapshot before(tm);
        // split, collapse, flip; the remesher's relaxation would visit every
        // vertex of the surface, so the patch is relaxed here instead
        // (border edges only split: see the fit's re-meshing in inflate_balloon)
        PMP::isotropic_remeshing(
          region, fine_length, tm,
          CGAL::parameters::number_of_iterations(2).number_of_relaxation_steps(0).collapse_constraints(false));
        tm.collect_garbage();
        const std::vector<face_descriptor> patch = before.changed();
        std::vector<char> in_patch(num_vertices(tm), 0);
        std::vector<vertex_descriptor> relax;
        for(face_descriptor fd : patch)
          for(vertex_descriptor w : vertices_around_face(halfedge(fd, tm), tm))
            if(!in_patch[std::size_t(w)])
              in_patch[std::size_t(w)] = 1, relax.push_back(w);
        PMP::tangential_relaxation(relax, tm, CGAL::parameters::number_of_iterations(3));
        broken = before.self_intersects();
      }
      if(broken)
      {
        tm = backup;
        ++report.rejected_refinements;
      }
      else
        report.refined_faces += region.size();
    }
    // 2. the moves, re-aimed after each step
    for(int step = 0; step < 3; ++step)
    {
      requests = find_far(false);
      if(requests.empty())
        break;
      report.moved_vertices += move(requests);
    }
    // 3. the triangles the moves made poor
    improve_triangle_shapes(tm, min_angle, fine_length);
    tm.collect_garbage();
    requests = find_far(false);
  }
  report.far_label_after = far_label;
  report.far_surface_after = far_surface;
  report.label_to_surface_after = worst_label;
  return report;
}

} // namespace internal
} // namespace RevisedDelaunay

#endif // REVISED_DELAUNAY_INTERNAL_BALLOON_H
