// The organ's iso-surface, of any topology (paper §3.1's alternative to the
// balloon): marching tetrahedra on the 5-tet split of the cubes of voxel
// centres, of the label mask (the label's boundary) or of the trilinear
// interpolant of a gray-level image at its threshold; the components too small
// to matter dropped; remeshed to an edge length and projected back onto the
// level. Also what checks it independently of any mesh: the volume inside the
// trilinear iso-surface, sampled from the intensities, and a finer reference
// iso-surface for the Hausdorff distance.
#ifndef REVISED_DELAUNAY_INTERNAL_ISO_SURFACE_H
#define REVISED_DELAUNAY_INTERNAL_ISO_SURFACE_H

#include <RevisedDelaunay/Surface_mesh_3.h>
#include <RevisedDelaunay/internal/image/label_volume.h>
#include <RevisedDelaunay/internal/space_disassembling/cube_split.h>

#include <CGAL/Polygon_mesh_processing/bbox.h>
#include <CGAL/Polygon_mesh_processing/connected_components.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Polygon_mesh_processing/remesh.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <unordered_map>
#include <vector>

namespace RevisedDelaunay {
namespace internal {

/*!
 * Gives `v` the intensities of `image` over its crop and the threshold
 * `level`, and makes its mask `intensity >= level`. Crop voxels outside the
 * image get a value below the level (the image is taken to be outside there).
 */
inline void attach_intensity(Label_volume& v, const Voxel_image_3& image, double level)
{
  double lowest = level;
  for(float x : image.values)
    if(x < lowest) // NaN compares false: skipped
      lowest = x;
  const float below = float(lowest - 1.0 - 1e-3 * std::abs(level));
  v.intensity.assign(v.size(), below);
  v.level = level;
  v.count = 0;
  for(long k = 0; k < v.n[2]; ++k)
    for(long j = 0; j < v.n[1]; ++j)
      for(long i = 0; i < v.n[0]; ++i)
      {
        const long gi = i + v.offset[0], gj = j + v.offset[1], gk = k + v.offset[2];
        const std::size_t id = std::size_t(v.id(i, j, k));
        if(gi >= 0 && gj >= 0 && gk >= 0 && gi < long(image.dims[0]) && gj < long(image.dims[1]) &&
           gk < long(image.dims[2]))
        {
          const float x = image.value(std::size_t(gi), std::size_t(gj), std::size_t(gk));
          if(!std::isnan(x)) // a NaN voxel (no data) is outside
            v.intensity[id] = x;
        }
        v.mask[id] = double(v.intensity[id]) >= level ? 1 : 0;
        v.count += v.mask[id];
      }
}

/// The field whose level set the iso-surface is: the intensities, or the mask as 0 / 1.
inline std::vector<float> level_field(const Label_volume& v)
{
  if(!v.intensity.empty())
    return v.intensity;
  return std::vector<float>(v.mask.begin(), v.mask.end());
}

/// Trilinear interpolant of `field` over the crop at voxel coordinates `u` (crop indices).
inline double trilinear_at(const Label_volume& v, const std::vector<float>& field, const double u[3])
{
  long i0[3];
  double t[3];
  for(int a = 0; a < 3; ++a)
  {
    i0[a] = std::min(std::max(long(std::floor(u[a])), 0L), v.n[a] - 2);
    t[a] = u[a] - double(i0[a]);
  }
  double val = 0;
  for(int c = 0; c < 8; ++c)
  {
    const int a = c & 1, b = (c >> 1) & 1, d = (c >> 2) & 1;
    val += double(field[std::size_t(v.id(i0[0] + a, i0[1] + b, i0[2] + d))]) * (a ? t[0] : 1 - t[0]) *
           (b ? t[1] : 1 - t[1]) * (d ? t[2] : 1 - t[2]);
  }
  return val;
}

/*!
 * Where the iso-surface crosses the edge from crop voxel `a` (inside) to `b`
 * (outside): the midpoint for a label; for intensities, the root of the
 * trilinear interpolant along the edge (linear along a cube edge, quadratic
 * along a face diagonal: either way a single root between a sign change), by
 * bisection, kept `margin` (fraction of the edge) away from the ends so that
 * a sample at the level cannot make a triangle degenerate.
 */
inline Volume_kernel::Point_3 edge_crossing(const Label_volume& v, long a, long b)
{
  const auto pa = v.ijk(a), pb = v.ijk(b);
  double t = 0.5;
  if(!v.intensity.empty())
  {
    const auto f = [&](double s) {
      const double u[3] = {double(pa[0]) + s * double(pb[0] - pa[0]), double(pa[1]) + s * double(pb[1] - pa[1]),
                           double(pa[2]) + s * double(pb[2] - pa[2])};
      return trilinear_at(v, v.intensity, u) - v.level;
    };
    double lo = 0, hi = 1; // f(lo) >= 0 > f(hi)
    for(int it = 0; it < 48; ++it)
    {
      const double mid = 0.5 * (lo + hi);
      (f(mid) >= 0 ? lo : hi) = mid;
    }
    constexpr double margin = 1e-2;
    t = std::min(std::max(0.5 * (lo + hi), margin), 1 - margin);
  }
  const auto p = v.point(pa[0], pa[1], pa[2]), q = v.point(pb[0], pb[1], pb[2]);
  return Volume_kernel::Point_3(p.x() + t * (q.x() - p.x()), p.y() + t * (q.y() - p.y()), p.z() + t * (q.z() - p.z()));
}

/*!
 * The iso-surface of `v` by marching tetrahedra on the 5-tet split of each
 * cube of voxel centres (the split of cube_split.h, conforming between
 * neighbours): a vertex on every edge between an inside and an outside
 * corner (edge_crossing()). Each vertex is on its own edge, so the result is
 * a closed 2-manifold that does not cross itself, of whatever topology the
 * organ has; a label's vertices are edge midpoints. Triangles are oriented
 * from inside to outside.
 */
inline void marching_tetrahedra(const Label_volume& v, std::vector<Volume_kernel::Point_3>& points,
                                std::vector<std::array<std::size_t, 3>>& triangles)
{
  points.clear();
  triangles.clear();
  std::unordered_map<std::uint64_t, std::size_t> on_edge;
  const std::uint64_t N = std::uint64_t(v.size());
  const auto crossing = [&](long in, long out) {
    const std::uint64_t key = in < out ? std::uint64_t(in) * N + std::uint64_t(out) : std::uint64_t(out) * N + std::uint64_t(in);
    const auto it = on_edge.find(key);
    if(it != on_edge.end())
      return it->second;
    points.push_back(edge_crossing(v, in, out));
    on_edge.emplace(key, points.size() - 1);
    return points.size() - 1;
  };
  const auto add = [&](std::size_t p0, std::size_t p1, std::size_t p2, const Volume_kernel::Vector_3& outward) {
    const auto nrm = CGAL::cross_product(points[p1] - points[p0], points[p2] - points[p0]);
    if(nrm * outward < 0)
      std::swap(p1, p2);
    triangles.push_back({{p0, p1, p2}});
  };
  for(long k = 0; k + 1 < v.n[2]; ++k)
    for(long j = 0; j + 1 < v.n[1]; ++j)
      for(long i = 0; i + 1 < v.n[0]; ++i)
      {
        long corner[8];
        int inside = 0;
        for(int c = 0; c < 8; ++c)
        {
          corner[c] = v.id(i + (c & 1), j + ((c >> 1) & 1), k + ((c >> 2) & 1));
          inside += v.mask[std::size_t(corner[c])];
        }
        if(inside == 0 || inside == 8)
          continue;
        for(const auto& tet : cube_five_tets(((i + j + k) & 1) != 0))
        {
          long in[4], out[4];
          int ni = 0, no = 0;
          for(int c : tet)
            (v.mask[std::size_t(corner[c])] ? in[ni++] : out[no++]) = corner[c];
          if(ni == 0 || no == 0)
            continue;
          // outward direction: from the inside corners' centroid to the outside ones'
          Volume_kernel::Vector_3 dir = CGAL::NULL_VECTOR;
          for(int a = 0; a < no; ++a)
          {
            const auto p = v.ijk(out[a]);
            dir = dir + (v.point(p[0], p[1], p[2]) - CGAL::ORIGIN) / double(no);
          }
          for(int a = 0; a < ni; ++a)
          {
            const auto p = v.ijk(in[a]);
            dir = dir - (v.point(p[0], p[1], p[2]) - CGAL::ORIGIN) / double(ni);
          }
          if(ni == 1)
            add(crossing(in[0], out[0]), crossing(in[0], out[1]), crossing(in[0], out[2]), dir);
          else if(no == 1)
            add(crossing(in[0], out[0]), crossing(in[1], out[0]), crossing(in[2], out[0]), dir);
          else
          {
            // quad ac, ad, bd, bc cut along ac-bd
            const std::size_t ac = crossing(in[0], out[0]), ad = crossing(in[0], out[1]);
            const std::size_t bd = crossing(in[1], out[1]), bc = crossing(in[1], out[0]);
            add(ac, ad, bd, dir);
            add(ac, bd, bc, dir);
          }
        }
      }
}

/// What iso_surface() and remesh_iso_surface() did.
struct Iso_surface_report
{
  std::size_t components = 0;         ///< of the marching surface
  std::size_t dropped_components = 0; ///< outer shells enclosing less than the minimum volume (specks)
  double dropped_volume = 0;          ///< their enclosed volumes, in voxels (taken from the organ)
  std::size_t filled_cavities = 0;    ///< inner shells enclosing less than the minimum volume
  double filled_volume = 0;           ///< their enclosed volumes, in voxels (added to the organ)
  double edge_length = 0;             ///< of the remeshing that was kept (0: not remeshed)
  int remesh_attempts = 0;            ///< rounds, each leaving more faces as they are around a crossing
  std::size_t kept_faces = 0;         ///< marching faces left as they are (near thin parts)
  double max_vertex_distance = 0;     ///< of the final surface: largest |f - level| / |grad f| over its vertices, voxels
};

/*!
 * The marching surface of `v`, without its components that enclose less than
 * `min_component_voxels` voxel volumes (specks of noise; an inner shell that
 * small is a cavity filled), the largest one excepted (a tiny organ is still
 * an organ). Every other component is kept, whatever its genus or nesting.
 */
template <class Volume>
Surface_mesh_3 iso_surface(const Volume& v, double min_component_voxels, Iso_surface_report& report)
{
  namespace PMP = CGAL::Polygon_mesh_processing;
  std::vector<Volume_kernel::Point_3> points;
  std::vector<std::array<std::size_t, 3>> triangles;
  marching_tetrahedra(v, points, triangles);
  Surface_mesh_3 sm;
  PMP::polygon_soup_to_polygon_mesh(points, triangles, sm);
  std::vector<std::size_t> component(num_faces(sm));
  report.components = PMP::connected_components(sm, CGAL::make_property_map(component));
  // enclosed volume of each component, about the crop's centre (less cancellation)
  const auto c = v.point(v.n[0] / 2, v.n[1] / 2, v.n[2] / 2);
  std::vector<double> volume(report.components, 0.0);
  for(auto f : faces(sm))
  {
    auto h = halfedge(f, sm);
    const auto a = sm.point(source(h, sm)) - c, b = sm.point(target(h, sm)) - c,
               d = sm.point(target(next(h, sm), sm)) - c;
    volume[component[std::size_t(f)]] += CGAL::determinant(a, b, d) / 6.0;
  }
  std::vector<Surface_mesh_3::Face_index> drop;
  std::vector<char> dropped(report.components, 0);
  std::size_t largest = 0;
  for(std::size_t k = 0; k < report.components; ++k)
    if(std::abs(volume[k]) > std::abs(volume[largest]))
      largest = k;
  for(std::size_t k = 0; k < report.components; ++k)
    if(k != largest && std::abs(volume[k]) < min_component_voxels * v.voxel_volume())
    {
      // marching faces point out of the organ, so a cavity's shell encloses
      // a negative volume: removing it fills the cavity, it takes nothing
      dropped[k] = 1;
      if(volume[k] < 0)
      {
        ++report.filled_cavities;
        report.filled_volume += -volume[k] / v.voxel_volume();
      }
      else
      {
        ++report.dropped_components;
        report.dropped_volume += volume[k] / v.voxel_volume();
      }
    }
  if(report.dropped_components + report.filled_cavities > 0)
  {
    for(auto f : faces(sm))
      if(dropped[component[std::size_t(f)]])
        drop.push_back(f);
    for(auto f : drop)
      CGAL::Euler::remove_face(halfedge(f, sm), sm);
  }
  sm.collect_garbage();
  return sm;
}

/*!
 * `p` moved onto the level set of the trilinear interpolant `f` (Newton
 * steps along the gradient, each at most half a voxel, halved while they
 * overshoot; it stops where none gets closer). Local, so a vertex stays on its own sheet of a thin
 * plate. `distance` gets the remaining |f - level| / |grad f| in voxels (the
 * gradient measured per voxel).
 */
inline Surface_kernel::Point_3 project_point_to_level(Surface_kernel::Point_3 p, const Field_sampler& f, double level,
                                                      double& distance)
{
  const Label_volume& v = f.volume();
  const double step_cap = 0.5 * std::min({v.spacing[0], v.spacing[1], v.spacing[2]});
  std::array<double, 3> g;
  double r = f(p, g) - level;
  for(int it = 0; it < 12 && r != 0; ++it)
  {
    const double g2 = g[0] * g[0] + g[1] * g[1] + g[2] * g[2];
    if(!(g2 > 0))
      break;
    double s = r / g2, len = std::abs(s) * std::sqrt(g2);
    if(len > step_cap)
      s *= step_cap / len;
    // the interpolant's gradient jumps across cell faces: halve a step that overshoots
    bool closer = false;
    for(int half = 0; half < 12 && !closer; ++half, s *= 0.5)
    {
      const Surface_kernel::Point_3 q(p.x() - s * g[0], p.y() - s * g[1], p.z() - s * g[2]);
      std::array<double, 3> gq;
      const double rq = f(q, gq) - level;
      if(std::abs(rq) < std::abs(r))
        p = q, r = rq, g = gq, closer = true;
    }
    if(!closer)
      break;
  }
  const double gv = std::sqrt(g[0] * g[0] * v.spacing[0] * v.spacing[0] + g[1] * g[1] * v.spacing[1] * v.spacing[1] +
                              g[2] * g[2] * v.spacing[2] * v.spacing[2]);
  distance = gv > 0 ? std::abs(r) / gv : (r == 0 ? 0.0 : 1.0);
  return p;
}

/// Every vertex of `sm` onto the level (project_point_to_level()); returns the largest remaining distance, voxels.
template <class TriangleMesh>
double project_to_level(TriangleMesh& sm, const Field_sampler& f, double level)
{
  double worst = 0, d = 0;
  for(auto vd : vertices(sm))
  {
    sm.point(vd) = project_point_to_level(sm.point(vd), f, level, d);
    worst = std::max(worst, d);
  }
  return worst;
}

/// The largest |f - level| / |grad f| over the vertices of `sm`, in voxels, nothing moved.
template <class TriangleMesh>
double level_distance(const TriangleMesh& sm, const Field_sampler& f, double level)
{
  const Label_volume& v = f.volume();
  double worst = 0;
  for(auto vd : vertices(sm))
  {
    std::array<double, 3> g;
    const double r = std::abs(f(sm.point(vd), g) - level);
    const double gv = std::sqrt(g[0] * g[0] * v.spacing[0] * v.spacing[0] + g[1] * g[1] * v.spacing[1] * v.spacing[1] +
                                g[2] * g[2] * v.spacing[2] * v.spacing[2]);
    if(r > 0)
      worst = std::max(worst, gv > 0 ? r / gv : std::numeric_limits<double>::infinity());
  }
  return worst;
}

/// The projection isotropic remeshing applies after each of its steps: onto
/// the level, locally, rather than onto the closest point of the input
/// surface, which across a plate thinner than an edge is the other side.
struct Level_projection
{
  const Surface_mesh_3* mesh;
  const Field_sampler* field;
  double level;
  Surface_kernel::Point_3 operator()(Surface_mesh_3::Vertex_index v) const
  {
    double d = 0;
    return project_point_to_level(mesh->point(v), *field, level, d);
  }
};

/*!
 * Grows the face set `in` (by face index) until, around every vertex, its
 * faces form at most one fan, so that the border of the patch given to
 * `PMP::isotropic_remeshing()` is not pinched at a vertex (its border walk
 * assumes it). The complement then has the same property.
 */
template <class TriangleMesh>
void unpinch_face_set(const TriangleMesh& tm, std::vector<char>& in)
{
  for(bool changed = true; changed;)
  {
    changed = false;
    for(auto v : vertices(tm))
    {
      int runs = 0;
      bool any = false, all = true;
      for(auto h : halfedges_around_target(halfedge(v, tm), tm))
      {
        const bool a = in[std::size_t(face(h, tm))] != 0;
        const bool b = in[std::size_t(face(opposite(next(h, tm), tm), tm))] != 0; // the next face around v
        any = any || a;
        all = all && a;
        runs += (a && !b);
      }
      if(any && !all && runs > 1)
      {
        for(auto fd : faces_around_target(halfedge(v, tm), tm))
          in[std::size_t(fd)] = 1;
        changed = true;
      }
    }
  }
}

/*!
 * Isotropic remeshing of `sm` to `edge_length` (CGAL), its projections onto
 * the level of `v`'s trilinear field (Level_projection), every vertex
 * projected once more at the end. Where that makes the surface cross itself
 * (two sides of a plate thinner than an edge, or touching within a fraction
 * of a voxel), the faces of `sm` within 2, then 4, ... edge lengths of the
 * crossing are left as they are and the rest is remeshed again, from `sm`,
 * up to `rounds` times; `report.kept_faces` counts the faces so left. If no
 * round gives an embedded surface, `sm` keeps its triangles, its vertices
 * projected. Returns whether a remeshing was kept.
 */
template <class TriangleMesh>
bool remesh_iso_surface(TriangleMesh& sm, const Label_volume& v, double edge_length, int iterations,
                        int rounds, Iso_surface_report& report)
{
  namespace PMP = CGAL::Polygon_mesh_processing;
  using face_descriptor = Surface_mesh_3::Face_index;
  sm.collect_garbage();
  const Field_sampler f(v, level_field(v));
  std::vector<char> in(num_faces(sm), 1); // the faces of sm to remesh
  std::vector<CGAL::Bbox_3> face_box;
  for(face_descriptor fd : faces(sm))
    face_box.push_back(PMP::face_bbox(fd, sm));
  for(int round = 0; round < rounds; ++round)
  {
    report.remesh_attempts = round + 1;
    unpinch_face_set(sm, in);
    Surface_mesh_3 work = sm;
    std::vector<face_descriptor> patch;
    for(face_descriptor fd : faces(work))
      if(in[std::size_t(fd)])
        patch.push_back(fd);
    if(patch.empty())
      break;
    // the patch border is split but never collapsed (doc/image_segmentation.md, the balloon's fit)
    PMP::isotropic_remeshing(patch, edge_length, work,
                             CGAL::parameters::number_of_iterations(iterations)
                               .projection_functor(Level_projection{&work, &f, v.level})
                               .collapse_constraints(false));
    work.collect_garbage();
    const double distance = project_to_level(work, f, v.level);
    std::vector<std::pair<face_descriptor, face_descriptor>> crossing;
    PMP::self_intersections(work, std::back_inserter(crossing));
    if(crossing.empty() && CGAL::is_closed(work))
    {
      sm = std::move(work);
      report.edge_length = edge_length;
      report.max_vertex_distance = distance;
      report.kept_faces = std::size_t(std::count(in.begin(), in.end(), 0));
      return true;
    }
    // leave the input as it is around the crossings, a wider margin each round
    const double margin = 2.0 * (round + 1) * edge_length;
    std::vector<CGAL::Bbox_3> bad;
    for(const auto& fp : crossing)
      for(face_descriptor fd : {fp.first, fp.second})
      {
        const CGAL::Bbox_3 b = PMP::face_bbox(fd, work);
        bad.emplace_back(b.xmin() - margin, b.ymin() - margin, b.zmin() - margin, b.xmax() + margin,
                         b.ymax() + margin, b.zmax() + margin);
      }
    if(bad.empty()) // not closed, yet no crossing: keep everything
      std::fill(in.begin(), in.end(), 0);
    for(std::size_t k = 0; k < face_box.size(); ++k)
      if(in[k])
        for(const CGAL::Bbox_3& b : bad)
          if(CGAL::do_overlap(face_box[k], b))
          {
            in[k] = 0;
            break;
          }
  }
  report.kept_faces = num_faces(sm);
  Surface_mesh_3 work = sm;
  const double distance = project_to_level(work, f, v.level);
  if(!PMP::does_self_intersect(work))
    sm = std::move(work), report.max_vertex_distance = distance;
  return false;
}

/*!
 * The volume inside the trilinear iso-surface of `v`'s intensities (where the
 * interpolant is at or above the level), from the samples alone: a cube of
 * voxel centres whose 8 corners agree is all in or all out (the interpolant is
 * a convex combination of them); a mixed one is sampled at `n`^3 points of a
 * midpoint rule. In world units.
 */
inline double trilinear_inside_volume(const Label_volume& v, int n = 16)
{
  const std::vector<float> field = level_field(v);
  double cells = 0;
  for(long k = 0; k + 1 < v.n[2]; ++k)
    for(long j = 0; j + 1 < v.n[1]; ++j)
      for(long i = 0; i + 1 < v.n[0]; ++i)
      {
        int in = 0;
        for(int c = 0; c < 8; ++c)
          in += double(field[std::size_t(v.id(i + (c & 1), j + ((c >> 1) & 1), k + ((c >> 2) & 1)))]) >= v.level;
        if(in == 0 || in == 8)
        {
          cells += (in == 8) ? 1.0 : 0.0;
          continue;
        }
        std::size_t count = 0;
        for(int a = 0; a < n; ++a)
          for(int b = 0; b < n; ++b)
            for(int d = 0; d < n; ++d)
            {
              const double u[3] = {double(i) + (a + 0.5) / n, double(j) + (b + 0.5) / n, double(k) + (d + 0.5) / n};
              count += trilinear_at(v, field, u) >= v.level;
            }
        cells += double(count) / double(n * n * n);
      }
  return cells * v.voxel_volume();
}

/*!
 * The iso-surface of `v`'s trilinear field on a grid `factor` times finer
 * (the interpolant sampled at the fine nodes, then marching tetrahedra): a
 * reference closer to the trilinear iso-surface than the marching surface
 * the segmentation starts from, made without it. `factor` is lowered until
 * the fine grid has at most 2^26 nodes.
 */
inline void fine_iso_surface(const Label_volume& v, int factor, std::vector<Volume_kernel::Point_3>& points,
                             std::vector<std::array<std::size_t, 3>>& triangles)
{
  // at most 2^26 fine nodes (about 0.5 GB with the marching's edge table)
  while(factor > 1 && double(v.n[0] * factor) * double(v.n[1] * factor) * double(v.n[2] * factor) > double(1 << 26))
    --factor;
  const std::vector<float> field = level_field(v);
  Label_volume fine;
  for(int a = 0; a < 3; ++a)
  {
    fine.n[a] = (v.n[a] - 1) * factor + 1;
    fine.spacing[a] = v.spacing[a] / factor;
    fine.origin[a] = v.origin[a];
  }
  fine.level = v.level;
  fine.intensity.resize(fine.size());
  fine.mask.resize(fine.size());
  for(long k = 0; k < fine.n[2]; ++k)
    for(long j = 0; j < fine.n[1]; ++j)
      for(long i = 0; i < fine.n[0]; ++i)
      {
        const double u[3] = {double(i) / factor, double(j) / factor, double(k) / factor};
        const std::size_t id = std::size_t(fine.id(i, j, k));
        fine.intensity[id] = float(trilinear_at(v, field, u));
        fine.mask[id] = double(fine.intensity[id]) >= fine.level;
      }
  marching_tetrahedra(fine, points, triangles);
}

} // namespace internal
} // namespace RevisedDelaunay

#endif // REVISED_DELAUNAY_INTERNAL_ISO_SURFACE_H
