// Sliver elimination (paper §3.9): flips 2-3, 3-2, 4-4 around marked tets,
// then moves of free interior vertices, until no tet is marked or nothing
// improves.
#ifndef REVISED_DELAUNAY_ELIMINATE_SLIVERS_3_H
#define REVISED_DELAUNAY_ELIMINATE_SLIVERS_3_H

#include <RevisedDelaunay/Errors.h>
#include <RevisedDelaunay/Mesher_visitor.h>
#include <RevisedDelaunay/Tetrahedral_mesh_3.h>
#include <RevisedDelaunay/internal/slivers/flips_3.h>
#include <RevisedDelaunay/internal/slivers/push_test.h>
#include <RevisedDelaunay/internal/quality/quality_measures.h>
#include <RevisedDelaunay/internal/slivers/vertex_smoothing.h>

#ifdef CGAL_LINKED_WITH_TBB
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#endif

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
  /// Edge removal (with the flips): an interior edge of degree 5 to 7 is
  /// replaced by the best triangulation of its ring. Off by default: on
  /// femur it lowers the count under 10 degrees but not the min, and costs
  /// 15-25% more time (doc/sliver_elimination.md).
  bool edge_removal = false;
  /// Centroid of the star and steps away from the worst tet's opposite face.
  bool smoothing = true;
  /// Steps up the finite-difference gradient of the worst cells' angle.
  bool gradient_moves = true;
  /// Seeded random moves of decreasing size.
  bool perturbation = true;
  /// Random directions tried per vertex move.
  int perturbation_trials = 8;
  /// Interior Steiner points for the slivers that flips and moves cannot fix
  /// (their vertices on the boundary); never on the boundary itself.
  bool steiner_points = true;
  /// Free vertices that are no input point (`input_vertex` no_index)
  /// collapsed onto a neighbour when that beats moving them.
  bool collapses = true;
  /// The collapse tried before the moves, not after them: for a mesh whose
  /// free points crowd the boundary, as the recovery's fourth pass leaves
  /// them (two pushed points for each point taken off the surface), where a
  /// move that barely raises the worst angle would keep a point better
  /// gone. The revised mesher sets it on the meshes of that pass only.
  bool collapses_first = false;
  /// A boundary vertex whose neighbours are all on the boundary is linked to
  /// an interior vertex by a 2-3 flip across an inner face of its star, or
  /// by an interior point in its star (no tet under `min_dihedral_deg` made,
  /// unless one was there, and no tet with a smaller altitude than the
  /// star's smallest: the explicit time step stays): held by
  /// surface springs alone, it goes through its star when pushed by half an
  /// edge, and a mass-spring model keeps it there (paper Fig. 11;
  /// compute_simulation_fitness_3.h measures it).
  bool anchor_boundary_vertices = true;
  /// A tet with two or three faces on the boundary (an ear, over a ridge of
  /// the surface) thinner than 0.9 of the smallest altitude of those faces is
  /// re-filled by a 2-3 flip with a neighbour or by an interior point and its
  /// Bowyer-Watson cavity, when that raises the smallest altitude of the
  /// cells replaced (no tet under `min_dihedral_deg` made, unless one was there). The explicit
  /// time step scales with the smallest altitude, and ears set it: on
  /// elephant, two of them held the whole top mode (compute_simulation_fitness_3.h).
  bool thicken_boundary_ears = true;
  /// A boundary vertex that the mass-spring push of the fitness check
  /// (paper Fig. 11, compute_simulation_fitness_3.h; here with one ring of
  /// vertices free, internal/slivers/push_test.h) leaves folded gets a new
  /// star that brings it back: a 2-3 flip across an inner face of its star,
  /// or an interior point below it (1.5 to 3 push depths along its inward
  /// normal) with its cavity, or, failing those, a flip or a point around
  /// the tets its push inverts; the one with the best worst angle that
  /// passes the push, making no tet under min(the cells replaced, 10° or
  /// the mesh's min dihedral if higher) and none thinner than the mesh's
  /// thinnest. Only a vertex whose pushed point leaves its star (the
  /// neighbours held) is pushed. The last step, after the ears.
  bool secure_boundary_pushes = true;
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
  std::size_t edge_removals = 0; ///< interior edges of degree 5 to 7 removed (ring re-triangulated)
  std::size_t steiner_points = 0; ///< interior points inserted
  std::size_t collapses = 0;      ///< free vertices removed by an edge collapse
  std::size_t anchored_vertices = 0; ///< boundary vertices linked to an interior one (2-3 flips)
  std::size_t unanchored_vertices = 0; ///< boundary vertices left with boundary neighbours only
  std::size_t thickened_ears = 0;      ///< thin ears re-filled (Sliver_options::thicken_boundary_ears)
  std::size_t thin_ears_left = 0;      ///< thin ears in the mesh at the end (none of the re-fills reached them, or made them)
  std::size_t secured_pushes = 0;  ///< new stars given to boundary vertices whose push left a tet inverted (Sliver_options::secure_boundary_pushes; one per vertex and round)
  std::size_t unsecured_pushes = 0; ///< boundary vertices whose push (one ring free) still leaves a tet inverted at the end
  double seconds = 0;
  /// Where `seconds` went: from the start through the flip and move passes
  /// (the setup and the first counts included), the anchoring, the thin
  /// ears, the pushes brought back (the rest: the last counts).
  double seconds_passes = 0, seconds_anchoring = 0, seconds_ears = 0, seconds_pushes = 0;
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
    m_move.gradient = options.gradient_moves;
    m_move.perturbation_trials = options.perturbation_trials;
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
    m_sd_dirty.assign(ws.capacity(), 1);
    bool cancelled = false;
    // The edge-SD criterion (flips only) in the first pass and the last; the
    // passes between work on the angles alone. Most tets of a thin organ
    // are marked by the SD, few of them improve, and retrying them after
    // every change nearby took 40% of the time (femur) for no better angle.
    m_use_sd = true;
    for(int pass = 0; pass < m_options.max_passes && !cancelled; ++pass)
    {
      ++r.passes;
      const bool last = pass + 1 == m_options.max_passes;
      if(last && !m_use_sd)
        back_to_edge_sd(ws);
      const std::size_t changes = run_pass(ws, r, cancelled);
      if(changes == 0 && m_use_sd)
        break;
      if(changes == 0)
        back_to_edge_sd(ws); // angles settled
      else if(pass == 0)
      {
        m_use_sd = false; // first pass done: on to the angles, every cell
        m_dirty.assign(ws.capacity(), 1);
      }
    }
    auto lap = [t = start]() mutable { // seconds since the last lap
      const auto now = std::chrono::steady_clock::now();
      const double d = std::chrono::duration<double>(now - t).count();
      t = now;
      return d;
    };
    r.seconds_passes = lap();
    if(m_options.anchor_boundary_vertices && !cancelled)
      anchor_boundary_vertices(ws, r);
    r.seconds_anchoring = lap();
    if(m_options.thicken_boundary_ears && !cancelled)
      thicken_ears(ws, r);
    r.seconds_ears = lap();
    if(m_options.secure_boundary_pushes && !cancelled)
      secure_pushes(ws, r, cancelled);
    r.seconds_pushes = lap();
    ws.finish();
    summarize(r.min_dihedral_after, r.below_5_after, r.below_10_after, r.marked_after);
    r.status = cancelled ? Mesh_status::cancelled : Mesh_status::success;
    r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    m_visitor.on_stage_end("sliver elimination", r.seconds);
    return r;
  }

private:
  // Only the cells changed nearby since their last try by the edge SD can
  // flip for it now; the angle-marked ones may also move (random trials).
  void back_to_edge_sd(const Sliver_workspace_3<GT>& ws)
  {
    m_use_sd = true;
    m_dirty.resize(ws.capacity(), 1);
    m_sd_dirty.resize(ws.capacity(), 1);
    // An edge removal looks at rings of up to 7 cells, farther than a change
    // touches: then every cell is retried.
    for(Index c = 0; c < ws.capacity(); ++c)
      m_dirty[c] = m_options.edge_removal || m_sd_dirty[c] ||
                   (ws.is_alive(c) && ws.min_dihedral(c) < m_min_dihedral);
  }

  bool marked(const Sliver_workspace_3<GT>& ws, Index c) const
  {
    return ws.min_dihedral(c) < m_min_dihedral || (m_use_sd && !(ws.edge_sd(c) <= m_options.edge_sd_threshold));
  }

  bool movable(const Sliver_workspace_3<GT>& ws, Index v) const
  {
    // Steiner points (past the protected flags) are free.
    return !ws.on_boundary(v) && (m_protected == nullptr || v >= m_protected->size() || !(*m_protected)[v]);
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

  // At most one entry per cell and version: the key depends on nothing
  // else, so a second one would only be popped as stale (on the liver,
  // duplicates made the heap 80 times the number of marked cells).
  void push(Queue& q, const Sliver_workspace_3<GT>& ws, Index c)
  {
    if(!ws.is_alive(c) || !marked(ws, c))
      return;
    if(m_queued.size() < ws.capacity())
      m_queued.resize(ws.capacity(), 0);
    const std::uint32_t tag = ws.version(c) + 1;
    if(m_queued[c] == tag)
      return;
    m_queued[c] = tag;
    q.emplace(ws.min_dihedral(c), c, ws.version(c));
  }

  // A cell whose neighbourhood changed is worth another try: flag it and
  // queue it if marked.
  void touch(Queue& q, const Sliver_workspace_3<GT>& ws, Index c)
  {
    if(m_dirty.size() < ws.capacity())
      m_dirty.resize(ws.capacity(), 1);
    if(m_sd_dirty.size() < ws.capacity())
      m_sd_dirty.resize(ws.capacity(), 1);
    if(!ws.is_alive(c))
      return;
    m_dirty[c] = 1;
    m_sd_dirty[c] = 1;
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
    for(Index c : m_touched)
      touch(q, ws, c);
    m_touched_vertices.clear();
    for(Index s : m_slots)
      for(Index v : mesh.cells[s])
        if(movable(ws, v))
          m_touched_vertices.push_back(v);
    std::sort(m_touched_vertices.begin(), m_touched_vertices.end());
    m_touched_vertices.erase(std::unique(m_touched_vertices.begin(), m_touched_vertices.end()),
                             m_touched_vertices.end());
    for(Index v : m_touched_vertices)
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

  // The smallest altitude of a tet, 3V / (largest face area): an explicit
  // time step scales with it, so anchoring never lowers it (a Steiner point
  // in a small star would make tets that set the whole mesh's step).
  static double min_altitude(const typename GT::Point_3& a, const typename GT::Point_3& b,
                             const typename GT::Point_3& c, const typename GT::Point_3& d)
  {
    const qm::Vec3 p[4] = {qm::to_vec3(a), qm::to_vec3(b), qm::to_vec3(c), qm::to_vec3(d)};
    const double six_v = qm::dot(qm::cross(qm::sub(p[1], p[0]), qm::sub(p[2], p[0])), qm::sub(p[3], p[0]));
    double largest = 0;
    for(int i = 0; i < 4; ++i)
    {
      const qm::Vec3 &u = p[(i + 1) % 4], &v = p[(i + 2) % 4], &w = p[(i + 3) % 4];
      largest = std::max(largest, qm::norm(qm::cross(qm::sub(v, u), qm::sub(w, u))));
    }
    return largest > 0 ? six_v / largest : 0;
  }

  double cells_min_altitude(const Index* cells, std::size_t n) const
  {
    double h = std::numeric_limits<double>::infinity();
    for(std::size_t k = 0; k < n; ++k)
    {
      const auto& t = m_mesh.cells[cells[k]];
      h = std::min(h, min_altitude(m_mesh.points[t[0]], m_mesh.points[t[1]], m_mesh.points[t[2]], m_mesh.points[t[3]]));
    }
    return h;
  }

  // The vertex of the cell across face i of cell k that k lacks (no_index
  // if the face is on the boundary).
  static Index apex_across(const Sliver_workspace_3<GT>& ws, Index k, int i)
  {
    const Index n = ws.mesh().neighbors[k][i];
    Index d = no_index;
    if(n != no_index)
      for(Index w : ws.mesh().cells[n])
        if(ws.index_in(k, w) < 0)
          d = w;
    return d;
  }

  // The 2-3 flip of cell k across its face i, whose far apex is d: d takes
  // the place of each other vertex of k in turn. False if a new tet is not
  // positive (exact); else the three tets, their worst min dihedral (in
  // `worst`) and their smallest altitude (in `altitude`).
  static bool flip_23_cells(const Sliver_workspace_3<GT>& ws, Index k, int i, Index d,
                            std::array<std::array<Index, 4>, 3>& fresh, double& worst, double& altitude)
  {
    const auto& P = ws.mesh().points;
    for(int j = 0, m = 0; j < 4; ++j)
    {
      if(j == i)
        continue;
      std::array<Index, 4> t = ws.mesh().cells[k];
      t[j] = d;
      if(!ws.positive(P[t[0]], P[t[1]], P[t[2]], P[t[3]]))
        return false;
      worst = std::min(worst, tet_min_dihedral(P[t[0]], P[t[1]], P[t[2]], P[t[3]]));
      altitude = std::min(altitude, min_altitude(P[t[0]], P[t[1]], P[t[2]], P[t[3]]));
      fresh[std::size_t(m++)] = t;
    }
    return true;
  }

  // See Sliver_options::anchor_boundary_vertices. In vertex order; the
  // best admissible 2-3 flip of each unanchored vertex's star.
  void anchor_boundary_vertices(Sliver_workspace_3<GT>& ws, Sliver_elimination_report& r)
  {
    const auto& mesh = ws.mesh();
    std::vector<char> anchored(mesh.points.size(), 0), used(mesh.points.size(), 0);
    for(Index c = 0; c < ws.capacity(); ++c)
      if(ws.is_alive(c))
        for(Index u : mesh.cells[c])
        {
          used[u] = 1;
          for(Index w : mesh.cells[c])
            if(!ws.on_boundary(w))
              anchored[u] = 1;
        }
    using Cell = std::array<Index, 4>;
    std::array<Cell, 3> best_cells, fresh;
    for(Index v = 0; v < mesh.points.size(); ++v)
    {
      if(!used[v] || !ws.on_boundary(v) || anchored[v])
        continue;
      vertex_star(ws, v, m_star);
      double best = -1;
      Index best_k = no_index, best_n = no_index;
      for(Index k : m_star)
      {
        const int i = ws.index_in(k, v);
        const Index n = mesh.neighbors[k][i];
        if(n == no_index)
          continue; // the face opposite v is on the boundary
        const Index d = apex_across(ws, k, i);
        if(d == no_index || ws.on_boundary(d))
          continue;
        double worst = 10, altitude = std::numeric_limits<double>::infinity();
        const bool ok = flip_23_cells(ws, k, i, d, fresh, worst, altitude);
        const double old_worst = std::min(ws.min_dihedral(k), ws.min_dihedral(n));
        const Index pair[2] = {k, n};
        if(ok && worst >= std::min(old_worst, m_min_dihedral) && altitude >= cells_min_altitude(pair, 2) &&
           worst > best)
        {
          best = worst;
          best_cells = fresh;
          best_k = k;
          best_n = n;
        }
      }
      if(best_k == no_index)
      {
        // No admissible flip: an interior point in v's star, the star
        // re-filled as a cone from it.
        if(anchor_by_point(ws, v, r))
        {
          anchored.resize(mesh.points.size(), 1); // the new point
          used.resize(mesh.points.size(), 1);
          for(Index k : m_star)
            for(Index u : mesh.cells[k])
              anchored[u] = 1;
        }
        else
          ++r.unanchored_vertices;
        continue;
      }
      const Index old_cells[2] = {best_k, best_n};
      ws.replace(old_cells, 2, best_cells.data(), 3, m_slots);
      ++r.flips_23;
      ++r.anchored_vertices;
      for(const Cell& t : best_cells)
        for(Index u : t)
          anchored[u] = 1;
    }
  }

  // The smallest altitude of the triangle (a, b, c): twice its area over its longest edge.
  static double triangle_altitude(const typename GT::Point_3& a, const typename GT::Point_3& b,
                                  const typename GT::Point_3& c)
  {
    const qm::Vec3 p = qm::to_vec3(a), q = qm::to_vec3(b), w = qm::to_vec3(c);
    const double longest =
        std::max({qm::norm(qm::sub(q, p)), qm::norm(qm::sub(w, q)), qm::norm(qm::sub(p, w))});
    return longest > 0 ? qm::norm(qm::cross(qm::sub(q, p), qm::sub(w, p))) / longest : 0;
  }

  // A tet's smallest altitude is at most that of each of its faces; an ear
  // over a ridge of dihedral angle t reaches about sin(t) of its faces'.
  static constexpr double ear_thickness = 0.9;
  // A re-fill of an ear must beat the cells it replaces by this factor, so
  // that rounding cannot make two re-fills undo each other.
  static constexpr double ear_gain = 1 + 1e-3;

  // See Sliver_options::thicken_boundary_ears. Thinnest ear first (ties by
  // slot: deterministic); each is re-filled at most once.
  void thicken_ears(Sliver_workspace_3<GT>& ws, Sliver_elimination_report& r)
  {
    struct Ear
    {
      double altitude;
      Index cell;
      std::uint32_t version;
    };
    std::vector<Ear> ears;
    for(Index c = 0; c < ws.capacity(); ++c)
    {
      double h = 0;
      if(ws.is_alive(c) && thin_ear(ws, c, h))
        ears.push_back(Ear{h, c, ws.version(c)});
    }
    std::sort(ears.begin(), ears.end(), [](const Ear& x, const Ear& y) {
      return x.altitude < y.altitude || (x.altitude == y.altitude && x.cell < y.cell);
    });
    for(const Ear& e : ears)
      if(ws.is_alive(e.cell) && ws.version(e.cell) == e.version) // else changed by an earlier re-fill
        r.thickened_ears += thicken_ear(ws, e.cell, r);
    // What is left is counted on the mesh as it ends (an ear re-filled by a
    // neighbour's cavity, or a thin one that a re-fill made, is counted too).
    for(Index c = 0; c < ws.capacity(); ++c)
    {
      double h = 0;
      r.thin_ears_left += ws.is_alive(c) && thin_ear(ws, c, h);
    }
  }

  // Cell `c` has two or more faces on the boundary and a smallest altitude
  // `h` under ear_thickness of theirs.
  bool thin_ear(const Sliver_workspace_3<GT>& ws, Index c, double& h) const
  {
    const auto& mesh = ws.mesh();
    const auto& P = mesh.points;
    const auto& t = mesh.cells[c];
    int on_surface = 0;
    double face_altitude = std::numeric_limits<double>::infinity();
    for(int i = 0; i < 4; ++i)
      if(mesh.neighbors[c][i] == no_index)
      {
        ++on_surface;
        face_altitude = std::min(face_altitude, triangle_altitude(P[t[(i + 1) % 4]], P[t[(i + 2) % 4]], P[t[(i + 3) % 4]]));
      }
    if(on_surface < 2)
      return false;
    h = min_altitude(P[t[0]], P[t[1]], P[t[2]], P[t[3]]);
    return h < ear_thickness * face_altitude;
  }

  // The point of try_insert()'s candidates for cell `c` whose cavity (its
  // Bowyer-Watson one, or the least one) re-fills with the largest smallest
  // altitude above `best_altitude` and above the cavity's own (by 0.1%), no
  // tet under min(the cavity's worst, min_dihedral_deg) made. False when none.
  bool best_insertion(const Sliver_workspace_3<GT>& ws, Index c, double& best_altitude, qm::Vec3& best_point,
                      std::vector<Index>& best_cavity) const
  {
    const auto& P = ws.mesh().points;
    std::vector<qm::Vec3> candidates;
    insertion_candidates(ws, c, candidates);
    std::vector<Index> cavity;
    bool found = false;
    for(bool bowyer_watson : {true, false})
      for(const qm::Vec3& x : candidates)
      {
        const typename GT::Point_3 q(x[0], x[1], x[2]);
        double cavity_worst = 10, worst = 10;
        if(!insertion_cavity(ws, c, q, bowyer_watson, -1, cavity, cavity_worst, worst, false) ||
           worst < std::min(cavity_worst, m_min_dihedral))
          continue;
        double altitude = std::numeric_limits<double>::infinity();
        for(const auto& f : cavity_faces(ws.mesh(), cavity))
          altitude = std::min(altitude, min_altitude(P[f[0]], P[f[1]], P[f[2]], q));
        if(altitude > best_altitude && altitude > cells_min_altitude(cavity.data(), cavity.size()) * ear_gain)
        {
          best_altitude = altitude;
          best_cavity = cavity;
          best_point = x;
          found = true;
        }
      }
    return found;
  }

  // The ear `c` re-filled, whichever of these gives the larger smallest
  // altitude: the best 2-3 flip across one of its inner faces, or a point
  // inserted Bowyer-Watson style (try_insert()'s candidates and cavities).
  // (A cone from one point over the ear and its neighbours, grown by up to
  // two layers, won on 4 of about 300 ears of elephant and of femur, at a
  // third of the sliver step's time: left out.)
  bool thicken_ear(Sliver_workspace_3<GT>& ws, Index c, Sliver_elimination_report& r)
  {
    using Cell = std::array<Index, 4>;
    const auto& mesh = ws.mesh();
    double best_altitude = 0; // each candidate must also beat the cells it replaces
    enum { keep, flip, insert } choice = keep;
    // 2-3 flips: the ear's apex opposite an inner face joins that neighbour's apex.
    std::array<Cell, 3> flip_cells{}, fresh{};
    Index flip_with = no_index;
    for(int i = 0; i < 4; ++i)
    {
      const Index n = mesh.neighbors[c][i];
      if(n == no_index)
        continue;
      const Index d = apex_across(ws, c, i);
      double worst = 10, altitude = std::numeric_limits<double>::infinity();
      const bool ok = d != no_index && flip_23_cells(ws, c, i, d, fresh, worst, altitude);
      // the guards over the two cells the flip replaces
      const Index pair[2] = {c, n};
      if(ok && worst >= std::min({ws.min_dihedral(c), ws.min_dihedral(n), m_min_dihedral}) &&
         altitude > best_altitude && altitude > cells_min_altitude(pair, 2) * ear_gain)
      {
        best_altitude = altitude;
        flip_cells = fresh;
        flip_with = n;
        choice = flip;
      }
    }
    // A point inserted with its Bowyer-Watson cavity, or the least one.
    std::vector<Index> best_cavity;
    qm::Vec3 best_point{};
    if(best_insertion(ws, c, best_altitude, best_point, best_cavity))
      choice = insert;
    if(choice == keep)
      return false;
    if(choice == flip)
    {
      const Index old_cells[2] = {c, flip_with};
      ws.replace(old_cells, 2, flip_cells.data(), 3, m_slots);
      ++r.flips_23;
      return true;
    }
    insert_point(ws, best_point, best_cavity);
    ++r.steiner_points;
    return true;
  }

  static Eigen::Vector3d to_eigen(const typename GT::Point_3& p)
  {
    const qm::Vec3 q = qm::to_vec3(p);
    return Eigen::Vector3d(q[0], q[1], q[2]);
  }

  // Scratch of one push test (one per thread when they run in parallel).
  struct Push_scratch
  {
    std::vector<Index> own_star, star, vertices, slots, kept;
    std::vector<std::array<Index, 4>> cells;
  };

  // The star of v, as vertex_star() finds it but without the workspace's
  // visit marks, so that threads can share the workspace. Boundary stars
  // of a finished mesh are small: the linear search costs less than marks.
  static void star_of(const Sliver_workspace_3<GT>& ws, Index v, std::vector<Index>& star)
  {
    const auto& mesh = ws.mesh();
    star.clear();
    if(ws.vertex_cell(v) == no_index)
      return;
    star.push_back(ws.vertex_cell(v));
    for(std::size_t k = 0; k < star.size(); ++k)
      for(int i = 0; i < 4; ++i)
      {
        const Index n = mesh.neighbors[star[k]][i];
        if(mesh.cells[star[k]][i] != v && n != no_index && std::find(star.begin(), star.end(), n) == star.end())
          star.push_back(n);
      }
  }

  // Where the fitness check pushes boundary vertex v (its star in `star`):
  // inward along the area-weighted normal of its boundary faces, by
  // depth_fraction of its shortest edge. False if v has no boundary face.
  static bool push_of(const Sliver_workspace_3<GT>& ws, Index v, const std::vector<Index>& star,
                      Eigen::Vector3d& inward, double& depth)
  {
    const auto& mesh = ws.mesh();
    const Eigen::Vector3d x = to_eigen(mesh.points[v]);
    Eigen::Vector3d normal = Eigen::Vector3d::Zero();
    double shortest = std::numeric_limits<double>::infinity();
    for(Index k : star)
    {
      const auto& t = mesh.cells[k];
      for(int i = 0; i < 4; ++i)
      {
        if(t[i] != v)
          shortest = std::min(shortest, (to_eigen(mesh.points[t[i]]) - x).norm());
        if(t[i] == v || mesh.neighbors[k][i] != no_index)
          continue;
        const Eigen::Vector3d a = to_eigen(mesh.points[t[outward_facet[i][0]]]);
        normal += (to_eigen(mesh.points[t[outward_facet[i][1]]]) - a)
                      .cross(to_eigen(mesh.points[t[outward_facet[i][2]]]) - a);
      }
    }
    const double length = normal.norm();
    if(!(length > 0) || !(shortest < std::numeric_limits<double>::infinity()))
      return false;
    inward = -normal / length;
    depth = simulation::Push_parameters{}.depth_fraction * shortest;
    return true;
  }

  // The pushed point inside v's star, every star cell positive with it in
  // v's place (doubles: a filter, not a proof). A push that stays in the
  // star with the neighbours held comes back when released; one that
  // leaves it is worth the push test (femur: about 1 in 11 boundary vertices).
  static bool push_stays_in_star(const Sliver_workspace_3<GT>& ws, Index v, const std::vector<Index>& star,
                                 const Eigen::Vector3d& pushed)
  {
    const auto& mesh = ws.mesh();
    for(Index k : star)
    {
      Eigen::Vector3d q[4];
      for(int i = 0; i < 4; ++i)
        q[i] = mesh.cells[k][i] == v ? pushed : to_eigen(mesh.points[mesh.cells[k][i]]);
      if(!((q[1] - q[0]).cross(q[2] - q[0]).dot(q[3] - q[0]) > 0))
        return false;
    }
    return true;
  }

  // The push test of v on the mesh with `old_cells` replaced by
  // `new_cells`, which may use one vertex past the last, at `extra`; the
  // slots of the tets it leaves inverted go to `inverted` if given.
  static bool push_inverts(const Sliver_workspace_3<GT>& ws, Index v, const Eigen::Vector3d& inward,
                           const Index* old_cells, int n_old, const std::array<Index, 4>* new_cells, int n_new,
                           const typename GT::Point_3* extra, Push_scratch& s, std::vector<Index>* inverted = nullptr)
  {
    const auto& mesh = ws.mesh();
    // The stars of v, of its neighbours and of the replaced cells' vertices
    // hold every star the test needs, after the change too.
    s.vertices.clear();
    star_of(ws, v, s.star);
    for(Index k : s.star)
      s.vertices.insert(s.vertices.end(), mesh.cells[k].begin(), mesh.cells[k].end());
    for(int k = 0; k < n_old; ++k)
      s.vertices.insert(s.vertices.end(), mesh.cells[old_cells[k]].begin(), mesh.cells[old_cells[k]].end());
    std::sort(s.vertices.begin(), s.vertices.end());
    s.vertices.erase(std::unique(s.vertices.begin(), s.vertices.end()), s.vertices.end());
    s.slots.clear();
    for(Index u : s.vertices)
    {
      star_of(ws, u, s.star);
      s.slots.insert(s.slots.end(), s.star.begin(), s.star.end());
    }
    std::sort(s.slots.begin(), s.slots.end());
    s.slots.erase(std::unique(s.slots.begin(), s.slots.end()), s.slots.end());
    s.cells.clear();
    s.kept.clear();
    for(Index k : s.slots)
      if(std::find(old_cells, old_cells + n_old, k) == old_cells + n_old)
      {
        s.cells.push_back(mesh.cells[k]);
        s.kept.push_back(k);
      }
    s.cells.insert(s.cells.end(), new_cells, new_cells + n_new);
    const Index past = Index(mesh.points.size());
    const bool fails = push_leaves_inverted(
        v, inward, s.cells, [&](Index u) -> const typename GT::Point_3& { return u == past ? *extra : mesh.points[u]; },
        inverted);
    if(inverted != nullptr) // from places in s.cells to slots (the new cells have none)
    {
      std::size_t w = 0;
      for(Index k : *inverted)
        if(k < s.kept.size())
          (*inverted)[w++] = s.kept[k];
      inverted->resize(w);
    }
    return fails;
  }
  bool push_inverts(const Sliver_workspace_3<GT>& ws, Index v, const Eigen::Vector3d& inward,
                    const Index* old_cells, int n_old, const std::array<Index, 4>* new_cells, int n_new,
                    const typename GT::Point_3* extra, std::vector<Index>* inverted = nullptr)
  {
    return push_inverts(ws, v, inward, old_cells, n_old, new_cells, n_new, extra, m_push_scratch, inverted);
  }

  // Does boundary vertex v need a new star: its push leaves the star with
  // the neighbours held, and the push test leaves a tet inverted?
  static bool push_fails(const Sliver_workspace_3<GT>& ws, Index v, Eigen::Vector3d& inward, double& depth,
                         Push_scratch& s)
  {
    star_of(ws, v, s.own_star);
    if(s.own_star.empty() || !push_of(ws, v, s.own_star, inward, depth))
      return false;
    if(push_stays_in_star(ws, v, s.own_star, to_eigen(ws.mesh().points[v]) + depth * inward))
      return false;
    return push_inverts(ws, v, inward, nullptr, 0, nullptr, 0, nullptr, s);
  }

  // push_fails() of each of `vertices`, on all cores when TBB is there
  // (each test reads the mesh only: the same answers on any thread count).
  static std::vector<char> pushes_failing(const Sliver_workspace_3<GT>& ws, const std::vector<Index>& vertices)
  {
    std::vector<char> fails(vertices.size(), 0);
    auto test = [&](std::size_t begin, std::size_t end) {
      Push_scratch s;
      Eigen::Vector3d inward;
      double depth = 0;
      for(std::size_t i = begin; i < end; ++i)
        fails[i] = push_fails(ws, vertices[i], inward, depth, s);
    };
#ifdef CGAL_LINKED_WITH_TBB
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, vertices.size(), 64),
                      [&](const tbb::blocked_range<std::size_t>& range) { test(range.begin(), range.end()); });
#else
    test(0, vertices.size());
#endif
    return fails;
  }

  // See Sliver_options::secure_boundary_pushes. In vertex order: every
  // boundary vertex tested at once (in parallel), then each failing one
  // given a new star, a vertex near an earlier change tested again first;
  // a second round over the boundary vertices near the first round's
  // changes; then the vertices still failing are counted.
  void secure_pushes(Sliver_workspace_3<GT>& ws, Sliver_elimination_report& r, bool& cancelled)
  {
    const auto& mesh = ws.mesh();
    std::vector<Index> work, next, failed, star;
    for(Index v = 0; v < mesh.points.size(); ++v)
      if(ws.on_boundary(v) && ws.vertex_cell(v) != no_index)
        work.push_back(v);
    // The guards of a change: no tet thinner than the thinnest there is (the
    // explicit time step stays), none under min(the cells replaced,
    // push_guard_deg or the mesh's worst angle if higher: the min dihedral
    // never drops).
    m_altitude_floor = std::numeric_limits<double>::infinity();
    double worst = std::numeric_limits<double>::infinity();
    for(Index c = 0; c < ws.capacity(); ++c)
      if(ws.is_alive(c))
      {
        m_altitude_floor = std::min(m_altitude_floor, cells_min_altitude(&c, 1));
        worst = std::min(worst, ws.min_dihedral(c));
      }
    m_push_min_dihedral = std::max(push_guard_deg * 3.14159265358979323846 / 180.0, worst);
    Eigen::Vector3d inward;
    double depth = 0;
    // A change of the cells in m_slots changes the push test of the vertices
    // that share a cell with one of theirs (the test reads the stars of v
    // and of its neighbours): those on the boundary go to `out`.
    std::vector<char> changed_near(mesh.points.size(), 0);
    auto near_change = [&](std::vector<Index>& out) {
      std::vector<Index> ring;
      for(Index s : m_slots)
        ring.insert(ring.end(), mesh.cells[s].begin(), mesh.cells[s].end());
      std::sort(ring.begin(), ring.end());
      ring.erase(std::unique(ring.begin(), ring.end()), ring.end());
      for(Index u : ring)
      {
        star_of(ws, u, star);
        for(Index k : star)
          for(Index w : mesh.cells[k])
            if(ws.on_boundary(w))
            {
              out.push_back(w);
              changed_near[w] = 1;
            }
      }
    };
    for(int round = 0; round < 2 && !work.empty(); ++round)
    {
      next.clear();
      std::fill(changed_near.begin(), changed_near.end(), 0);
      if(m_visitor.should_stop())
      {
        cancelled = true;
        return;
      }
      const std::vector<char> fails = pushes_failing(ws, work);
      for(std::size_t i = 0; i < work.size(); ++i)
      {
        if((i & 255) == 0 && m_visitor.should_stop())
        {
          cancelled = true;
          return;
        }
        const Index v = work[i];
        if(changed_near[v] ? !push_fails(ws, v, inward, depth, m_push_scratch) : !fails[i])
          continue;
        star_of(ws, v, star);
        push_of(ws, v, star, inward, depth);
        if(secure_push(ws, v, inward, depth, r))
        {
          ++r.secured_pushes;
          near_change(next);
        }
        else
          failed.push_back(v);
      }
      std::sort(next.begin(), next.end());
      next.erase(std::unique(next.begin(), next.end()), next.end());
      work.swap(next);
    }
    // Still failing: the refused ones and those near the last round's changes.
    failed.insert(failed.end(), work.begin(), work.end());
    std::sort(failed.begin(), failed.end());
    failed.erase(std::unique(failed.begin(), failed.end()), failed.end());
    for(char f : pushes_failing(ws, failed))
      r.unsecured_pushes += f != 0;
  }

  // The best change found for a push (Sliver_options::secure_boundary_pushes).
  struct Push_fix
  {
    double worst = -1; // its worst min dihedral
    enum { none, flip, insert } kind = none;
    std::array<std::array<Index, 4>, 3> flip_cells{};
    Index flip_pair[2] = {no_index, no_index};
    std::vector<Index> cavity;
    qm::Vec3 point{};
  };

  // The 2-3 flip of cell k with its neighbour across face i, if it beats
  // `fix`, keeps the guards and passes v's push test.
  void consider_flip(const Sliver_workspace_3<GT>& ws, Index v, const Eigen::Vector3d& inward, Index k, int i,
                     Push_fix& fix)
  {
    const auto& mesh = ws.mesh();
    const Index n = mesh.neighbors[k][i];
    if(n == no_index)
      return;
    const Index d = apex_across(ws, k, i);
    std::array<std::array<Index, 4>, 3> fresh;
    double worst = 10, altitude = std::numeric_limits<double>::infinity();
    if(d == no_index || !flip_23_cells(ws, k, i, d, fresh, worst, altitude))
      return;
    const Index pair[2] = {k, n};
    if(worst <= fix.worst || worst < std::min({ws.min_dihedral(k), ws.min_dihedral(n), m_push_min_dihedral}) ||
       altitude < m_altitude_floor || push_inverts(ws, v, inward, pair, 2, fresh.data(), 3, nullptr))
      return;
    fix.worst = worst;
    fix.kind = Push_fix::flip;
    fix.flip_cells = fresh;
    fix.flip_pair[0] = k;
    fix.flip_pair[1] = n;
  }

  // A point near `x0` (in or near cell c) with its Bowyer-Watson cavity or
  // the least one, moved within the cavity's kernel to raise its worst
  // angle; kept in `fix` as consider_flip() keeps a flip.
  void consider_point(const Sliver_workspace_3<GT>& ws, Index v, const Eigen::Vector3d& inward, Index c,
                      const qm::Vec3& x0, Push_fix& fix)
  {
    using Point_3 = typename GT::Point_3;
    const auto& mesh = ws.mesh();
    const auto& P = mesh.points;
    const Point_3 q0(x0[0], x0[1], x0[2]);
    c = walk_to(ws, c, q0);
    if(c == no_index)
      return; // outside
    for(bool bowyer_watson : {true, false})
    {
      double worst_old = 10, worst_new = 10;
      if(!insertion_cavity(ws, c, q0, bowyer_watson, -1, m_push_cavity, worst_old, worst_new, false))
        continue;
      const auto faces = cavity_faces(mesh, m_push_cavity);
      m_cone.clear();
      for(const auto& f : faces)
        m_cone.push_back(Cone_cell{{f[0], f[1], f[2], no_index}, 3, tet_min_dihedral(P[f[0]], P[f[1]], P[f[2]], q0),
                                   Index(m_cone.size())});
      sort_cone(m_cone);
      qm::Vec3 y = x0;
      climb_apex(ws, 4, y, worst_new);
      if(worst_new <= fix.worst || worst_new < std::min(worst_old, m_push_min_dihedral))
        continue;
      const Point_3 q(y[0], y[1], y[2]);
      double altitude = std::numeric_limits<double>::infinity();
      for(const auto& f : faces)
        altitude = std::min(altitude, min_altitude(P[f[0]], P[f[1]], P[f[2]], q));
      if(altitude < m_altitude_floor)
        continue;
      m_new_cells.clear();
      for(const auto& f : faces)
        m_new_cells.push_back({f[0], f[1], f[2], Index(P.size())});
      if(push_inverts(ws, v, inward, m_push_cavity.data(), int(m_push_cavity.size()), m_new_cells.data(),
                      int(m_new_cells.size()), &q))
        continue;
      fix.worst = worst_new;
      fix.kind = Push_fix::insert;
      fix.cavity = m_push_cavity;
      fix.point = y;
    }
  }

  // A new star for boundary vertex v (see Sliver_options::secure_boundary_pushes):
  // flips across the faces opposite v and points below it; failing those,
  // flips and points around the tets the push inverts (a neighbour's star
  // may be the one that goes through).
  bool secure_push(Sliver_workspace_3<GT>& ws, Index v, const Eigen::Vector3d& inward, double depth,
                   Sliver_elimination_report& r)
  {
    const auto& mesh = ws.mesh();
    std::vector<Index> star;
    vertex_star(ws, v, star);
    Push_fix fix;
    for(Index k : star)
      consider_flip(ws, v, inward, k, ws.index_in(k, v), fix);
    const Eigen::Vector3d x = to_eigen(mesh.points[v]);
    for(double t : {1.5, 2.0, 3.0})
    {
      const Eigen::Vector3d y = x + t * depth * inward;
      consider_point(ws, v, inward, star.front(), qm::Vec3{y.x(), y.y(), y.z()}, fix);
    }
    if(fix.kind == Push_fix::none)
    {
      std::vector<Index> inverted;
      push_inverts(ws, v, inward, nullptr, 0, nullptr, 0, nullptr, &inverted);
      std::vector<qm::Vec3> candidates;
      for(Index k : inverted)
      {
        for(int i = 0; i < 4; ++i)
          consider_flip(ws, v, inward, k, i, fix);
        insertion_candidates(ws, k, candidates);
        for(const qm::Vec3& q : candidates)
          consider_point(ws, v, inward, k, q, fix);
      }
    }
    if(fix.kind == Push_fix::none)
      return false;
    if(fix.kind == Push_fix::flip)
    {
      ws.replace(fix.flip_pair, 2, fix.flip_cells.data(), 3, m_slots);
      ++r.flips_23;
      return true;
    }
    insert_point(ws, fix.point, fix.cavity);
    ++r.steiner_points;
    return true;
  }

  // Up to `rounds` improve_apex() steps of the apex `y` of m_cone (sorted,
  // worst first), its worst angle in `fy`; the cone's qualities follow.
  void climb_apex(const Sliver_workspace_3<GT>& ws, int rounds, qm::Vec3& y, double& fy)
  {
    const auto& mesh = ws.mesh();
    qm::Vec3 z;
    double fz;
    for(int round = 0; round < rounds && improve_apex(ws, m_cone, y, m_move, m_rng, z, fz); ++round)
    {
      y = z;
      fy = fz;
      const typename GT::Point_3 p(y[0], y[1], y[2]);
      for(Cone_cell& k : m_cone)
        k.quality = tet_min_dihedral(mesh.points[k.v[0]], mesh.points[k.v[1]], mesh.points[k.v[2]], p);
      sort_cone(m_cone);
    }
  }

  // A free point inside the star of boundary vertex v (in m_star), placed
  // by improve_apex() from each star cell's centroid that sees the whole
  // star's boundary; kept when no tet under min(the star's worst,
  // min_dihedral_deg) is made. The star becomes the cone from it (m_star
  // then holds the new cells).
  bool anchor_by_point(Sliver_workspace_3<GT>& ws, Index v, Sliver_elimination_report& r)
  {
    using Point_3 = typename GT::Point_3;
    const auto& mesh = ws.mesh();
    double worst_old = 10;
    for(Index k : m_star)
      worst_old = std::min(worst_old, ws.min_dihedral(k));
    const std::vector<std::array<Index, 3>> faces = cavity_faces(mesh, m_star);
    double best = -1;
    qm::Vec3 best_point{};
    for(Index k : m_star)
    {
      qm::Vec3 x{0, 0, 0};
      for(Index u : mesh.cells[k])
      {
        const qm::Vec3 pu = qm::to_vec3(mesh.points[u]);
        for(int i = 0; i < 3; ++i)
          x[i] += pu[i] / 4;
      }
      const Point_3 s0(x[0], x[1], x[2]);
      m_cone.clear();
      bool inside = true;
      for(const auto& f : faces)
      {
        if(!ws.positive(mesh.points[f[0]], mesh.points[f[1]], mesh.points[f[2]], s0))
          inside = false;
        const double q = tet_min_dihedral(mesh.points[f[0]], mesh.points[f[1]], mesh.points[f[2]], s0);
        m_cone.push_back(Cone_cell{{f[0], f[1], f[2], no_index}, 3, q, Index(m_cone.size())});
      }
      if(!inside)
        continue;
      sort_cone(m_cone);
      qm::Vec3 y = x;
      double fy = m_cone.front().quality;
      climb_apex(ws, 6, y, fy);
      if(fy > best)
      {
        best = fy;
        best_point = y;
      }
    }
    if(best < std::min(worst_old, m_min_dihedral))
      return false;
    {
      const Point_3 q(best_point[0], best_point[1], best_point[2]);
      double altitude = std::numeric_limits<double>::infinity();
      for(const auto& f : faces)
        altitude = std::min(altitude, min_altitude(mesh.points[f[0]], mesh.points[f[1]], mesh.points[f[2]], q));
      if(altitude < cells_min_altitude(m_star.data(), m_star.size()))
        return false;
    }
    const Index w = ws.add_vertex(Point_3(best_point[0], best_point[1], best_point[2]));
    m_move_tries.push_back(0);
    m_new_cells.clear();
    for(const auto& f : faces)
      m_new_cells.push_back({f[0], f[1], f[2], w});
    const std::vector<Index> old_cells = m_star;
    ws.replace(old_cells.data(), int(old_cells.size()), m_new_cells.data(), int(m_new_cells.size()), m_slots);
    m_star = m_slots;
    ++r.steiner_points;
    ++r.anchored_vertices;
    (void)v;
    return true;
  }

  bool try_flip(Sliver_workspace_3<GT>& ws, Index c, Queue& q, Sliver_elimination_report& r)
  {
    const Flip_candidate f = best_flip(ws, c, true, true, true, m_scratch_cells, m_scratch_ring, m_options.edge_removal);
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
    case Flip_kind::flip_44: ++r.flips_44; break;
    default: ++r.edge_removals; break;
    }
    touch_after_flip(q, ws);
    return true;
  }

  // Moves the free vertices of `c`; `limited` tells that a vertex was
  // skipped for having used up its tries in this pass.
  bool try_moves(Sliver_workspace_3<GT>& ws, Index c, Queue& q, Sliver_elimination_report& r, bool& limited)
  {
    limited = false;
    if(!m_options.smoothing && !m_options.perturbation && !m_options.gradient_moves)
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
      for(int round = 0; round < 3 && improve_vertex(ws, v, m_move, m_rng, m_star, m_cone); ++round)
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

  /*!
   * Removes a free vertex of `c` by collapsing it onto a neighbour w: its
   * star is replaced by the cone from w over the star's faces that do not
   * hold w. A badly placed free vertex (a Steiner point between two close
   * sheets of the surface, say) is often better gone than moved. Kept only
   * when every new cell is positive (exact), which makes the cone a valid
   * filling of the star, and the star's worst angle rises.
   */
  bool try_collapse(Sliver_workspace_3<GT>& ws, Index c, Queue& q, Sliver_elimination_report& r)
  {
    const auto& mesh = ws.mesh();
    const auto t = mesh.cells[c];
    for(Index v : t)
    {
      // An input point is never removed, even where it may move.
      if(!movable(ws, v) || (v < mesh.input_vertex.size() && mesh.input_vertex[v] != no_index))
        continue;
      vertex_star(ws, v, m_star);
      double old_worst = 10;
      std::vector<Index> ring;
      for(Index k : m_star)
      {
        old_worst = std::min(old_worst, ws.min_dihedral(k));
        for(Index w : mesh.cells[k])
          if(w != v)
            ring.push_back(w);
      }
      std::sort(ring.begin(), ring.end());
      ring.erase(std::unique(ring.begin(), ring.end()), ring.end());
      double best = old_worst + m_move.min_gain;
      Index best_w = no_index;
      for(Index w : ring)
      {
        double worst = 10;
        for(Index k : m_star)
        {
          auto u = mesh.cells[k];
          if(std::find(u.begin(), u.end(), w) != u.end())
            continue; // flattened onto edge (v, w): gone
          for(Index& x : u)
            if(x == v)
              x = w;
          const auto &p0 = mesh.points[u[0]], &p1 = mesh.points[u[1]], &p2 = mesh.points[u[2]],
                     &p3 = mesh.points[u[3]];
          if(!ws.positive(p0, p1, p2, p3))
          {
            worst = -1;
            break;
          }
          worst = std::min(worst, tet_min_dihedral(p0, p1, p2, p3));
          if(worst <= best)
            break;
        }
        if(worst > best)
        {
          best = worst;
          best_w = w;
        }
      }
      if(best_w == no_index)
        continue;
      m_new_cells.clear();
      for(Index k : m_star)
      {
        auto u = mesh.cells[k];
        if(std::find(u.begin(), u.end(), best_w) != u.end())
          continue;
        for(Index& x : u)
          if(x == v)
            x = best_w;
        m_new_cells.push_back(u);
      }
      ws.replace(m_star.data(), int(m_star.size()), m_new_cells.data(), int(m_new_cells.size()), m_slots);
      ws.remove_vertex(v);
      ++r.collapses;
      touch_after_flip(q, ws);
      return true;
    }
    return false;
  }

  /// A free vertex at `x`, the cells of `cavity` replaced by the cone from
  /// it over their boundary (the new cells' slots in m_slots).
  void insert_point(Sliver_workspace_3<GT>& ws, const qm::Vec3& x, const std::vector<Index>& cavity)
  {
    const Index v = ws.add_vertex(typename GT::Point_3(x[0], x[1], x[2]));
    m_move_tries.push_back(0);
    m_new_cells.clear();
    for(const auto& f : cavity_faces(ws.mesh(), cavity))
      m_new_cells.push_back({f[0], f[1], f[2], v});
    ws.replace(cavity.data(), int(cavity.size()), m_new_cells.data(), int(m_new_cells.size()), m_slots);
  }

  /// Where a point cutting out cell `c` may go: its circumcentre, its
  /// centroid and edge midpoints (a boundary edge's midpoint fails the cone
  /// test: never inserted), and off each of its boundary faces, inward, by
  /// 1.2 to 0.15 of its size (a well shaped tet on it, or a flatter one).
  void insertion_candidates(const Sliver_workspace_3<GT>& ws, Index c, std::vector<qm::Vec3>& candidates) const
  {
    using Point_3 = typename GT::Point_3;
    const auto& mesh = ws.mesh();
    const auto t = mesh.cells[c];
    std::array<qm::Vec3, 4> p;
    for(int k = 0; k < 4; ++k)
      p[k] = qm::to_vec3(mesh.points[t[k]]);
    candidates.clear();
    {
      const Point_3 cc =
          GT().construct_circumcenter_3_object()(mesh.points[t[0]], mesh.points[t[1]], mesh.points[t[2]], mesh.points[t[3]]);
      candidates.push_back(qm::to_vec3(cc));
    }
    {
      qm::Vec3 g;
      for(int k = 0; k < 3; ++k)
        g[k] = (p[0][k] + p[1][k] + p[2][k] + p[3][k]) / 4;
      candidates.push_back(g);
      for(int i = 0; i < 4; ++i)
        for(int j = i + 1; j < 4; ++j)
        {
          qm::Vec3 m;
          for(int k = 0; k < 3; ++k)
            m[k] = (p[i][k] + p[j][k]) / 2;
          candidates.push_back(m);
        }
    }
    for(int i = 0; i < 4; ++i)
    {
      if(mesh.neighbors[c][i] != no_index)
        continue;
      const qm::Vec3 &a = p[outward_facet[i][0]], &b = p[outward_facet[i][1]], &d = p[outward_facet[i][2]];
      const qm::Vec3 n = qm::cross(qm::sub(b, a), qm::sub(d, a));
      const double len = qm::norm(n);
      if(!(len > 0))
        continue;
      const double size = (qm::norm(qm::sub(b, a)) + qm::norm(qm::sub(d, b)) + qm::norm(qm::sub(a, d))) / 3;
      for(double f : {1.2, 0.8, 0.5, 0.3, 0.15})
      {
        qm::Vec3 x;
        for(int k = 0; k < 3; ++k)
          x[k] = (a[k] + b[k] + d[k]) / 3 - n[k] * (f * size / len);
        candidates.push_back(x);
      }
    }
  }

  /*!
   * A sliver that flips and moves cannot fix (its vertices fixed, on the
   * boundary mostly) is cut out by an interior Steiner point: its
   * circumcentre, or a point off one of its boundary faces, inserted
   * Bowyer-Watson style (the cavity stops at the boundary). Kept only when
   * every new cell is positive (exact) and the worst angle of the cavity rises.
   */
  bool try_insert(Sliver_workspace_3<GT>& ws, Index c, Queue& q, Sliver_elimination_report& r)
  {
    using Point_3 = typename GT::Point_3;
    std::vector<qm::Vec3> candidates;
    insertion_candidates(ws, c, candidates);
    double best = -1;
    std::vector<Index> best_cavity;
    qm::Vec3 best_point{};
    std::vector<Index> cavity;
    // Each candidate with its Bowyer-Watson cavity; failing that, with the
    // smallest cavity holding it (the mesh is no longer Delaunay near the
    // boundary, so the sphere test may swallow a vertex where the small
    // cavity does not).
    for(bool bowyer_watson : {true, false})
      for(const qm::Vec3& x : candidates)
      {
        // Good enough (nothing marked by angle) ends the search.
        if((!bowyer_watson && best >= 0) || best >= m_min_dihedral)
          break;
        const Point_3 s(x[0], x[1], x[2]);
        double worst_old = 10, worst_new = 10;
        if(!insertion_cavity(ws, c, s, bowyer_watson, best, cavity, worst_old, worst_new))
          continue;
        if(worst_new > worst_old + m_move.min_gain && worst_new > best)
        {
          best = worst_new;
          best_cavity = cavity;
          best_point = x;
        }
      }
    if(best < 0 && !place_in_kernel(ws, c, candidates, best, best_point, best_cavity))
      return false;
    insert_point(ws, best_point, best_cavity);
    ++r.steiner_points;
    touch_after_flip(q, ws);
    return true;
  }

  /// The faces of the cavity's boundary, each seen positively from inside
  /// (a point p inside makes (f[0], f[1], f[2], p) positive).
  static std::vector<std::array<Index, 3>> cavity_faces(const Mesh& mesh, const std::vector<Index>& cavity)
  {
    std::vector<Index> sorted(cavity);
    std::sort(sorted.begin(), sorted.end());
    std::vector<std::array<Index, 3>> faces;
    for(Index o : cavity)
      for(int i = 0; i < 4; ++i)
      {
        const Index n = mesh.neighbors[o][i];
        if(n != no_index && std::binary_search(sorted.begin(), sorted.end(), n))
          continue;
        const auto& u = mesh.cells[o];
        faces.push_back({u[outward_facet[i][1]], u[outward_facet[i][0]], u[outward_facet[i][2]]});
      }
    return faces;
  }

  /*!
   * When no candidate point improves as it is: the first few whose cone is
   * valid (the cavity star-shaped from them) get their position improved
   * within the cavity's kernel, as a free vertex's is (`improve_apex()` over
   * the cone, a few rounds). The cavity's faces stay, so any position that
   * keeps the cone positive is a valid insertion. True if one beats the
   * cavity's worst angle.
   */
  bool place_in_kernel(const Sliver_workspace_3<GT>& ws, Index c, const std::vector<qm::Vec3>& candidates,
                       double& best, qm::Vec3& best_point, std::vector<Index>& best_cavity)
  {
    using Point_3 = typename GT::Point_3;
    const auto& mesh = ws.mesh();
    std::vector<Index> cavity;
    int tried = 0;
    for(bool bowyer_watson : {true, false})
      for(const qm::Vec3& x : candidates)
      {
        if(tried == max_kernel_searches)
          return best >= 0;
        double worst_old = 10, worst_new = 10;
        const Point_3 s(x[0], x[1], x[2]);
        if(!insertion_cavity(ws, c, s, bowyer_watson, -1, cavity, worst_old, worst_new, false))
          continue;
        ++tried;
        m_cone.clear();
        for(const auto& f : cavity_faces(mesh, cavity))
        {
          const double q = tet_min_dihedral(mesh.points[f[0]], mesh.points[f[1]], mesh.points[f[2]], s);
          m_cone.push_back(Cone_cell{{f[0], f[1], f[2], no_index}, 3, q, Index(m_cone.size())});
        }
        sort_cone(m_cone);
        qm::Vec3 y = x;
        double fy = worst_new;
        climb_apex(ws, 4, y, fy);
        if(fy > worst_old + m_move.min_gain && fy > best)
        {
          best = fy;
          best_point = y;
          best_cavity = cavity;
        }
      }
    return best >= 0;
  }

  /// The cell holding `s`: a visibility walk from `c` (at most a few dozen
  /// steps; the mesh near `c` need not be Delaunay, so a walk may cycle).
  /// no_index if it leaves the mesh or takes longer.
  static Index walk_to(const Sliver_workspace_3<GT>& ws, Index c, const typename GT::Point_3& s)
  {
    const auto& mesh = ws.mesh();
    auto P = [&](Index v) -> const typename GT::Point_3& { return mesh.points[v]; };
    Index start = c;
    for(int step = 0; start != no_index; ++step)
    {
      if(step == 48)
        return no_index;
      int exit = -1;
      for(int i = 0; i < 4 && exit < 0; ++i)
      {
        const auto& u = mesh.cells[start];
        // s beyond facet i: the facet seen outward is positive with s.
        if(GT().orientation_3_object()(P(u[outward_facet[i][0]]), P(u[outward_facet[i][1]]),
                                       P(u[outward_facet[i][2]]), s) == CGAL::POSITIVE)
          exit = i;
      }
      if(exit < 0)
        break;
      start = mesh.neighbors[start][exit];
    }
    return start;
  }

  /*!
   * The cavity of `s`: `c`, the cell holding `s` (found near `c`) and, if
   * `bowyer_watson`, the cells whose circumsphere holds `s`, grown until star-shaped
   * from `s`, within the boundary. False if `s` is not near, the cone is not
   * positive, a vertex would be left inside, or the cone's worst angle
   * would not beat both `to_beat` and the cavity's.
   */
  bool insertion_cavity(const Sliver_workspace_3<GT>& ws, Index c, const typename GT::Point_3& s, bool bowyer_watson,
                        double to_beat, std::vector<Index>& cavity, double& worst_old, double& worst_new,
                        bool prune = true) const
  {
    const auto& mesh = ws.mesh();
    auto P = [&](Index v) -> const typename GT::Point_3& { return mesh.points[v]; };
    // s sees facet i of cell o from inside the cell beyond it (the facet, in
    // the orientation the cavity's cone gets, is positive with s).
    auto sees = [&](Index o, int i) {
      const auto& u = mesh.cells[o];
      return GT().orientation_3_object()(P(u[outward_facet[i][1]]), P(u[outward_facet[i][0]]),
                                         P(u[outward_facet[i][2]]), s) == CGAL::POSITIVE;
    };
    const Index start = walk_to(ws, c, s);
    if(start == no_index)
      return false;
    m_in_cavity.begin(mesh.cells.size());
    auto in_cavity = [&](Index k) { return k != no_index && m_in_cavity.marked(k); };
    auto add = [&](Index k) {
      m_in_cavity.first(k);
      cavity.push_back(k);
    };
    cavity.clear();
    add(start);
    if(start != c)
      add(c); // the sliver goes in any case
    if(bowyer_watson)
    {
      ws.new_visit();
      for(Index k : cavity)
        ws.first_visit(k);
      for(std::size_t k = 0; k < cavity.size(); ++k)
      {
        if(cavity.size() > 64)
          return false;
        for(Index n : mesh.neighbors[cavity[k]])
        {
          if(n == no_index || !ws.first_visit(n))
            continue;
          const auto& t = mesh.cells[n];
          // The cells are positive, so the oriented test (statically
          // filtered in EPICK, unlike the bounded one) says the same.
          if(GT().side_of_oriented_sphere_3_object()(P(t[0]), P(t[1]), P(t[2]), P(t[3]), s) == CGAL::ON_POSITIVE_SIDE)
            add(n);
        }
      }
    }
    // Cells across faces that s does not see join too (the cavity must be
    // star-shaped from s); a boundary face it does not see ends the try.
    // Each face is tested once, when its cell joins: the least star-shaped
    // cavity holding the start does not depend on the order.
    m_faces_to_test.clear();
    for(Index k : cavity)
      for(int i = 0; i < 4; ++i)
        m_faces_to_test.emplace_back(k, i);
    while(!m_faces_to_test.empty())
    {
      const auto [o, i] = m_faces_to_test.back();
      m_faces_to_test.pop_back();
      const Index n = mesh.neighbors[o][i];
      if(in_cavity(n) || sees(o, i))
        continue;
      if(n == no_index || cavity.size() >= 64)
        return false;
      add(n);
      for(int j = 0; j < 4; ++j)
        m_faces_to_test.emplace_back(n, j);
    }
    worst_old = 10;
    for(Index k : cavity)
      worst_old = std::min(worst_old, ws.min_dihedral(k));
    // Every face left on the cavity's boundary was seen when tested: the
    // cone is positive. What is left: its worst angle, and no vertex inside.
    worst_new = 10;
    ws.new_vertex_visit();
    for(Index o : cavity)
      for(int i = 0; i < 4; ++i)
      {
        if(in_cavity(mesh.neighbors[o][i]))
          continue;
        const auto& u = mesh.cells[o];
        const Index a = u[outward_facet[i][1]], b = u[outward_facet[i][0]], d = u[outward_facet[i][2]];
        ws.first_vertex_visit(a);
        ws.first_vertex_visit(b);
        ws.first_vertex_visit(d);
        worst_new = std::min(worst_new, tet_min_dihedral(P(a), P(b), P(d), s));
        if(prune && worst_new <= std::max(to_beat, worst_old + m_move.min_gain))
          return false; // cannot win: the rest is not worth computing
      }
    // A vertex of the cavity on none of its faces would be left inside.
    for(Index o : cavity)
      for(Index v : mesh.cells[o])
        if(ws.first_vertex_visit(v))
          return false;
    return true;
  }

  // One pass: the marked cells not yet tried since their neighbourhood last
  // changed, worst first; cells touched on the way are queued at once.
  std::size_t run_pass(Sliver_workspace_3<GT>& ws, Sliver_elimination_report& r, bool& cancelled)
  {
    Queue q;
    m_queued.assign(ws.capacity(), 0);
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
      if(!ws.is_alive(c) || ws.version(c) != version)
        continue;
      m_queued[c] = 0;
      if(!m_dirty[c] || !marked(ws, c))
        continue;
      if(m_options.flips && try_flip(ws, c, q, r))
      {
        ++changes;
        continue;
      }
      // Moves only raise angles, so a tet marked by the edge SD alone is
      // left to the flips.
      bool limited = false;
      if(m_options.collapses && m_options.collapses_first && ws.min_dihedral(c) < m_min_dihedral &&
         try_collapse(ws, c, q, r))
      {
        ++changes;
        continue;
      }
      if(ws.min_dihedral(c) < m_min_dihedral && try_moves(ws, c, q, r, limited))
      {
        ++changes;
        continue;
      }
      // (Tried first already, on a mesh the failed moves left as it was.)
      if(m_options.collapses && !m_options.collapses_first && !limited && ws.min_dihedral(c) < m_min_dihedral &&
         try_collapse(ws, c, q, r))
      {
        ++changes;
        continue;
      }
      if(m_options.steiner_points && !limited && ws.min_dihedral(c) < m_min_dihedral && try_insert(ws, c, q, r))
      {
        ++changes;
        continue;
      }
      if(!limited) // nothing to do until a neighbour changes
        m_dirty[c] = 0;
      if(m_use_sd)
        m_sd_dirty[c] = 0; // nor by the edge SD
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
  std::vector<Index> m_scratch_cells, m_scratch_ring, m_slots, m_star, m_touched, m_touched_vertices;
  std::vector<Cone_cell> m_cone;
  // Scratch of the push test.
  Push_scratch m_push_scratch;
  std::vector<Index> m_push_cavity;
  double m_altitude_floor = 0;
  double m_push_min_dihedral = 0;
  // Cavity membership of `insertion_cavity()` (the workspace's visit marks
  // are taken by its sphere tests); scratch, hence mutable.
  mutable Visit_marks m_in_cavity;
  mutable std::vector<std::pair<Index, int>> m_faces_to_test;
  std::vector<std::array<Index, 4>> m_new_cells;
  std::vector<std::uint32_t> m_queued; // per cell slot: version + 1 of its queue entry, 0 if none
  std::vector<char> m_dirty; // per cell slot: worth trying
  std::vector<char> m_sd_dirty; // per cell slot: changed nearby since tried with the edge SD
  bool m_use_sd = true;      // the edge-SD criterion marks too (this pass)
  // A change for a push makes no tet under min(the cells replaced, this):
  // the sliver step's goal, below Sliver_options::min_dihedral_deg (at 15°,
  // one of femur's 9 failing pushes finds no change; the count under 10° stays).
  static constexpr double push_guard_deg = 10;
  static constexpr unsigned char max_move_tries = 2;
  static constexpr int max_kernel_searches = 3;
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
 * vertex's star strictly rises and the star stays positive (exact). A tet
 * that neither improves gets an interior Steiner point if one raises the
 * worst angle around it (`Sliver_options::steiner_points`); before that, a
 * free vertex of it may be collapsed onto a neighbour if that raises the
 * worst angle of its star (`Sliver_options::collapses`). The edge-SD
 * criterion marks in the first and the last pass; the passes between work
 * on the angles. Passes repeat until no tet changes or `max_passes`.
 *
 * Guarantees: boundary facets are kept (the same triples of points, outward,
 * with their `input_facet` tags); boundary vertices and the vertices marked
 * in `protected_vertices` never move; Steiner points are appended (after the
 * existing vertices, `input_vertex` no_index), never on the boundary;
 * collapsed vertices (free ones without an `input_vertex`) are dropped and
 * the others keep their order (so the
 * indices after a dropped vertex shift down); a valid mesh stays valid and
 * has no unused vertex; the volume is unchanged.
 * Cells may be renumbered; adjacency is rebuilt at the end.
 *
 * \param mesh the mesh, changed in place.
 * \param options which tets are slivers, the passes, the vertex moves (`Sliver_options`).
 * \param protected_vertices  extra vertices never to move (one flag per
 *        vertex), or null; boundary vertices are always protected.
 * \param visitor progress and cancellation (`Default_mesher_visitor`).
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
