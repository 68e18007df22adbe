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
 * \brief Tries to move vertex `v` so that the worst min dihedral angle of its
 * star rises; applies the best accepted position. Returns true when `v` moved.
 * `rng` draws the perturbations (std::mt19937 output is fully specified, and
 * the directions are built from its raw output, so runs are reproducible).
 */
template <class GT>
bool improve_vertex(Sliver_workspace_3<GT>& ws, Index v, const Vertex_move_options& options, std::mt19937& rng,
                    std::vector<Index>& star)
{
  using Point_3 = typename GT::Point_3;
  auto& mesh = ws.mesh();
  vertex_star(ws, v, star);
  if(star.empty())
    return false;

  // Worst cells first: a trial position usually fails on them, and the
  // evaluation below stops at the first cell that is not better.
  std::sort(star.begin(), star.end(), [&](Index a, Index b) {
    return ws.min_dihedral(a) < ws.min_dihedral(b) || (ws.min_dihedral(a) == ws.min_dihedral(b) && a < b);
  });
  const double old_worst = ws.min_dihedral(star[0]);
  const Index worst_cell = star[0];

  const qm::Vec3 x = qm::to_vec3(mesh.points[v]);
  // Neighbours of v and the shortest edge at v: the scale of the moves.
  std::vector<Index> ring;
  for(Index c : star)
    for(Index w : mesh.cells[c])
      if(w != v && std::find(ring.begin(), ring.end(), w) == ring.end())
        ring.push_back(w);
  double shortest = std::numeric_limits<double>::infinity();
  qm::Vec3 centroid{0, 0, 0};
  for(Index w : ring)
  {
    const qm::Vec3 y = qm::to_vec3(mesh.points[w]);
    shortest = std::min(shortest, qm::norm(qm::sub(y, x)));
    for(int a = 0; a < 3; ++a)
      centroid[a] += y[a] / double(ring.size());
  }
  if(!(shortest > 0))
    return false;

  // Worst min dihedral of the star with v at y, or -1 if a cell is not
  // positive; stops early once it cannot beat the current best.
  auto evaluate = [&](const qm::Vec3& y, double bar) {
    const Point_3 p(y[0], y[1], y[2]);
    double worst = 10;
    for(Index c : star)
    {
      std::array<Point_3, 4> q;
      for(int i = 0; i < 4; ++i)
        q[i] = mesh.cells[c][i] == v ? p : mesh.points[mesh.cells[c][i]];
      if(!ws.positive(q[0], q[1], q[2], q[3]))
        return -1.0;
      worst = std::min(worst, tet_quality(q[0], q[1], q[2], q[3]).min_dihedral);
      if(worst <= bar)
        return worst;
    }
    return worst;
  };

  std::vector<qm::Vec3> trials;
  if(options.smoothing)
  {
    trials.push_back(centroid);
    trials.push_back({(x[0] + centroid[0]) / 2, (x[1] + centroid[1]) / 2, (x[2] + centroid[2]) / 2});
    // Away from the face opposite v in the worst cell: it thickens that cell.
    const auto& t = mesh.cells[worst_cell];
    const int iv = ws.index_in(worst_cell, v);
    const qm::Vec3 a = qm::to_vec3(mesh.points[t[outward_facet[iv][0]]]);
    const qm::Vec3 b = qm::to_vec3(mesh.points[t[outward_facet[iv][1]]]);
    const qm::Vec3 c = qm::to_vec3(mesh.points[t[outward_facet[iv][2]]]);
    qm::Vec3 n = qm::cross(qm::sub(b, a), qm::sub(c, a)); // points away from v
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
    auto gradient = [&](Index c) {
      std::array<Point_3, 4> q;
      int iv = 0;
      for(int i = 0; i < 4; ++i)
      {
        q[i] = mesh.points[mesh.cells[c][i]];
        if(mesh.cells[c][i] == v)
          iv = i;
      }
      const double f0 = ws.min_dihedral(c);
      qm::Vec3 g{0, 0, 0};
      for(int a = 0; a < 3; ++a)
      {
        qm::Vec3 y = x;
        y[a] += delta;
        q[iv] = Point_3(y[0], y[1], y[2]);
        g[a] = (tet_quality(q[0], q[1], q[2], q[3]).min_dihedral - f0) / delta;
      }
      return g;
    };
    qm::Vec3 sum{0, 0, 0};
    std::array<qm::Vec3, 2> directions{gradient(worst_cell), qm::Vec3{0, 0, 0}};
    for(std::size_t k = 0; k < star.size() && k < 6 && ws.min_dihedral(star[k]) < old_worst + 0.0175; ++k)
    {
      const qm::Vec3 g = k == 0 ? directions[0] : gradient(star[k]);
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
    const double w = evaluate(trials[k], best);
    if(w > best)
    {
      best = w;
      best_trial = static_cast<int>(k);
    }
  }
  if(best_trial < 0)
    return false;
  const qm::Vec3& y = trials[best_trial];
  ws.move_vertex(v, Point_3(y[0], y[1], y[2]), star);
  return true;
}

} // namespace internal
} // namespace RevisedDelaunay

#endif // REVISED_DELAUNAY_INTERNAL_VERTEX_SMOOTHING_H
