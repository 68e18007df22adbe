// The balloon (Cohen 1991; paper §3.1): an icosphere inflated inside the
// organ until it hugs the boundary, re-meshed as it grows, never allowed to
// self-intersect.
#ifndef REVISED_DELAUNAY_INTERNAL_BALLOON_H
#define REVISED_DELAUNAY_INTERNAL_BALLOON_H

#include <RevisedDelaunay/Errors.h>
#include <RevisedDelaunay/Surface_mesh_3.h>
#include <RevisedDelaunay/internal/label_volume.h>

#include <CGAL/AABB_face_graph_triangle_primitive.h>
#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/Polygon_mesh_processing/compute_normal.h>
#include <CGAL/Polygon_mesh_processing/measure.h>
#include <CGAL/Polygon_mesh_processing/remesh.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <CGAL/Real_timer.h>
#include <CGAL/boost/graph/generators.h>
#include <CGAL/boost/graph/iterator.h>
#include <CGAL/subdivision_method_3.h>

#include <algorithm>
#include <array>
#include <cmath>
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
  /// Final fit to the label boundary (experimental, off by default: it
  /// brings the liver's Hausdorff distance from 3.3 to 1.9 voxels with sigma
  /// 0.5, but its triangles fall to an 8 degree smallest angle): boundary
  /// points farther than `fit_distance` voxels (each axis in its own voxel
  /// units) from the balloon pull the nearest triangle toward them, for at
  /// most `fit_rounds` moves.
  int fit_rounds = 0;
  double fit_distance = 0.9;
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
  int fit_rounds = 0;               ///< moves of the final fit to the label boundary
  std::size_t fit_far_points = 0;   ///< boundary points still farther than fit_distance after it
  double seed[3] = {0, 0, 0};
  double initial_radius = 0;
};

namespace internal {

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
 * Last, the fit: the points `boundary` of the label boundary (world units)
 * that are farther than `fit_distance` voxels from the balloon pull the
 * vertices of their nearest triangle toward them, with the same safeguards.
 * Smoothing of the field rounds off thin rims and narrow clefts of the
 * label that the pressure and image forces alone cannot reach.
 */
template <class Visitor>
Surface_mesh_3 inflate_balloon(const Field_sampler& f, const Volume_kernel::Point_3& center, double radius,
                               const Balloon_parameters& prm, Balloon_report& report, Visitor& visitor,
                               const std::vector<Volume_kernel::Point_3>& boundary = {})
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

  const auto remesh = [&](double length, unsigned rounds) {
    Surface_mesh_3 backup = tm;
    PMP::isotropic_remeshing(faces(tm), length, tm,
                             CGAL::parameters::number_of_iterations(rounds).number_of_relaxation_steps(3));
    tm.collect_garbage();
    ++report.remeshes;
    if(PMP::does_self_intersect(tm))
    {
      tm = std::move(backup);
      ++report.rejected_remeshes;
    }
  };

  // One iteration: returns the RMS normal step. A vertex with a non-null
  // `pull` follows it (and the tangential smoothing) instead of the image.
  bool relax_only = false;
  const auto iterate = [&](double level_length, const std::vector<Vector>* pull) {
    auto vnormals = tm.add_property_map<vertex_descriptor, Vector>("v:balloon_normal", CGAL::NULL_VECTOR).first;
    PMP::compute_vertex_normals(tm, vnormals);
    const std::size_t nv = num_vertices(tm);
    std::vector<Vector> step(nv, CGAL::NULL_VECTOR);
    double sum_sq = 0;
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
      if(relax_only)
      {
        // tangential smoothing alone: evens out triangles, keeps the shape
        Vector s = prm.tangential_smoothing * (umbrella - (umbrella * n) * n);
        const double len = std::sqrt(s.squared_length());
        if(len > cap)
          s = s * (cap / len);
        step[std::size_t(v)] = s;
        continue;
      }
      if(pull && (*pull)[std::size_t(v)] != CGAL::NULL_VECTOR)
      {
        Vector s = (*pull)[std::size_t(v)] + prm.tangential_smoothing * (umbrella - (umbrella * n) * n);
        const double len = std::sqrt(s.squared_length());
        if(len > cap)
          s = s * (cap / len);
        // a pull never takes a vertex clearly off the organ's boundary (a
        // point of the far side of a thin wall or cleft could ask for that)
        std::array<double, 3> gq;
        const double there = f(p + s, gq);
        const double sn = s * n;
        if(!((sn > 0 && there < 0.1) || (sn < 0 && there > 0.9)))
        {
          step[std::size_t(v)] = s;
          sum_sq += s.squared_length();
          continue;
        }
      }
      std::array<double, 3> g;
      const double value = f(p, g);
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

  // The fit to the label boundary (see above). Distances are measured with
  // each axis in its voxel units, as the Hausdorff criterion is.
  const auto fit = [&](const std::vector<Volume_kernel::Point_3>& targets) {
    using Primitive = CGAL::AABB_face_graph_triangle_primitive<Surface_mesh_3>;
    using Tree = CGAL::AABB_tree<CGAL::AABB_traits<Surface_kernel, Primitive>>;
    const auto& sp = f.volume().spacing;
    const auto voxel_distance = [&](const Vector& d) {
      const double x = d.x() / sp[0], y = d.y() / sp[1], z = d.z() / sp[2];
      return std::sqrt(x * x + y * y + z * z);
    };
    // Only the points that were not close last time are queried again, with
    // a full pass every few rounds (the front moves little per round).
    std::vector<std::size_t> active(targets.size());
    for(std::size_t i = 0; i < targets.size(); ++i)
      active[i] = i;
    for(int round = 0; round < prm.fit_rounds; ++round)
    {
      if(round > 0 && round % 10 == 0)
      {
        remesh(target_length, 1);
        active.resize(targets.size());
        for(std::size_t i = 0; i < targets.size(); ++i)
          active[i] = i;
      }
      Tree tree(faces(tm).first, faces(tm).second, tm);
      tree.accelerate_distance_queries();
      const std::size_t nv = num_vertices(tm);
      std::vector<Vector> pull(nv, CGAL::NULL_VECTOR);
      std::vector<double> weight(nv, 0);
      std::vector<std::size_t> still;
      std::size_t far = 0;
      for(std::size_t i : active)
      {
        const Point& q = targets[i];
        const auto hit = tree.closest_point_and_primitive(q);
        const Vector d = q - hit.first;
        const double dv = voxel_distance(d);
        if(dv > 0.5 * prm.fit_distance)
          still.push_back(i);
        if(dv <= prm.fit_distance)
          continue;
        ++far;
        for(vertex_descriptor v : vertices_around_face(halfedge(hit.second, tm), tm))
        {
          // the nearer corner of the triangle is pulled harder
          const double w = 1.0 / (1e-9 + std::sqrt(CGAL::squared_distance(tm.point(v), hit.first)));
          pull[std::size_t(v)] = pull[std::size_t(v)] + w * d;
          weight[std::size_t(v)] += w;
        }
      }
      active.swap(still);
      report.fit_far_points = far;
      if(far == 0)
        break;
      for(std::size_t i = 0; i < nv; ++i)
        if(weight[i] > 0)
          pull[i] = pull[i] / weight[i];
      // spread half of it to the 1-ring, so that the front bulges instead of spiking
      std::vector<Vector> spread = pull;
      for(vertex_descriptor v : vertices(tm))
        if(weight[std::size_t(v)] == 0)
        {
          Vector sum = CGAL::NULL_VECTOR;
          int k = 0;
          for(vertex_descriptor w : vertices_around_target(halfedge(v, tm), tm))
            if(weight[std::size_t(w)] > 0)
              sum = sum + pull[std::size_t(w)], ++k;
          if(k > 0)
            spread[std::size_t(v)] = 0.5 * sum / double(k);
        }
      iterate(target_length, &spread);
      ++report.fit_rounds;
    }
    // the pulls stretch triangles: re-mesh fully, as after the balloon (undone
    // if it self-intersects), then relax tangentially
    if(report.fit_rounds > 0)
    {
      remesh(target_length, 3);
      relax_only = true;
      for(int it = 0; it < 10; ++it)
        iterate(target_length, nullptr);
      relax_only = false;
    }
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
      const double rms = iterate(l, nullptr);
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
  // Final shaping at the target length, then let the front settle on the
  // boundary again without re-meshing.
  remesh(target_length, 3);
  for(int it = 0; it < 20 && done < budget + 20; ++it, ++done)
    if(iterate(target_length, nullptr) < prm.tolerance * target_length)
      break;
  report.iterations = done;
  if(!boundary.empty() && prm.fit_rounds > 0)
    fit(boundary);
  return tm;
}

} // namespace internal
} // namespace RevisedDelaunay

#endif // REVISED_DELAUNAY_INTERNAL_BALLOON_H
