// Sliver elimination (paper §3.9): flips 2-3, 3-2, 4-4 around marked tets,
// then moves of free interior vertices, until no tet is marked or nothing
// improves.
#ifndef REVISED_DELAUNAY_ELIMINATE_SLIVERS_3_H
#define REVISED_DELAUNAY_ELIMINATE_SLIVERS_3_H

#include <RevisedDelaunay/Errors.h>
#include <RevisedDelaunay/Mesher_visitor.h>
#include <RevisedDelaunay/Tetrahedral_mesh_3.h>
#include <RevisedDelaunay/internal/flips_3.h>
#include <RevisedDelaunay/internal/quality_measures.h>
#include <RevisedDelaunay/internal/vertex_smoothing.h>

#include <algorithm>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <limits>
#include <queue>
#include <random>
#include <string>
#include <tuple>
#include <vector>

namespace RevisedDelaunay {

/*!
 * \brief Parameters of `eliminate_slivers_3()`.
 *
 * A tet is *marked* when the paper's criterion holds (standard deviation of
 * its edge lengths over their mean above `edge_sd_threshold`, A0) or when its
 * smallest dihedral angle is below `min_dihedral_deg`. The second criterion
 * is needed because the classic sliver (four nearly co-circular points) has
 * nearly equal edges and passes the paper's test.
 */
struct Sliver_options
{
  /// A0, the paper's threshold; the default is `Quality_options`' (0.25, not
  /// included here to keep this header light; a test checks they agree) so
  /// that the quality report's `slivers_edge_sd` counts the same tets.
  double edge_sd_threshold = 0.25;
  /// Tets with a smaller dihedral angle are marked (degrees). Above the 10°
  /// goal so that the tets just above 10° still get improved.
  double min_dihedral_deg = 15;
  /// Passes over the marked tets; a pass that changes nothing ends the run.
  int max_passes = 8;
  bool flips = true;
  /// Centroid of the star and steps away from the worst tet's opposite face.
  bool smoothing = true;
  /// Seeded random moves of decreasing size.
  bool perturbation = true;
  unsigned seed = 0;
};

/*!
 * \brief What `eliminate_slivers_3()` did. Angles in degrees; the counts
 * under 5° and 10° count tets whose min dihedral is below (as
 * `Quality_report::slivers_min_dihedral_below_5/10`).
 */
struct Sliver_elimination_report
{
  double min_dihedral_before = 0, min_dihedral_after = 0;
  std::size_t below_5_before = 0, below_10_before = 0;
  std::size_t below_5_after = 0, below_10_after = 0;
  std::size_t marked_before = 0, marked_after = 0;
  std::size_t flips_23 = 0, flips_32 = 0, flips_44 = 0, vertex_moves = 0, passes = 0;
  double seconds = 0;
  Mesh_status status = Mesh_status::success;
};

namespace internal {

template <class GT, class Visitor>
class Sliver_eliminator_3
{
public:
  using Mesh = Tetrahedral_mesh_3<GT>;

  Sliver_eliminator_3(Mesh& mesh, const Sliver_options& options, const std::vector<bool>* protected_vertices,
                      Visitor& visitor)
    : m_mesh(mesh), m_options(options), m_protected(protected_vertices), m_visitor(visitor),
      m_rng(options.seed)
  {
    m_min_dihedral = options.min_dihedral_deg * 3.14159265358979323846 / 180.0;
    m_move.smoothing = options.smoothing;
    m_move.perturbation = options.perturbation;
  }

  Sliver_elimination_report run()
  {
    const auto start = std::chrono::steady_clock::now();
    Sliver_elimination_report r;
    if(m_protected != nullptr && m_protected->size() != m_mesh.points.size())
      throw Input_error(Input_error_kind::invalid_parameter,
                        "eliminate_slivers_3: protected_vertices has " + std::to_string(m_protected->size()) +
                            " entries for " + std::to_string(m_mesh.points.size()) + " vertices");
    m_visitor.on_stage_begin("sliver elimination");
    if(m_mesh.neighbors.size() != m_mesh.cells.size())
      m_mesh.update_adjacency(); // never built; tags survive
    summarize(r.min_dihedral_before, r.below_5_before, r.below_10_before, r.marked_before);

    Sliver_workspace_3<GT> ws(m_mesh);
    m_dirty.assign(ws.capacity(), 1);
    bool cancelled = false;
    for(int pass = 0; pass < m_options.max_passes && !cancelled; ++pass)
    {
      ++r.passes;
      if(run_pass(ws, r, cancelled) == 0)
        break;
    }
    ws.finish();
    summarize(r.min_dihedral_after, r.below_5_after, r.below_10_after, r.marked_after);
    r.status = cancelled ? Mesh_status::cancelled : Mesh_status::success;
    r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    m_visitor.on_stage_end("sliver elimination", r.seconds);
    return r;
  }

private:
  bool marked(const Sliver_workspace_3<GT>& ws, Index c) const
  {
    return ws.min_dihedral(c) < m_min_dihedral || !(ws.edge_sd(c) <= m_options.edge_sd_threshold);
  }

  bool movable(const Sliver_workspace_3<GT>& ws, Index v) const
  {
    return !ws.on_boundary(v) && (m_protected == nullptr || !(*m_protected)[v]);
  }

  // The report's counts, with `tet_measures` as `compute_quality_3` uses it.
  void summarize(double& min_deg, std::size_t& below_5, std::size_t& below_10, std::size_t& n_marked) const
  {
    min_deg = std::numeric_limits<double>::infinity();
    below_5 = below_10 = n_marked = 0;
    for(const auto& t : m_mesh.cells)
    {
      const Tet_measures m =
          tet_measures(m_mesh.points[t[0]], m_mesh.points[t[1]], m_mesh.points[t[2]], m_mesh.points[t[3]]);
      const double d = qm::to_degrees(m.min_dihedral);
      min_deg = std::min(min_deg, d);
      below_5 += d < 5;
      below_10 += d < 10;
      n_marked += m.min_dihedral < m_min_dihedral || is_edge_sd_sliver(m, m_options.edge_sd_threshold);
    }
  }

  // Worst cell first; ties by index (deterministic).
  using Entry = std::tuple<double, Index, std::uint32_t>;
  using Queue = std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>>;

  void push(Queue& q, const Sliver_workspace_3<GT>& ws, Index c) const
  {
    if(ws.is_alive(c) && marked(ws, c))
      q.emplace(ws.min_dihedral(c), c, ws.version(c));
  }

  // A cell whose neighbourhood changed is worth another try: flag it and
  // queue it if marked.
  void touch(Queue& q, const Sliver_workspace_3<GT>& ws, Index c)
  {
    if(m_dirty.size() < ws.capacity())
      m_dirty.resize(ws.capacity(), 1);
    if(!ws.is_alive(c))
      return;
    m_dirty[c] = 1;
    push(q, ws, c);
  }

  // After a flip: the new cells, the cells within two facets of them (their
  // flips changed) and the stars of their free vertices (their moves
  // changed). Boundary vertices' stars are skipped: they cannot move, and a
  // corner of a bounding box may have thousands of cells.
  void touch_after_flip(Queue& q, const Sliver_workspace_3<GT>& ws)
  {
    const auto& mesh = ws.mesh();
    ws.new_visit();
    m_touched.clear();
    for(Index s : m_slots)
      if(ws.first_visit(s))
        m_touched.push_back(s);
    for(int hop = 0, begin = 0; hop < 2; ++hop)
    {
      const int end = static_cast<int>(m_touched.size());
      for(int k = begin; k < end; ++k)
        for(Index n : mesh.neighbors[m_touched[k]])
          if(n != no_index && ws.first_visit(n))
            m_touched.push_back(n);
      begin = end;
    }
    std::vector<Index> cells;
    cells.swap(m_touched);
    for(Index c : cells)
      touch(q, ws, c);
    m_touched.clear();
    for(Index s : m_slots)
      for(Index v : mesh.cells[s])
        if(movable(ws, v) && std::find(m_touched.begin(), m_touched.end(), v) == m_touched.end())
          m_touched.push_back(v);
    for(Index v : m_touched)
    {
      vertex_star(ws, v, m_star);
      for(Index c : m_star)
        touch(q, ws, c);
    }
  }

  // After a move, the star of the vertex and the cells across its facets.
  void touch_after_move(Queue& q, const Sliver_workspace_3<GT>& ws)
  {
    for(Index c : m_star)
    {
      touch(q, ws, c);
      for(Index n : ws.mesh().neighbors[c])
        if(n != no_index)
          touch(q, ws, n);
    }
  }

  // Is the new worst better than the old? Strictly better min dihedral, or,
  // for a tet marked by the paper's criterion, an equal min dihedral and a
  // strictly smaller worst edge SD ratio.
  bool improves(double old_min, double old_sd, double new_min, double new_sd, bool sd_marked) const
  {
    if(new_min > old_min + m_move.min_gain)
      return true;
    return sd_marked && new_min >= old_min && new_sd < old_sd - 1e-9;
  }

  bool try_flip(Sliver_workspace_3<GT>& ws, Index c, Queue& q, Sliver_elimination_report& r)
  {
    const Flip_candidate f = best_flip(ws, c, true, true, true, m_scratch_cells, m_scratch_ring);
    if(f.kind == Flip_kind::none)
      return false;
    double old_min = 10, old_sd = 0;
    for(int k = 0; k < f.n_old; ++k)
    {
      old_min = std::min(old_min, ws.min_dihedral(f.old_cells[k]));
      old_sd = std::max(old_sd, ws.edge_sd(f.old_cells[k]));
    }
    const bool sd_marked = !(ws.edge_sd(c) <= m_options.edge_sd_threshold);
    if(!improves(old_min, old_sd, f.min_dihedral, f.max_edge_sd, sd_marked))
      return false;
    ws.replace(f.old_cells.data(), f.n_old, f.new_cells.data(), f.n_new, m_slots);
    switch(f.kind)
    {
    case Flip_kind::flip_23: ++r.flips_23; break;
    case Flip_kind::flip_32: ++r.flips_32; break;
    default: ++r.flips_44; break;
    }
    touch_after_flip(q, ws);
    return true;
  }

  // Moves the free vertices of `c`; `limited` tells that a vertex was
  // skipped for having used up its tries in this pass.
  bool try_moves(Sliver_workspace_3<GT>& ws, Index c, Queue& q, Sliver_elimination_report& r, bool& limited)
  {
    limited = false;
    if(!m_options.smoothing && !m_options.perturbation)
      return false;
    bool moved = false;
    const auto t = ws.mesh().cells[c];
    for(Index v : t)
    {
      if(!movable(ws, v))
        continue;
      // A vertex gets a few tries per pass: its star's worst angle would
      // creep up by ever smaller steps otherwise.
      if(m_move_tries[v] >= max_move_tries)
      {
        limited = true;
        continue;
      }
      ++m_move_tries[v];
      // A few rounds of hill climbing per vertex.
      for(int round = 0; round < 3 && improve_vertex(ws, v, m_move, m_rng, m_star); ++round)
      {
        moved = true;
        ++r.vertex_moves;
        touch_after_move(q, ws);
      }
      if(!marked(ws, c))
        break;
    }
    return moved;
  }

  // One pass: the marked cells not yet tried since their neighbourhood last
  // changed, worst first; cells touched on the way are queued at once.
  std::size_t run_pass(Sliver_workspace_3<GT>& ws, Sliver_elimination_report& r, bool& cancelled)
  {
    Queue q;
    m_move_tries.assign(ws.mesh().points.size(), 0);
    for(Index c = 0; c < ws.capacity(); ++c)
      if(m_dirty[c])
        push(q, ws, c);
    const std::size_t total = q.size();
    // Each change raises a local worst angle by at least `min_gain` (or the
    // edge SD at equal angle); the cap only bounds pathological inputs.
    const std::size_t cap = 4 * ws.capacity() + 1000;
    std::size_t changes = 0, popped = 0;
    while(!q.empty() && changes < cap)
    {
      if((popped++ & 1023) == 0) // polled at once, then now and then
      {
        if(m_visitor.should_stop())
        {
          cancelled = true;
          break;
        }
        m_visitor.on_progress("sliver elimination", std::min(popped, total), total);
      }
      const auto [score, c, version] = q.top();
      q.pop();
      (void)score;
      if(!ws.is_alive(c) || ws.version(c) != version || !m_dirty[c] || !marked(ws, c))
        continue;
      if(m_options.flips && try_flip(ws, c, q, r))
      {
        ++changes;
        continue;
      }
      // Moves only raise angles, so a tet marked by the edge SD alone is
      // left to the flips.
      bool limited = false;
      if(ws.min_dihedral(c) < m_min_dihedral && try_moves(ws, c, q, r, limited))
      {
        ++changes;
        continue;
      }
      if(!limited) // nothing to do until a neighbour changes
        m_dirty[c] = 0;
    }
    return changes;
  }

  Mesh& m_mesh;
  Sliver_options m_options;
  const std::vector<bool>* m_protected;
  Visitor& m_visitor;
  std::mt19937 m_rng;
  double m_min_dihedral;
  Vertex_move_options m_move;
  std::vector<Index> m_scratch_cells, m_scratch_ring, m_slots, m_star, m_touched;
  std::vector<char> m_dirty; // per cell slot: worth trying
  static constexpr unsigned char max_move_tries = 2;
  std::vector<unsigned char> m_move_tries; // per vertex, this pass
};

} // namespace internal

/*!
 * \ingroup PkgRevisedDelaunay
 * \brief Removes slivers from `mesh` (paper §3.9) without touching its boundary.
 *
 * Marked tets (see `Sliver_options`) are processed worst first from a queue.
 * For each, the best of the 2-3 flips across its interior facets, the 3-2
 * flips of its degree-3 edges and the 4-4 flips of its degree-4 interior
 * edges is applied if its new tets are all positively oriented (exact
 * predicate) and their worst min dihedral angle is strictly larger than that
 * of the tets it removes. Otherwise its free vertices are moved (smoothing,
 * perturbation), a move being kept only if the worst min dihedral of the
 * vertex's star strictly rises and the star stays positive (exact). Passes
 * repeat until no tet changes or `max_passes`.
 *
 * Guarantees: boundary facets are kept (the same vertex triples, outward,
 * with their `input_facet` tags); boundary vertices and the vertices marked
 * in `protected_vertices` never move; a valid mesh stays valid; the volume
 * is unchanged. Cells may be renumbered; adjacency is rebuilt at the end.
 *
 * \param protected_vertices  extra vertices never to move (one flag per
 *        vertex), or null; boundary vertices are always protected.
 * \throws Input_error if `protected_vertices` has the wrong size.
 * \pre `mesh` is valid (`check_validity(mesh).is_valid()`).
 */
template <class GT, class Visitor = Default_mesher_visitor>
Sliver_elimination_report eliminate_slivers_3(Tetrahedral_mesh_3<GT>& mesh, const Sliver_options& options,
                                              const std::vector<bool>* protected_vertices, Visitor& visitor)
{
  return internal::Sliver_eliminator_3<GT, Visitor>(mesh, options, protected_vertices, visitor).run();
}

/// Same with the default (silent) visitor.
template <class GT>
Sliver_elimination_report eliminate_slivers_3(Tetrahedral_mesh_3<GT>& mesh, const Sliver_options& options = {},
                                              const std::vector<bool>* protected_vertices = nullptr)
{
  Default_mesher_visitor visitor;
  return eliminate_slivers_3(mesh, options, protected_vertices, visitor);
}

} // namespace RevisedDelaunay

#endif // REVISED_DELAUNAY_ELIMINATE_SLIVERS_3_H
