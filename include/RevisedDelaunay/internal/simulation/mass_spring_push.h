// The mass-spring push of the paper's Fig. 11: a boundary vertex pressed
// inward, held while the rest relaxes, released, relaxed again; the tets
// left inverted are the ones a spring model cannot bring back.
#ifndef REVISED_DELAUNAY_INTERNAL_SIMULATION_MASS_SPRING_PUSH_H
#define REVISED_DELAUNAY_INTERNAL_SIMULATION_MASS_SPRING_PUSH_H

#include <RevisedDelaunay/Tetrahedral_mesh_3.h>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <Eigen/Dense>

#ifdef CGAL_LINKED_WITH_TBB
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#endif

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <limits>
#include <random>
#include <vector>

namespace RevisedDelaunay {
namespace internal {
namespace simulation {

/// One vertex's springs: its neighbours and each spring's rest length.
struct Spring_graph
{
  std::vector<std::size_t> start; // CSR over vertices
  std::vector<Index> neighbor;
  std::vector<double> rest_length;
  std::vector<std::vector<Index>> cells_of; // the tets around each vertex
};

inline Spring_graph make_spring_graph(const std::vector<Eigen::Vector3d>& x,
                                      const std::vector<std::array<Index, 4>>& cells)
{
  Spring_graph g;
  std::vector<std::vector<Index>> adjacent(x.size());
  g.cells_of.assign(x.size(), {});
  for(Index c = 0; c < cells.size(); ++c)
    for(int a = 0; a < 4; ++a)
    {
      g.cells_of[cells[c][a]].push_back(c);
      for(int b = 0; b < 4; ++b)
        if(a != b)
          adjacent[cells[c][a]].push_back(cells[c][b]);
    }
  g.start.assign(x.size() + 1, 0);
  for(std::size_t v = 0; v < x.size(); ++v)
  {
    std::sort(adjacent[v].begin(), adjacent[v].end());
    adjacent[v].erase(std::unique(adjacent[v].begin(), adjacent[v].end()), adjacent[v].end());
    g.start[v + 1] = g.start[v] + adjacent[v].size();
    for(Index u : adjacent[v])
    {
      g.neighbor.push_back(u);
      g.rest_length.push_back((x[u] - x[v]).norm());
    }
  }
  return g;
}

/// Lumped masses of unit density: a quarter of each incident tet's volume.
/// The push is scale free, so the sliver step's test uses these; the
/// fitness check uses lumped_masses() with the material's density.
inline std::vector<double> volume_masses(const std::vector<Eigen::Vector3d>& x,
                                         const std::vector<std::array<Index, 4>>& cells)
{
  std::vector<double> mass(x.size(), 0);
  for(const auto& t : cells)
  {
    const double volume = std::abs((x[t[1]] - x[t[0]]).cross(x[t[2]] - x[t[0]]).dot(x[t[3]] - x[t[0]])) / 6;
    for(Index u : t)
      mass[u] += volume / 4;
  }
  return mass;
}

/// What one push did.
struct Push_outcome
{
  Index vertex = no_index;
  double depth = 0;                 // metres
  bool converged = true;            // both relaxations reached rest
  std::size_t steps = 0;            // time steps of both phases
  std::vector<Index> inverted;      // tets left inverted, sorted
};

/// Parameters of the push (see Mass_spring_options in compute_simulation_fitness_3.h,
/// whose defaults are these; the sliver step's push test uses them too).
struct Push_parameters
{
  double young_modulus = 3000;
  double depth_fraction = 0.5;
  int rings = 2;
  double damping = 0.1;
  std::size_t max_steps = 20000;
  double rest_tolerance = 1e-6;
  /// End the push at rest under the hold when no tet is inverted there (a
  /// screening: released, such a vertex comes back). The check itself runs
  /// both phases.
  bool stop_if_held_unfolded = false;
};

/*!
 * Pushes boundary vertex `p` inward along `inward` (unit). Springs on every
 * edge with stiffness E * rest length; lumped masses; semi-implicit Euler,
 * v <- (1 - damping) v + dt F / m, x <- x + dt v. Only the vertices within
 * `rings` edge rings of `p` move: the push is local, and the outer ring held
 * at rest stands for the rest of the body. A phase ends at rest (every
 * step's move and acceleration below `rest_tolerance` times the region's
 * shortest spring) or after `max_steps` steps (then `converged` is false).
 */
inline Push_outcome push_vertex(Index p, const Eigen::Vector3d& inward, const std::vector<Eigen::Vector3d>& rest,
                                const std::vector<double>& mass, const Spring_graph& g,
                                const std::vector<std::array<Index, 4>>& cells, const Push_parameters& prm)
{
  Push_outcome out;
  out.vertex = p;
  // The moving region, by rings.
  std::vector<Index> region{p};
  std::vector<Index> local; // vertex -> its slot in the region, sorted lookup
  {
    std::vector<Index> frontier{p};
    for(int r = 0; r < prm.rings; ++r)
    {
      std::vector<Index> next;
      for(Index v : frontier)
        for(std::size_t k = g.start[v]; k < g.start[v + 1]; ++k)
          next.push_back(g.neighbor[k]);
      std::sort(next.begin(), next.end());
      next.erase(std::unique(next.begin(), next.end()), next.end());
      std::vector<Index> sorted_region = region;
      std::sort(sorted_region.begin(), sorted_region.end());
      frontier.clear();
      for(Index v : next)
        if(!std::binary_search(sorted_region.begin(), sorted_region.end(), v))
          frontier.push_back(v);
      region.insert(region.end(), frontier.begin(), frontier.end());
    }
  }
  std::vector<Index> sorted_region = region;
  std::sort(sorted_region.begin(), sorted_region.end());
  auto slot_of = [&](Index v) -> std::ptrdiff_t {
    auto it = std::lower_bound(sorted_region.begin(), sorted_region.end(), v);
    return (it != sorted_region.end() && *it == v) ? it - sorted_region.begin() : -1;
  };
  const std::size_t n = sorted_region.size();
  std::vector<Eigen::Vector3d> x(n), v(n, Eigen::Vector3d::Zero());
  for(std::size_t i = 0; i < n; ++i)
    x[i] = rest[sorted_region[i]];
  // The springs, each once: between two moving vertices (slots a < b) or
  // from a moving one to a held one (b < 0, its rest position `held`). Each
  // moving vertex lists its springs in the graph's order with the sign of
  // its end, so that a step computes every spring's length once and still
  // sums each vertex's forces in the same order as a spring-by-spring loop.
  struct Spring
  {
    std::ptrdiff_t a, b;
    Eigen::Vector3d held;
    double rest, k;
  };
  std::vector<Spring> springs;
  std::vector<std::size_t> first(n + 1, 0); // CSR of each vertex's ends
  std::vector<std::ptrdiff_t> end_of;       // spring index + 1, negated at the b end
  double shortest = std::numeric_limits<double>::infinity(), pushed_shortest = shortest;
  std::vector<double> omega2(n, 0);
  for(std::size_t i = 0; i < n; ++i)
  {
    const Index vi = sorted_region[i];
    for(std::size_t k = g.start[vi]; k < g.start[vi + 1]; ++k)
    {
      const Index u = g.neighbor[k];
      const double l = g.rest_length[k];
      const std::ptrdiff_t s = slot_of(u);
      if(s >= 0 && std::size_t(s) < i)
      {
        // Made from the other end; the graph is symmetric, its rest length
        // the same bits (the norm of the negated difference).
        std::ptrdiff_t e = 0;
        for(std::size_t j = first[std::size_t(s)]; j < first[std::size_t(s) + 1]; ++j)
          if(end_of[j] > 0 && springs[std::size_t(end_of[j] - 1)].b == std::ptrdiff_t(i))
            e = end_of[j];
        end_of.push_back(-e);
      }
      else
      {
        springs.push_back(Spring{std::ptrdiff_t(i), s, rest[u], l, prm.young_modulus * l});
        end_of.push_back(std::ptrdiff_t(springs.size()));
      }
      shortest = std::min(shortest, l);
      if(vi == p)
        pushed_shortest = std::min(pushed_shortest, l);
      omega2[i] += 2 * prm.young_modulus * l / mass[vi];
    }
    first[i + 1] = end_of.size();
  }
  // Gershgorin's bound on the largest squared frequency, halved for the
  // geometric stiffness of stretched springs.
  const double dt = 0.5 * 2 / std::sqrt(*std::max_element(omega2.begin(), omega2.end()));
  out.depth = prm.depth_fraction * pushed_shortest;
  const std::ptrdiff_t ps = slot_of(p);
  const double limit = prm.rest_tolerance * shortest;

  auto relax = [&](bool hold) {
    std::vector<Eigen::Vector3d> f(n), d(springs.size());
    std::vector<double> t(springs.size());
    std::vector<char> stretched(springs.size());
    for(std::size_t step = 0; step < prm.max_steps; ++step)
    {
      for(std::size_t e = 0; e < springs.size(); ++e)
      {
        const Spring& s = springs[e];
        d[e] = (s.b >= 0 ? x[std::size_t(s.b)] : s.held) - x[std::size_t(s.a)];
        const double len = d[e].norm();
        stretched[e] = len > 0;
        if(len > 0)
          t[e] = s.k * (len - s.rest) / len;
      }
      for(std::size_t i = 0; i < n; ++i)
      {
        Eigen::Vector3d force = Eigen::Vector3d::Zero();
        for(std::size_t j = first[i]; j < first[i + 1]; ++j)
        {
          const std::size_t e = std::size_t(std::abs(end_of[j]) - 1);
          if(!stretched[e])
            continue;
          if(end_of[j] > 0)
            force += t[e] * d[e];
          else // x[a] - x[b] is exactly -(x[b] - x[a])
            force -= t[e] * d[e];
        }
        f[i] = force / mass[sorted_region[i]];
      }
      // The largest move and acceleration by their squares: a square root
      // is monotone, so the root of the largest is the largest root.
      double move2 = 0, force2 = 0;
      for(std::size_t i = 0; i < n; ++i)
      {
        if(hold && std::ptrdiff_t(i) == ps)
          continue;
        v[i] = (1 - prm.damping) * v[i] + dt * f[i];
        const Eigen::Vector3d move = dt * v[i];
        x[i] += move;
        move2 = std::max(move2, move.squaredNorm());
        force2 = std::max(force2, f[i].squaredNorm());
      }
      const double largest = std::max(std::sqrt(move2), dt * dt * std::sqrt(force2));
      ++out.steps;
      if(step >= 8 && largest < limit)
        return true;
    }
    return false;
  };

  // The tets of the region inverted now (exact orientation of the doubles).
  const auto orientation = CGAL::Epick().orientation_3_object();
  std::vector<Index> touched;
  for(Index vi : sorted_region)
    touched.insert(touched.end(), g.cells_of[vi].begin(), g.cells_of[vi].end());
  std::sort(touched.begin(), touched.end());
  touched.erase(std::unique(touched.begin(), touched.end()), touched.end());
  auto position = [&](Index w) {
    const std::ptrdiff_t s = slot_of(w);
    const Eigen::Vector3d& q = s >= 0 ? x[std::size_t(s)] : rest[w];
    return CGAL::Epick::Point_3(q.x(), q.y(), q.z());
  };
  auto inverted = [&](std::vector<Index>& found) {
    found.clear();
    for(Index c : touched)
      if(orientation(position(cells[c][0]), position(cells[c][1]), position(cells[c][2]), position(cells[c][3])) !=
         CGAL::POSITIVE)
        found.push_back(c);
  };

  x[std::size_t(ps)] = rest[p] + out.depth * inward;
  out.converged = relax(true);
  if(prm.stop_if_held_unfolded && out.converged)
  {
    inverted(out.inverted);
    if(out.inverted.empty())
      return out;
  }
  v[std::size_t(ps)].setZero();
  out.converged = relax(false) && out.converged;
  inverted(out.inverted);
  return out;
}

/// `count` indices out of `n`, drawn without replacement with a fixed
/// generator (the same on every platform: no std::shuffle), sorted.
inline std::vector<std::size_t> draw_indices(std::size_t n, std::size_t count, std::uint32_t seed)
{
  std::vector<std::size_t> all(n);
  for(std::size_t i = 0; i < n; ++i)
    all[i] = i;
  if(count >= n)
    return all;
  std::mt19937 rng(seed);
  for(std::size_t i = 0; i < count; ++i)
  {
    const std::size_t j = i + std::size_t(rng() % std::uint32_t(n - i));
    std::swap(all[i], all[j]);
  }
  all.resize(count);
  std::sort(all.begin(), all.end());
  return all;
}

/// Every push, run independently (on all cores when TBB is there; the
/// outcomes do not depend on the thread count).
template <class Push>
std::vector<Push_outcome> run_pushes(std::size_t count, const Push& push)
{
  std::vector<Push_outcome> out(count);
#ifdef CGAL_LINKED_WITH_TBB
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, count), [&](const tbb::blocked_range<std::size_t>& r) {
    for(std::size_t i = r.begin(); i != r.end(); ++i)
      out[i] = push(i);
  });
#else
  for(std::size_t i = 0; i < count; ++i)
    out[i] = push(i);
#endif
  return out;
}

} // namespace simulation
} // namespace internal
} // namespace RevisedDelaunay

#endif // REVISED_DELAUNAY_INTERNAL_SIMULATION_MASS_SPRING_PUSH_H
