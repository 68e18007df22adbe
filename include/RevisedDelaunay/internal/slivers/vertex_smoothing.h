// Moves of free interior vertices for sliver elimination (paper §3.9, beyond
// flips): smoothing (the centroid of the star, a step away from the worst
// tet's opposite face) and seeded random perturbations of decreasing size,
// in the spirit of CGAL's Sliver_perturber. A move is accepted only when
// every cell of the star stays positively oriented (exact predicate) and the
// worst min dihedral angle of the star strictly improves.
#ifndef REVISED_DELAUNAY_INTERNAL_VERTEX_SMOOTHING_H
#define REVISED_DELAUNAY_INTERNAL_VERTEX_SMOOTHING_H

#include <RevisedDelaunay/internal/slivers/flips_3.h>
#include <RevisedDelaunay/internal/quality/quality_measures.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <vector>

namespace RevisedDelaunay {
namespace internal {

/*!
 * The cells incident to vertex `v` (its star), found by walking across the
 * facets that contain `v` from its recorded incident cell. Deterministic
 * order (breadth first from that cell).
 */
template <class GT>
void vertex_star(const Sliver_workspace_3<GT>& ws, Index v, std::vector<Index>& star)
{
  const auto& mesh = ws.mesh();
  star.clear();
  const Index start = ws.vertex_cell(v);
  if(start == no_index)
    return;
  ws.new_visit();
  ws.first_visit(start);
  star.push_back(start);
  for(std::size_t k = 0; k < star.size(); ++k)
  {
    const Index c = star[k];
    for(int i = 0; i < 4; ++i)
    {
      if(mesh.cells[c][i] == v)
        continue; // the facet opposite v does not contain v
      const Index n = mesh.neighbors[c][i];
      if(n != no_index && ws.first_visit(n))
        star.push_back(n);
    }
  }
}

/// Options of the vertex moves.
struct Vertex_move_options
{
  bool smoothing = true;
  bool perturbation = true;
  bool gradient = true; ///< steps up the gradient of the worst cells' angle
  int perturbation_trials = 8;
  /// A move must raise the star's worst min dihedral by more than this
  /// (radians, ~0.006°): smaller gains are not worth the work.
  double min_gain = 1e-4;
};

/*!
 * A cell of a cone around a free apex (a vertex's star, or the cavity of a
 * point to insert): its four vertices, the local index of the apex (whose
 * entry is ignored: the trial position stands in for it), its min dihedral
 * with the apex where it is now, and a key that orders ties.
 */
struct Cone_cell
{
  std::array<Index, 4> v;
  int apex;
  double quality;
  Index key;
};

/*!
 * The worst min dihedral of the cone's cells with the apex at `y`, or -1 if
 * one of them is not positive (exact); a value at or under `bar` as soon as
 * one cell is. Cells are compared by `min_dihedral_edge()`'s key, and only
 * the worst gets its angle. With the cells worst first, a bad trial position
 * usually fails on the first.
 */
template <class GT>
double cone_worst(const Sliver_workspace_3<GT>& ws, const std::vector<Cone_cell>& cone, const qm::Vec3& y, double bar)
{
  using Point_3 = typename GT::Point_3;
  const auto& mesh = ws.mesh();
  const Point_3 p(y[0], y[1], y[2]);
  const double bar_key = min_dihedral_key_of(bar);
  Min_dihedral_edge worst;
  worst.key = -2;
  for(const Cone_cell& c : cone)
  {
    const Point_3* q[4];
    for(int i = 0; i < 4; ++i)
      q[i] = i == c.apex ? &p : &mesh.points[c.v[i]];
    if(!ws.positive(*q[0], *q[1], *q[2], *q[3]))
      return -1.0;
    const Min_dihedral_edge m = min_dihedral_edge(*q[0], *q[1], *q[2], *q[3]);
    if(m.key >= bar_key)
      return std::min(bar, min_dihedral_angle(m));
    if(m.key > worst.key)
      worst = m;
  }
  return cone.empty() ? 10.0 : min_dihedral_angle(worst);
}

/*!
 * \brief A better position for the apex of `cone` (now at `x`): the best of
 * a few trial positions (the centroid of the cone's other vertices and half
 * way to it, steps away from the worst cell's opposite face, steps up the
 * gradient of the worst cells' angle, seeded random steps of decreasing
 * size), each kept only if the cone stays positive. `cone` must be sorted
 * worst first, with the cells' qualities at `x`. True with `y` and its
 * worst angle `y_worst` when one beats the cone's worst by `min_gain`.
 * `rng` draws the perturbations (std::mt19937 output is fully specified, and
 * the directions are built from its raw output, so runs are reproducible).
 */
template <class GT>
bool improve_apex(const Sliver_workspace_3<GT>& ws, const std::vector<Cone_cell>& cone, const qm::Vec3& x,
                  const Vertex_move_options& options, std::mt19937& rng, qm::Vec3& y, double& y_worst)
{
  using Point_3 = typename GT::Point_3;
  const auto& mesh = ws.mesh();
  if(cone.empty())
    return false;
  const double old_worst = cone[0].quality;

  // The other vertices of the cone and the shortest edge at the apex: the
  // scale of the moves.
  std::vector<Index> ring;
  ring.reserve(cone.size() + 8);
  ws.new_vertex_visit();
  for(const Cone_cell& c : cone)
    for(int i = 0; i < 4; ++i)
      if(i != c.apex && ws.first_vertex_visit(c.v[i]))
        ring.push_back(c.v[i]);
  double shortest = std::numeric_limits<double>::infinity();
  qm::Vec3 centroid{0, 0, 0};
  for(Index w : ring)
  {
    const qm::Vec3 z = qm::to_vec3(mesh.points[w]);
    shortest = std::min(shortest, qm::norm(qm::sub(z, x)));
    for(int a = 0; a < 3; ++a)
      centroid[a] += z[a] / double(ring.size());
  }
  if(!(shortest > 0))
    return false;

  std::vector<qm::Vec3> trials;
  const Cone_cell& worst_cell = cone[0];
  if(options.smoothing)
  {
    trials.push_back(centroid);
    trials.push_back({(x[0] + centroid[0]) / 2, (x[1] + centroid[1]) / 2, (x[2] + centroid[2]) / 2});
    // Away from the face opposite the apex in the worst cell: it thickens that cell.
    const int iv = worst_cell.apex;
    const qm::Vec3 a = qm::to_vec3(mesh.points[worst_cell.v[outward_facet[iv][0]]]);
    const qm::Vec3 b = qm::to_vec3(mesh.points[worst_cell.v[outward_facet[iv][1]]]);
    const qm::Vec3 c = qm::to_vec3(mesh.points[worst_cell.v[outward_facet[iv][2]]]);
    qm::Vec3 n = qm::cross(qm::sub(b, a), qm::sub(c, a)); // points away from the apex
    const double nn = qm::norm(n);
    if(nn > 0)
      for(double s : {0.3, 0.15, 0.06, 0.02, 0.005})
        trials.push_back({x[0] - n[0] / nn * s * shortest, x[1] - n[1] / nn * s * shortest,
                          x[2] - n[2] / nn * s * shortest});
  }
  if(options.gradient)
  {
    // Up the gradient of the worst cells' min dihedral (finite differences;
    // the min over a cell's six angles is smooth where one angle is the
    // smallest): along the worst cell's own gradient and along the sum of
    // the unit gradients of the cells within ~1 degree of it, by a few
    // step lengths. Random directions rarely raise a max-min objective
    // held by several cells at once.
    const double delta = 1e-5 * shortest;
    auto gradient = [&](const Cone_cell& c) {
      std::array<Point_3, 4> q;
      for(int i = 0; i < 4; ++i)
        if(i != c.apex)
          q[i] = mesh.points[c.v[i]];
      qm::Vec3 g{0, 0, 0};
      for(int a = 0; a < 3; ++a)
      {
        qm::Vec3 z = x;
        z[a] += delta;
        q[c.apex] = Point_3(z[0], z[1], z[2]);
        g[a] = (tet_min_dihedral(q[0], q[1], q[2], q[3]) - c.quality) / delta;
      }
      return g;
    };
    qm::Vec3 sum{0, 0, 0};
    std::array<qm::Vec3, 2> directions{gradient(worst_cell), qm::Vec3{0, 0, 0}};
    for(std::size_t k = 0; k < cone.size() && k < 6 && cone[k].quality < old_worst + 0.0175; ++k)
    {
      const qm::Vec3 g = k == 0 ? directions[0] : gradient(cone[k]);
      const double gn = qm::norm(g);
      if(gn > 0)
        for(int a = 0; a < 3; ++a)
          sum[a] += g[a] / gn;
    }
    directions[1] = sum; // the worst cell's own direction if it is alone
    for(const qm::Vec3& d : directions)
    {
      const double dn = qm::norm(d);
      if(!(dn > 0))
        continue;
      for(double s : {0.2, 0.1, 0.05, 0.025, 0.012, 0.006})
        trials.push_back({x[0] + d[0] / dn * s * shortest, x[1] + d[1] / dn * s * shortest,
                          x[2] + d[2] / dn * s * shortest});
    }
  }
  if(options.perturbation)
    for(int k = 0; k < options.perturbation_trials; ++k)
    {
      // A uniform direction by rejection from the cube, from raw 32-bit draws.
      qm::Vec3 d;
      double len;
      do
      {
        for(int a = 0; a < 3; ++a)
          d[a] = double(rng()) / 2147483648.0 - 1.0;
        len = qm::norm(d);
      } while(len > 1 || len < 1e-3);
      const double size = shortest * 0.3 * std::pow(0.6, k / 2);
      trials.push_back({x[0] + d[0] / len * size, x[1] + d[1] / len * size, x[2] + d[2] / len * size});
    }

  double best = old_worst + options.min_gain;
  int best_trial = -1;
  for(std::size_t k = 0; k < trials.size(); ++k)
  {
    const double w = cone_worst(ws, cone, trials[k], best);
    if(w > best)
    {
      best = w;
      best_trial = static_cast<int>(k);
    }
  }
  if(best_trial < 0)
    return false;
  y = trials[best_trial];
  y_worst = best;
  return true;
}

/// Sorts a cone worst first, ties by key (deterministic).
inline void sort_cone(std::vector<Cone_cell>& cone)
{
  std::sort(cone.begin(), cone.end(), [](const Cone_cell& a, const Cone_cell& b) {
    return a.quality < b.quality || (a.quality == b.quality && a.key < b.key);
  });
}

/*!
 * \brief Tries to move vertex `v` so that the worst min dihedral angle of its
 * star rises (`improve_apex()` on the star); applies the best accepted
 * position. Returns true when `v` moved; `star` is its star.
 */
template <class GT>
bool improve_vertex(Sliver_workspace_3<GT>& ws, Index v, const Vertex_move_options& options, std::mt19937& rng,
                    std::vector<Index>& star, std::vector<Cone_cell>& cone)
{
  using Point_3 = typename GT::Point_3;
  auto& mesh = ws.mesh();
  vertex_star(ws, v, star);
  if(star.empty())
    return false;
  cone.clear();
  for(Index c : star)
    cone.push_back(Cone_cell{mesh.cells[c], ws.index_in(c, v), ws.min_dihedral(c), c});
  sort_cone(cone);
  qm::Vec3 y;
  double y_worst;
  if(!improve_apex(ws, cone, qm::to_vec3(mesh.points[v]), options, rng, y, y_worst))
    return false;
  ws.move_vertex(v, Point_3(y[0], y[1], y[2]), star);
  return true;
}

} // namespace internal
} // namespace RevisedDelaunay

#endif // REVISED_DELAUNAY_INTERNAL_VERTEX_SMOOTHING_H
