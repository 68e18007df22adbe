// The balloon (Cohen 1991; paper §3.1): an icosphere inflated inside the
// organ until it hugs the boundary, re-meshed as it grows, never allowed to
// self-intersect.
#ifndef REVISED_DELAUNAY_INTERNAL_BALLOON_H
#define REVISED_DELAUNAY_INTERNAL_BALLOON_H

#include <RevisedDelaunay/Errors.h>
#include <RevisedDelaunay/Surface_mesh_3.h>
#include <RevisedDelaunay/internal/label_volume.h>

#include <CGAL/Polygon_mesh_processing/compute_normal.h>
#include <CGAL/Polygon_mesh_processing/measure.h>
#include <CGAL/Polygon_mesh_processing/remesh.h>
#include <CGAL/Polygon_mesh_processing/repair_degeneracies.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <CGAL/Polygon_mesh_processing/tangential_relaxation.h>
#include <CGAL/Real_timer.h>
#include <CGAL/boost/graph/generators.h>
#include <CGAL/boost/graph/iterator.h>
#include <CGAL/subdivision_method_3.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstddef>
#include <limits>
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
 * Improves the triangles of `tm` with an angle under `min_angle` degrees:
 * needles lose their short edge (collapse, edges up to `collapse_length`),
 * caps are flipped (PMP's `remove_almost_degenerate_faces()`), and the
 * vertices of what is left, with their 1-rings, are relaxed in their tangent
 * planes. Undone entirely if it makes the surface self-intersect. Returns the
 * number of triangles still under `min_angle`.
 */
inline std::size_t improve_triangle_shapes(Surface_mesh_3& tm, double min_angle, double collapse_length)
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
  std::vector<face_descriptor> bad = bad_faces();
  if(bad.empty())
    return 0;
  const Surface_mesh_3 backup = tm;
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
  if(PMP::does_self_intersect(tm) || !CGAL::is_valid_polygon_mesh(tm))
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
      std::vector<face_descriptor> coarse, small;
      for(face_descriptor fd : faces(tm))
        (in_fine_region(fd) ? small : coarse).push_back(fd);
      PMP::isotropic_remeshing(coarse, length, tm, np);
      tm.collect_garbage();
      small.clear();
      for(face_descriptor fd : faces(tm))
        if(in_fine_region(fd))
          small.push_back(fd);
      PMP::isotropic_remeshing(small, length * prm.fine_edge_ratio, tm, np);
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
    old_positions.assign(nv, Point());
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

} // namespace internal
} // namespace RevisedDelaunay

#endif // REVISED_DELAUNAY_INTERNAL_BALLOON_H
