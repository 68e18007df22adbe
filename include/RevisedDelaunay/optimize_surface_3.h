// Surface optimization to the granularity (paper §3.2): before meshing, a
// surface much sparser than the interior spacing h is refined by adaptive
// butterfly subdivision, one much denser is simplified by edge collapse, so
// that boundary and interior tetrahedra have comparable sizes.
#ifndef REVISED_DELAUNAY_OPTIMIZE_SURFACE_3_H
#define REVISED_DELAUNAY_OPTIMIZE_SURFACE_3_H

#include <RevisedDelaunay/Errors.h>
#include <RevisedDelaunay/butterfly_subdivision.h>
#include <RevisedDelaunay/Surface_mesh_3.h>
#include <RevisedDelaunay/space_disassembling_mesh_3.h>

#include <CGAL/Polygon_mesh_processing/bbox.h>
#include <CGAL/Polygon_mesh_processing/remesh.h>
#include <CGAL/Polygon_mesh_processing/repair_degeneracies.h>
#include <CGAL/Polygon_mesh_processing/measure.h>
#include <CGAL/Polygon_mesh_processing/orientation.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <CGAL/Real_timer.h>
#include <CGAL/Surface_mesh_simplification/Policies/Edge_collapse/Edge_length_cost.h>
#include <CGAL/Surface_mesh_simplification/Policies/Edge_collapse/Edge_length_stop_predicate.h>
#include <CGAL/Surface_mesh_simplification/Policies/Edge_collapse/LindstromTurk_placement.h>
#include <CGAL/Surface_mesh_simplification/Policies/Edge_collapse/Midpoint_placement.h>
#include <CGAL/Surface_mesh_simplification/edge_collapse.h>
#include <CGAL/boost/graph/helpers.h>

#include <boost/optional.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <sstream>
#include <utility>
#include <string>
#include <type_traits>
#include <vector>

namespace RevisedDelaunay {

/// What `optimize_surface_3()` may do (CLI strings none|refine|simplify|auto|remesh).
enum class Surface_mode
{
  none,     ///< keep the surface as it is
  refine,   ///< adaptive butterfly subdivision of the faces longer than h
  simplify, ///< edge collapse of the edges much shorter than h
  automatic, ///< refine, simplify or nothing, from the median edge length
  remesh     ///< isotropic remeshing to edges of remesh_ratio * h (input vertices not kept)
};

/// The CLI spelling of `mode`.
inline std::string to_string(Surface_mode mode)
{
  switch(mode)
  {
  case Surface_mode::none: return "none";
  case Surface_mode::refine: return "refine";
  case Surface_mode::simplify: return "simplify";
  case Surface_mode::automatic: return "auto";
  case Surface_mode::remesh: return "remesh";
  }
  return "?";
}

/// Parses none|refine|simplify|auto|remesh. \throws Input_error (`invalid_parameter`).
inline Surface_mode surface_mode_from_string(const std::string& s)
{
  for(Surface_mode m : {Surface_mode::none, Surface_mode::refine, Surface_mode::simplify, Surface_mode::automatic,
                        Surface_mode::remesh})
    if(s == to_string(m))
      return m;
  throw Input_error(Input_error_kind::invalid_parameter,
                    "unknown surface mode '" + s + "' (expected none, refine, simplify or auto)");
}

/*!
 * \brief Settings of `optimize_surface_3()`. The ratios are relative to
 * `target_edge_length` (h); their defaults are measured in
 * doc/surface_optimization.md.
 */
struct Surface_optimization_options
{
  Surface_mode mode = Surface_mode::automatic;
  /// The interior spacing h (see `granularity_spacing()`); must be > 0
  /// unless `mode` is `none`.
  double target_edge_length = 0;
  /// `automatic` refines when the median edge length exceeds sparse_ratio * h.
  double sparse_ratio = 1.25;
  /// `automatic` simplifies when the median edge length is below dense_ratio * h.
  double dense_ratio = 0.25;
  /// Refinement splits the faces with an edge longer than refine_ratio * h,
  /// round after round, until none is left.
  double refine_ratio = 1.0;
  /// Simplification collapses the edges shorter than simplify_ratio * h.
  double simplify_ratio = 0.35;
  /// Simplification is undone (and retried gentler) if it changes the
  /// volume by more than this fraction.
  double max_volume_change = 0.02;
  /// `remesh` aims at edges of remesh_ratio * h (CGAL's isotropic_remeshing,
  /// `remesh_iterations` rounds of split, collapse, flip and smoothing).
  double remesh_ratio = 0.35;
  int remesh_iterations = 5;
  /// Caps of the refinement: rounds, and faces of the result.
  int max_refine_rounds = 8;
  std::size_t max_faces = 2000000;
};

/// What `optimize_surface_3()` did.
struct Surface_optimization_report
{
  Surface_mode requested = Surface_mode::automatic;
  /// "none", "refine (2 butterfly rounds)", "simplify (7798 -> 2100 faces)".
  std::string applied = "none";
  std::size_t input_vertices = 0, input_faces = 0, output_vertices = 0, output_faces = 0;
  double input_mean_edge = 0, output_mean_edge = 0;
  double input_median_edge = 0, output_median_edge = 0;
  double seconds = 0;
  std::vector<std::string> notices;
};

/*!
 * \brief The interior spacing h of the grid-based meshers at granularity
 * `granularity`: the longest side of the surface's bounding box divided by
 * the granularity (the cube edge of Space-Disassembling).
 * \throws Input_error for a granularity out of range or an empty surface.
 */
template <class TriangleMesh>
double granularity_spacing(const TriangleMesh& surface, int granularity)
{
  internal::check_granularity(granularity);
  if(num_vertices(surface) == 0)
    throw Input_error(Input_error_kind::empty_input, "the surface has no vertex");
  return internal::Cube_grid(CGAL::Polygon_mesh_processing::bbox(surface), granularity).h;
}

namespace internal {

struct Edge_length_summary
{
  double mean = 0, median = 0, max = 0;
};

inline Edge_length_summary edge_length_summary(const Surface_mesh_3& tm)
{
  std::vector<double> l;
  l.reserve(tm.number_of_edges());
  for(auto e : tm.edges())
    l.push_back(std::sqrt(CGAL::to_double(CGAL::squared_distance(tm.point(tm.vertex(e, 0)), tm.point(tm.vertex(e, 1))))));
  Edge_length_summary s;
  if(l.empty())
    return s;
  for(double x : l)
    s.mean += x;
  s.mean /= double(l.size());
  s.max = *std::max_element(l.begin(), l.end());
  auto mid = l.begin() + l.size() / 2;
  std::nth_element(l.begin(), mid, l.end());
  s.median = *mid;
  return s;
}

/// Empty if `tm` is a closed, manifold, outward-oriented triangle surface
/// without self-intersection; otherwise what is wrong with it.
template <class TriangleMesh>
std::string surface_defect(const TriangleMesh& tm)
{
  namespace PMP = CGAL::Polygon_mesh_processing;
  if(!CGAL::is_valid_polygon_mesh(tm) || !CGAL::is_triangle_mesh(tm))
    return "not a valid triangle mesh";
  if(!CGAL::is_closed(tm))
    return "not closed";
  if(PMP::does_self_intersect(tm))
    return "self-intersecting";
  if(!PMP::is_outward_oriented(tm))
    return "not outward oriented";
  return {};
}

/*!
 * Edge-collapse filter: rejects a collapse that turns a triangle of the star
 * by more than `max_normal_angle` degrees, makes one flat or worse than
 * `min_quality` (4 sqrt(3) area / sum of squared edges, 1 for equilateral)
 * when it was better before, or makes the new star cross the triangles
 * around it (exact predicates). What is left to chance is a crossing with a
 * farther part of the surface, which the caller checks globally.
 */
class Sound_collapse_filter
{
  using K = Surface_kernel;
  using Point = K::Point_3;
  using Vertex = Surface_mesh_3::Vertex_index;
  struct Tri
  {
    std::array<Vertex, 3> v; // Vertex() is the new vertex
    std::array<Point, 3> p;
  };

public:
  Sound_collapse_filter(double max_normal_angle_degrees, double min_quality)
    : m_min_cos(std::cos(max_normal_angle_degrees * 3.14159265358979323846 / 180.0)), m_min_quality(min_quality)
  {}

  template <class Profile>
  boost::optional<typename Profile::Point> operator()(const Profile& profile,
                                                      boost::optional<typename Profile::Point> op) const
  {
    if(!op)
      return op;
    const auto& vpm = profile.vertex_point_map();
    const auto& triangles = profile.triangles();
    auto it = triangles.begin();
    // The first triangles are those of the collapsed edge: they disappear.
    if(profile.left_face_exists())
      ++it;
    if(profile.right_face_exists())
      ++it;
    const Point q2 = *op;
    std::vector<Tri> star;
    for(; it != triangles.end(); ++it)
    {
      // v1 is the vertex that moves to the placement.
      const Point& p = get(vpm, it->v0);
      const Point& q = get(vpm, it->v1);
      const Point& r = get(vpm, it->v2);
      if(CGAL::collinear(p, q2, r))
        return boost::none;
      const K::Vector_3 n1 = CGAL::cross_product(q - p, r - p), n2 = CGAL::cross_product(q2 - p, r - p);
      const double d = CGAL::to_double(n1 * n2);
      const double l1 = std::sqrt(CGAL::to_double(n1.squared_length())),
                   l2 = std::sqrt(CGAL::to_double(n2.squared_length()));
      if(!(d > m_min_cos * l1 * l2))
        return boost::none;
      const double qn = quality(p, q2, r);
      if(qn < m_min_quality && qn < quality(p, q, r))
        return boost::none;
      star.push_back({{it->v0, Vertex(), it->v2}, {p, q2, r}});
    }

    // The triangles around the star: faces at a link vertex that survive.
    const Surface_mesh_3& tm = profile.surface_mesh();
    const Vertex v0 = profile.v0(), v1 = profile.v1();
    std::vector<Surface_mesh_3::Face_index> ring;
    for(Vertex w : profile.link())
      for(auto f : CGAL::faces_around_target(tm.halfedge(w), tm))
      {
        if(f == Surface_mesh_3::null_face())
          continue;
        bool in_star = false;
        for(Vertex u : CGAL::vertices_around_face(tm.halfedge(f), tm))
          in_star = in_star || u == v0 || u == v1;
        if(!in_star)
          ring.push_back(f);
      }
    std::sort(ring.begin(), ring.end());
    ring.erase(std::unique(ring.begin(), ring.end()), ring.end());

    for(std::size_t i = 0; i < star.size(); ++i)
    {
      for(std::size_t j = i + 1; j < star.size(); ++j)
        if(cross(star[i], star[j]))
          return boost::none;
      for(auto f : ring)
      {
        Tri t;
        int k = 0;
        for(Vertex u : CGAL::vertices_around_face(tm.halfedge(f), tm))
        {
          t.v[k] = u;
          t.p[k] = get(vpm, u);
          ++k;
        }
        if(cross(star[i], t))
          return boost::none;
      }
    }
    return op;
  }

private:
  /// Whether two triangles of a surface meet other than in the vertices and
  /// the edge they share.
  static bool cross(const Tri& a, const Tri& b)
  {
    int shared = 0, sa = -1, sb = -1;
    for(int i = 0; i < 3; ++i)
      for(int j = 0; j < 3; ++j)
        if(a.v[i] == b.v[j])
        {
          ++shared;
          sa = i;
          sb = j;
        }
    if(shared == 0)
      return CGAL::do_intersect(K::Triangle_3(a.p[0], a.p[1], a.p[2]), K::Triangle_3(b.p[0], b.p[1], b.p[2]));
    if(shared == 1)
    {
      // Generic position: they cross iff an edge opposite to the shared
      // vertex meets the other triangle.
      return CGAL::do_intersect(K::Segment_3(a.p[(sa + 1) % 3], a.p[(sa + 2) % 3]),
                                K::Triangle_3(b.p[0], b.p[1], b.p[2])) ||
             CGAL::do_intersect(K::Segment_3(b.p[(sb + 1) % 3], b.p[(sb + 2) % 3]),
                                K::Triangle_3(a.p[0], a.p[1], a.p[2]));
    }
    // Shared edge: they overlap iff coplanar with the two free vertices on
    // the same side of it.
    int fa = 0, fb = 0;
    for(int i = 0; i < 3; ++i)
    {
      if(a.v[i] != b.v[0] && a.v[i] != b.v[1] && a.v[i] != b.v[2])
        fa = i;
      if(b.v[i] != a.v[0] && b.v[i] != a.v[1] && b.v[i] != a.v[2])
        fb = i;
    }
    const Point& e0 = a.p[(fa + 1) % 3];
    const Point& e1 = a.p[(fa + 2) % 3];
    return CGAL::coplanar(e0, e1, a.p[fa], b.p[fb]) &&
           CGAL::coplanar_orientation(e0, e1, a.p[fa], b.p[fb]) == CGAL::POSITIVE;
  }

  static double quality(const Point& a, const Point& b, const Point& c)
  {
    const double s = CGAL::to_double(CGAL::squared_distance(a, b) + CGAL::squared_distance(b, c) +
                                     CGAL::squared_distance(c, a));
    const double area2 = std::sqrt(CGAL::to_double(CGAL::cross_product(b - a, c - a).squared_length()));
    return s > 0 ? 2.0 * std::sqrt(3.0) * area2 / s : 0.0;
  }

  double m_min_cos, m_min_quality;
};

inline std::string format_length(double x)
{
  std::ostringstream s;
  s.precision(4);
  s << x;
  return s.str();
}

/*!
 * Butterfly points overshoot where the surface is thin or sharp. The new
 * vertices of intersecting faces slide toward the midpoints of their edges
 * (halfway, then fully) until no face intersects: with every new vertex at
 * its midpoint the round is a linear subdivision, which adds no
 * intersection to a surface free of them. `parents` holds (new vertex,
 * edge endpoints). Returns the number of vertices moved, or -1 if
 * intersections remain after the allotted sweeps.
 */
template <class TriangleMesh>
long pull_toward_midpoints(TriangleMesh& tm,
                           const std::vector<std::array<Surface_mesh_3::Vertex_index, 3>>& parents)
{
  using Vertex = Surface_mesh_3::Vertex_index;
  constexpr std::size_t none = std::size_t(-1);
  std::vector<std::size_t> slot(tm.number_of_vertices(), none);
  std::vector<Surface_kernel::Point_3> butterfly(parents.size());
  std::vector<double> blend(parents.size(), 0.0);
  for(std::size_t i = 0; i < parents.size(); ++i)
  {
    slot[std::size_t(parents[i][0])] = i;
    butterfly[i] = tm.point(parents[i][0]);
  }
  long moved = 0;
  for(int sweep = 0; sweep < 8; ++sweep)
  {
    std::vector<std::pair<Surface_mesh_3::Face_index, Surface_mesh_3::Face_index>> pairs;
    CGAL::Polygon_mesh_processing::self_intersections(tm, std::back_inserter(pairs));
    if(pairs.empty())
      return moved;
    std::vector<std::size_t> hit;
    for(const auto& fp : pairs)
      for(auto f : {fp.first, fp.second})
        for(Vertex v : CGAL::vertices_around_face(tm.halfedge(f), tm))
          if(std::size_t(v) < slot.size() && slot[std::size_t(v)] != none && blend[slot[std::size_t(v)]] < 1.0)
            hit.push_back(slot[std::size_t(v)]);
    std::sort(hit.begin(), hit.end());
    hit.erase(std::unique(hit.begin(), hit.end()), hit.end());
    if(hit.empty())
      return -1;
    for(std::size_t i : hit)
    {
      moved += blend[i] == 0.0 ? 1 : 0;
      blend[i] = std::min(1.0, blend[i] + 0.5);
      const Surface_kernel::Point_3 mid = CGAL::midpoint(tm.point(parents[i][1]), tm.point(parents[i][2]));
      tm.point(parents[i][0]) = butterfly[i] + blend[i] * (mid - butterfly[i]);
    }
  }
  return CGAL::Polygon_mesh_processing::does_self_intersect(tm) ? -1 : moved;
}

/// Adaptive butterfly rounds until no edge is longer than `target`. Returns
/// the number of rounds done.
template <class TriangleMesh>
int refine_surface(TriangleMesh& tm, double target, const Surface_optimization_options& options,
                   std::vector<std::string>& notices)
{
  const double t2 = target * target;
  const Surface_kernel gt;
  int rounds = 0;
  for(; rounds < options.max_refine_rounds; ++rounds)
  {
    std::vector<Surface_mesh_3::Face_index> selected;
    for(auto f : tm.faces())
      for(auto h : CGAL::halfedges_around_face(tm.halfedge(f), tm))
        if(CGAL::to_double(CGAL::squared_distance(tm.point(tm.source(h)), tm.point(tm.target(h)))) > t2)
        {
          selected.push_back(f);
          break;
        }
    if(selected.empty())
      return rounds;
    if(tm.number_of_faces() + 3 * selected.size() > options.max_faces)
    {
      notices.push_back("surface refinement stopped after " + std::to_string(rounds) +
                        " rounds: the next would exceed " + std::to_string(options.max_faces) + " faces");
      return rounds;
    }
    Surface_mesh_3 before = tm;
    std::vector<std::array<Surface_mesh_3::Vertex_index, 3>> parents;
    using Point_map = Surface_mesh_3::Property_map<Surface_mesh_3::Vertex_index, Surface_kernel::Point_3>;
    Butterfly_subdivider<Surface_mesh_3, Point_map, Surface_kernel> subdivider(tm, tm.points(), gt);
    subdivider.check_input();
    subdivider.subdivide(selected, &parents);
    const long moved = pull_toward_midpoints(tm, parents);
    if(moved > 0)
      notices.push_back("refinement round " + std::to_string(rounds + 1) + ": " + std::to_string(moved) +
                        " new vertices moved toward their edge midpoints to avoid self-intersections");
    const std::string defect = moved < 0 ? std::string("self-intersecting") : surface_defect(tm);
    if(!defect.empty())
    {
      tm = std::move(before);
      notices.push_back("surface refinement stopped after " + std::to_string(rounds) + " rounds: round " +
                        std::to_string(rounds + 1) + " made the surface " + defect);
      return rounds;
    }
  }
  if(rounds == options.max_refine_rounds)
    notices.push_back("surface refinement stopped at max_refine_rounds = " + std::to_string(rounds) +
                      " with edges still longer than " + format_length(target));
  return rounds;
}

/// Largest angle of face `f`, degrees.
inline double largest_angle(const Surface_mesh_3& tm, Surface_mesh_3::Face_index f)
{
  std::array<Surface_mesh_3::Point, 3> p;
  int i = 0;
  for(auto v : CGAL::vertices_around_face(tm.halfedge(f), tm))
    p[i++] = tm.point(v);
  double a = 0;
  for(int k = 0; k < 3; ++k)
    a = std::max(a, CGAL::approximate_angle(p[(k + 1) % 3], p[k], p[(k + 2) % 3]));
  return a;
}

/// Triangles with a larger angle (degrees) are caps to the remeshing.
constexpr double cap_angle = 150.0;

/*!
 * The smallest interior angle (degrees) between two adjacent faces of a
 * closed, outward-oriented surface: 180 where it is flat, small at a sharp
 * ridge or a near fold. Every tet at an edge lies in the solid's wedge
 * there, so no tet mesh keeping the surface has a smaller-angled tet than
 * this bound allows (scripts/dihedral_bound.py computes the same).
 */
inline double smallest_interior_angle(const Surface_mesh_3& tm)
{
  using Vector = Surface_mesh_3::Point::R::Vector_3;
  double smallest = 360;
  for(auto e : tm.edges())
  {
    const auto h = tm.halfedge(e);
    if(tm.is_border(e))
      continue;
    const auto& p = tm.point(tm.source(h));
    const auto& q = tm.point(tm.target(h));
    const auto& a = tm.point(tm.target(tm.next(h)));
    const auto& b = tm.point(tm.target(tm.next(tm.opposite(h))));
    const Vector edge = q - p;
    const double ee = edge.squared_length();
    if(!(ee > 0))
      continue; // a degenerate edge: the input checks report those
    // Components of pa and pb across the edge; the angle between them,
    // reflex when b is on the outer side of face (p, q, a).
    const Vector u = (a - p) - edge * (((a - p) * edge) / ee);
    const Vector v = (b - p) - edge * (((b - p) * edge) / ee);
    if(!(u.squared_length() > 0) || !(v.squared_length() > 0))
      continue;
    double angle = std::atan2(std::sqrt(CGAL::cross_product(u, v).squared_length()), u * v) * 180.0 / CGAL_PI;
    if(CGAL::cross_product(q - p, a - p) * (b - p) > 0)
      angle = 360.0 - angle;
    smallest = std::min(smallest, angle);
  }
  return smallest;
}

/// What the result of a surface operation is held to: the volume of its
/// input, and the smallest interior angle it may have between adjacent
/// faces (15 degrees, or the input's smallest if that is smaller).
struct Result_bar
{
  double volume = 0;
  double max_volume_change = 0;
  double fold = 0;
};

template <class TriangleMesh>
Result_bar result_bar(const TriangleMesh& input, double max_volume_change)
{
  return {CGAL::to_double(CGAL::Polygon_mesh_processing::volume(input)), max_volume_change,
          std::min(15.0, smallest_interior_angle(input))};
}

/*!
 * What is wrong with the result of a surface operation, empty if nothing:
 * unsound (`surface_defect()`), a volume changed by more than allowed (a
 * thin part lost its shape), or a near fold under the bar (every tet at a
 * fold is a sliver: at g = 20 a remeshed femur had a 1.95 degree fold,
 * which held its tet mesh at 1.77 degrees).
 */
template <class TriangleMesh>
std::string result_defect(const TriangleMesh& result, const Result_bar& bar)
{
  std::string defect = surface_defect(result);
  if(defect.empty())
  {
    const double change = CGAL::to_double(CGAL::Polygon_mesh_processing::volume(result)) / bar.volume - 1.0;
    if(!(std::abs(change) <= bar.max_volume_change))
      defect = "change its volume by " + format_length(100.0 * change) + "%";
  }
  if(defect.empty())
  {
    const double angle = smallest_interior_angle(result);
    if(angle < bar.fold)
      defect = "fold: two adjacent faces at " + format_length(angle) + " degrees";
  }
  return defect;
}

/// Edge collapse of the edges shorter than `threshold`, shortest first.
/// Lindstrom-Turk placement keeps volume and shape best; if its result is not
/// sound the midpoint placement (which stays on the surface) is tried, then
/// gentler thresholds. Returns false (and leaves `tm` alone) if all fail.
template <class TriangleMesh>
bool simplify_surface(TriangleMesh& tm, double threshold, double max_volume_change,
                      std::vector<std::string>& notices)
{
  namespace SMS = CGAL::Surface_mesh_simplification;
  const Result_bar bar = result_bar(tm, max_volume_change);
  constexpr int gentler = 3;
  for(int attempt = 0; attempt < gentler; ++attempt, threshold *= 0.7)
    for(int placement = 0; placement < 2; ++placement)
    {
      Surface_mesh_3 candidate = tm;
      const SMS::Edge_length_stop_predicate<double> stop(threshold);
      const auto np = CGAL::parameters::get_cost(SMS::Edge_length_cost<Surface_mesh_3>())
                          .filter(Sound_collapse_filter(60.0, 0.2));
      if(placement == 0)
        SMS::edge_collapse(candidate, stop, np.get_placement(SMS::LindstromTurk_placement<Surface_mesh_3>()));
      else
        SMS::edge_collapse(candidate, stop, np.get_placement(SMS::Midpoint_placement<Surface_mesh_3>()));
      candidate.collect_garbage();
      const std::string defect = result_defect(candidate, bar);
      if(defect.empty())
      {
        if(attempt > 0 || placement > 0)
          notices.push_back(std::string("simplification succeeded with ") +
                            (placement == 0 ? "Lindstrom-Turk" : "midpoint") + " placement, edges >= " +
                            format_length(threshold));
        tm = std::move(candidate);
        return true;
      }
      notices.push_back("simplification to edges >= " + format_length(threshold) + " with " +
                        (placement == 0 ? "Lindstrom-Turk" : "midpoint") + " placement made the surface " + defect);
    }
  return false;
}

/// CGAL's isotropic remeshing of the whole surface to edges of `target`;
/// if the result is not sound (thin parts self-intersect when the edges are
/// long for them), changes the volume by more than `max_volume_change` or
/// has a near fold (two adjacent faces at an interior angle under 15
/// degrees, or under the input's smallest if that is smaller: every tet at
/// the fold would be a sliver), shorter edges are tried (x 0.7, up to 4
/// times). Returns the edge length used, 0 (and `tm` left alone) if all fail.
template <class TriangleMesh>
double remesh_surface(TriangleMesh& tm, double target, int iterations, double max_volume_change,
                      std::size_t max_faces, std::vector<std::string>& notices)
{
  namespace PMP = CGAL::Polygon_mesh_processing;
  const Result_bar bar = result_bar(tm, max_volume_change);
  for(int attempt = 0; attempt < 5; ++attempt, target *= 0.7)
  {
    Surface_mesh_3 candidate = tm;
    PMP::isotropic_remeshing(faces(candidate), target, candidate, CGAL::parameters::number_of_iterations(iterations));
    candidate.collect_garbage();
    // The remeshing can leave a few caps where the surface curves fast; a
    // tet on a cap is flat, so they are flipped away (needles collapsed).
    std::vector<Surface_mesh_3::Face_index> bad;
    for(int round = 0; round < 3; ++round)
    {
      bad.clear();
      for(auto f : candidate.faces())
        if(largest_angle(candidate, f) > cap_angle)
          bad.push_back(f);
      if(bad.empty())
        break;
      PMP::experimental::remove_almost_degenerate_faces(bad, candidate, std::cos(cap_angle * CGAL_PI / 180.0), 4.0,
                                                        0.5 * target);
      candidate.collect_garbage();
    }
    const std::string defect = candidate.number_of_faces() > max_faces
                                   ? "too fine: " + std::to_string(candidate.number_of_faces()) +
                                         " faces (max_faces " + std::to_string(max_faces) + ")"
                                   : result_defect(candidate, bar);
    if(defect.empty())
    {
      tm = std::move(candidate);
      return target;
    }
    notices.push_back("remeshing to edges of " + format_length(target) + " made the surface " + defect);
  }
  return 0;
}

} // namespace internal

/*!
 * \brief Adapts `input` to the interior spacing h =
 * `options.target_edge_length` (paper §3.2) and returns the surface to mesh.
 *
 * - `refine`: rounds of `butterfly_subdivision_selected()` on the faces with
 *   an edge longer than `refine_ratio` * h, until there is none (the input
 *   vertices stay where they are);
 * - `simplify`: `CGAL::Surface_mesh_simplification::edge_collapse` of the
 *   edges shorter than `simplify_ratio` * h, shortest first, Lindstrom-Turk
 *   placement, with a filter against folds and slivers;
 * - `automatic`: median edge length L; refine if L > `sparse_ratio` * h,
 *   simplify if L < `dense_ratio` * h, else nothing;
 * - `remesh`: `CGAL::Polygon_mesh_processing::isotropic_remeshing` to edges
 *   of `remesh_ratio` * h. Neither input vertices nor facets are kept, as
 *   with Mesh_3, but no triangle is a cap or a needle, so the tets on the
 *   surface can be well shaped.
 *
 * The result is always closed, manifold, outward oriented and free of
 * self-intersections: a step that would break this is undone (with a notice
 * in the report). Measure the boundary against `input`, not the result.
 *
 * \pre `input` is a closed, outward-oriented triangle surface (as returned
 * by `read_surface()` / `prepare_surface()`).
 * \throws Input_error (`invalid_parameter`) for a non-positive target or
 * ratios out of order, (`not_closed`) for a surface with a border.
 */
template <class TriangleMesh>
Surface_mesh_3 optimize_surface_3(const TriangleMesh& input, const Surface_optimization_options& options,
                                  Surface_optimization_report* report = nullptr)
{
  // A template only so that including this header instantiates nothing.
  static_assert(std::is_same<TriangleMesh, Surface_mesh_3>::value, "optimize_surface_3() takes a Surface_mesh_3");
  CGAL::Real_timer timer;
  timer.start();
  Surface_optimization_report local;
  Surface_optimization_report& r = report ? *report : local;
  r = Surface_optimization_report();
  r.requested = options.mode;
  r.input_vertices = input.number_of_vertices();
  r.input_faces = input.number_of_faces();
  const internal::Edge_length_summary in = internal::edge_length_summary(input);
  r.input_mean_edge = in.mean;
  r.input_median_edge = in.median;

  Surface_mesh_3 out = input;
  if(options.mode != Surface_mode::none)
  {
    const double h = options.target_edge_length;
    if(!(h > 0) || !std::isfinite(h))
      throw Input_error(Input_error_kind::invalid_parameter,
                        "surface optimization needs a positive target edge length (got " +
                            internal::format_length(h) + ")");
    if(!(options.dense_ratio > 0) || !(options.dense_ratio < options.sparse_ratio) ||
       !(options.refine_ratio > 0) || !(options.simplify_ratio > 0))
      throw Input_error(Input_error_kind::invalid_parameter,
                        "surface optimization ratios must be positive with dense_ratio < sparse_ratio");
    if(!CGAL::is_closed(input))
      throw Input_error(Input_error_kind::not_closed, "surface optimization needs a closed surface");

    Surface_mode mode = options.mode;
    if(mode == Surface_mode::automatic)
    {
      const double ratio = in.median / h;
      mode = ratio > options.sparse_ratio ? Surface_mode::refine
             : ratio < options.dense_ratio ? Surface_mode::simplify
                                           : Surface_mode::none;
      r.notices.push_back("auto: median edge " + internal::format_length(in.median) + " = " +
                          internal::format_length(ratio) + " h (h = " + internal::format_length(h) +
                          "; refine above " + internal::format_length(options.sparse_ratio) +
                          " h, simplify below " + internal::format_length(options.dense_ratio) + " h) -> " +
                          to_string(mode));
    }
    if(mode == Surface_mode::refine)
    {
      const int rounds = internal::refine_surface(out, options.refine_ratio * h, options, r.notices);
      if(rounds > 0)
        r.applied = "refine (" + std::to_string(rounds) + " butterfly round" + (rounds > 1 ? "s" : "") + ")";
      else
        r.notices.push_back("refine: no edge is longer than " + internal::format_length(options.refine_ratio * h));
    }
    else if(mode == Surface_mode::remesh)
    {
      const double target = options.remesh_ratio * h;
      if(!(target > 0) || options.remesh_iterations < 1)
        throw Input_error(Input_error_kind::invalid_parameter,
                          "surface remeshing needs a positive remesh_ratio and at least one iteration");
      const std::size_t before = out.number_of_faces();
      const double used =
          internal::remesh_surface(out, target, options.remesh_iterations, options.max_volume_change,
                                   options.max_faces, r.notices);
      if(used > 0)
        r.applied = "remesh (" + std::to_string(before) + " -> " + std::to_string(out.number_of_faces()) +
                    " faces, edges of " + internal::format_length(used) + ")";
      else
        r.notices.push_back("remesh: no sound remeshing; the input surface is kept");
    }
    else if(mode == Surface_mode::simplify)
    {
      const std::size_t before = out.number_of_faces();
      if(!internal::simplify_surface(out, options.simplify_ratio * h, options.max_volume_change, r.notices))
        r.notices.push_back("simplify: no sound simplification found; the input surface is kept");
      else if(out.number_of_faces() < before)
        r.applied = "simplify (" + std::to_string(before) + " -> " + std::to_string(out.number_of_faces()) + " faces)";
      else
        r.notices.push_back("simplify: no edge shorter than " +
                            internal::format_length(options.simplify_ratio * h) + " could be collapsed");
    }
  }

  const internal::Edge_length_summary o = internal::edge_length_summary(out);
  r.output_vertices = out.number_of_vertices();
  r.output_faces = out.number_of_faces();
  r.output_mean_edge = o.mean;
  r.output_median_edge = o.median;
  r.seconds = timer.time();
  return out;
}

} // namespace RevisedDelaunay

#endif // REVISED_DELAUNAY_OPTIMIZE_SURFACE_3_H
