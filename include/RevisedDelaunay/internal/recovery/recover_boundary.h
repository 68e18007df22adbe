// The boundary recovery of the revised mesher (paper §3.8, completed in the
// structure of TetGen's: Si and Gärtner 2005, Si 2015): the missing surface
// edges first, by flips, then by cavities re-filled as cones from an end of
// the edge, then with free Steiner points near the edge; then the missing
// facets, by flips, then by patch cavities, then with free Steiner points
// under them. No point is put on the surface (TetGen's -Y), except by the
// last two passes, which run only where the others fail
// (surface_steiner_points.h): they take each such point off again or report
// its facets missing. The fourth is a conforming Delaunay refinement of the
// facets from the Delaunay mesh, the route with a termination argument.
// Recovered edges and facets are never removed again, so each success is final.
#ifndef REVISED_DELAUNAY_INTERNAL_RECOVERY_RECOVER_BOUNDARY_H
#define REVISED_DELAUNAY_INTERNAL_RECOVERY_RECOVER_BOUNDARY_H

#include <RevisedDelaunay/internal/recovery/recover_edges.h>
#include <RevisedDelaunay/internal/recovery/recover_facets.h>
#include <RevisedDelaunay/internal/recovery/recovery_workspace.h>
#include <RevisedDelaunay/internal/recovery/surface_steiner_points.h>
#include <RevisedDelaunay/internal/recovery/working_mesh.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <limits>
#include <unordered_map>
#include <vector>

namespace RevisedDelaunay {
namespace internal {

/// What `recover_boundary()` found and did.
struct Boundary_recovery_report
{
  std::size_t edges_missing = 0, edges_recovered_by_flips = 0, edges_recovered_by_cavities = 0,
              edges_recovered_with_steiner = 0, edges_still_missing = 0;
  std::size_t facets_missing = 0, facets_recovered_by_flips = 0, facets_recovered_by_cavities = 0,
              facets_still_missing = 0;
  std::size_t rounds = 0;
  std::size_t split_passes = 0;        ///< passes that put points on the surface
  std::size_t surface_points = 0;      ///< points put on the surface, all taken off again ...
  std::size_t surface_points_left = 0; ///< ... but these, when a facet stays missing
  std::size_t first_pass_missing = 0;  ///< facets the first pass left (0: no second pass)
  std::size_t second_pass_missing = 0; ///< facets the second pass left (0: no third pass)
  std::size_t third_pass_missing = 0;  ///< facets the third pass left (0: none, or no third pass: then no fourth, unless surface_points skipped the third)
  int kept_pass = 1;                   ///< the pass whose mesh is returned (1 to 4)
  Recovery_counts counts;
};

/// What a recovery pass may do beyond the first pass's moves.
struct Recovery_plan
{
  bool reflex_trials = false; ///< remove reflex edges of blocking faces by undoable trials (recover_edges.h)
  Kernel_solver kernel_solver = Kernel_solver::exact; ///< the Steiner points' kernel program (kernel_point.h)
  bool surface_points = false; ///< where the rounds fail, points on the surface, then off it (surface_steiner_points.h)
  /// No rounds: the facets made conforming by Delaunay refinement from the
  /// Delaunay mesh as given (points on the surface), then every point taken
  /// off again (surface_steiner_points.h).
  bool conforming_delaunay = false;
};

/// The edges of the pieces `missing` that lie on a facet's border and are no
/// edges of the mesh, each once, sorted.
template <class GT>
std::vector<std::uint64_t> border_edges_missing(const std::vector<Triple>& pieces, const std::vector<Index>& missing,
                                                const Surface_steiner_points<GT>& surface,
                                                Recovery_workspace<GT>& ws)
{
  std::vector<std::uint64_t> cut;
  for(Index f : missing)
    for(int k = 0; k < 3; ++k)
    {
      const Index a = pieces[f][k], b = pieces[f][(k + 1) % 3];
      if(!surface.inside_facet(a, b) && !ws.has_edge(a, b))
        cut.push_back(edge_key(a, b));
    }
  std::sort(cut.begin(), cut.end());
  cut.erase(std::unique(cut.begin(), cut.end()), cut.end());
  return cut;
}

/*!
 * The fourth pass's recovery (Recovery_plan::conforming_delaunay), from a
 * Delaunay mesh: the facets' pieces refined as a conforming Delaunay
 * tetrahedralization is (Shewchuk's boundary refinement), the segments
 * first: a piece edge on a facet's border that is no edge is split on
 * itself (concentric shells next to an input vertex); once none is
 * missing, a piece that is no face gets its circumcentre, or the border
 * edges that circumcentre encroaches are split. Each point is inserted
 * without constraints, so the mesh stays Delaunay, and every piece whose
 * diametral ball is empty is a face. Then every point is taken off the
 * surface (`suppress_all()`: a collapse onto a neighbour where one is
 * valid, else a push, which for a point on its pieces' plane always works
 * when small enough); one that cannot be leaves its facets missing.
 * At most 256 points per facet missing plus 4,096: the refinement is
 * proven to end for facets whose angles are not small, and the bound stops
 * it where thin facets cascade.
 */
template <class GT>
void conforming_refinement(Recovery_workspace<GT>& ws, Edge_recovery<GT>& edges, const std::vector<Triple>& facets,
                           const Face_set& hard_faces, const Edge_set& hard_edges, std::size_t missing_facets_now,
                           Boundary_recovery_report& report)
{
  Surface_steiner_points<GT> surface(ws, edges, facets);
  surface.unhold();
  surface.collapse_first();
  const std::size_t budget = 256 * missing_facets_now + 4096;
  // Input the checks should have refused (crossing facets) never converges:
  // the refinement stops once the pieces missing have not reached a new low
  // in 256 rounds, or outnumber 16 per facet missing at the start plus 1,024.
  // A cascade of one or two pieces at a small angle of the input can take
  // a point a round for tens of rounds without a new low, and then end
  // (oblong rotated by rotate_off.py seed 4 at g = 20: 73 rounds, where a
  // limit of 32 gave up and left 9,274 points on the surface).
  const std::size_t diverged = 16 * missing_facets_now + 1024;
  std::size_t lowest = std::numeric_limits<std::size_t>::max(), since_lowest = 0;
  bool converged = false;
  std::vector<Triple> pieces;
  std::vector<Index> ids;
  while(surface.inserted() < budget)
  {
    // A facet's pieces may be any triangulation of its points: where the
    // mesh has the other diagonal of two pieces (cocircular points, common
    // on CAD faces), taking it costs no point.
    surface.flip_to_mesh();
    surface.pieces(pieces, ids);
    std::vector<Triple> keys;
    keys.reserve(pieces.size());
    for(const Triple& t : pieces)
      keys.push_back(sorted_triple(t[0], t[1], t[2]));
    const std::vector<Index> missing = missing_facets(ws.mesh(), keys);
    if(missing.empty())
    {
      converged = true;
      break;
    }
    if(missing.size() < lowest)
    {
      lowest = missing.size();
      since_lowest = 0;
    }
    if(++since_lowest > 256 || missing.size() > diverged)
      break;
    ++report.split_passes;
    std::vector<std::uint64_t> cut = border_edges_missing(pieces, missing, surface, ws);
    bool split = false;
    if(cut.empty())
    {
      for(Index f : missing)
        if(surface.inserted() < budget)
          split = surface.split_at_circumcentre(ids[f], cut) || split;
    }
    std::sort(cut.begin(), cut.end());
    cut.erase(std::unique(cut.begin(), cut.end()), cut.end());
    for(std::uint64_t e : cut)
      if(surface.inserted() < budget && surface.is_piece_edge(Index(e >> 32), Index(e & 0xFFFFFFFFu)))
        split = surface.split_on_edge(Index(e >> 32), Index(e & 0xFFFFFFFFu)) || split;
    if(!split)
      break;
  }
  surface.hold();
  report.surface_points = surface.inserted();
  // Unfinished, the pass has lost already (a piece missing is a facet
  // missing): the points stay, as Steiner points, and the driver keeps an
  // earlier pass.
  report.surface_points_left = converged ? surface.suppress_all() : surface.abandon();
  surface.release(hard_faces, hard_edges);
}

/// One recovery from the mesh as it is, by `plan`: recover_boundary() below.
template <class GT, class Point_3>
std::vector<Index> recover_boundary_pass(Working_mesh<Point_3>& m, const std::vector<Triple>& facets,
                                         const Face_set& hard_faces, std::vector<Index>& kind, Index corners,
                                         Boundary_recovery_report& report, const Recovery_plan& plan)
{
  report = Boundary_recovery_report();
  Edge_set hard_edges;
  for(const Triple& t : facets)
    for(int k = 0; k < 3; ++k)
      hard_edges.insert(edge_key(t[k], t[(k + 1) % 3]));
  Recovery_workspace<GT> ws(m, hard_faces, hard_edges, kind, corners);
  ws.set_kernel_solver(plan.kernel_solver);
  Edge_recovery<GT> edges(ws); // its reflex-edge trials off: reflex_flips() below turns them on
  Facet_recovery<GT> faces(ws);
  std::vector<char> busy;
  faces.busy_vertices = &busy;

  // The rounds over a surface `surface` (outward triples; the facets, or
  // their pieces once points were put on them): edges, facets, patches,
  // then free Steiner points by what is still missing; a round that
  // neither recovers nor adds a point ends them. Returns the indices of the
  // triples still missing. `first` counts what was missing in the report;
  // the later calls, between splits of the surface, make one round without
  // free points: the splits are what makes progress then.
  auto rounds = [&](const std::vector<Triple>& surface, bool first) {
    // One pass over the cells' faces finds the missing triples; an edge of
    // a triple that is there is there. After that only what is still
    // missing is looked at again: recovered edges and facets are never
    // removed.
    std::vector<Triple> keys;
    keys.reserve(surface.size());
    for(const Triple& t : surface)
      keys.push_back(sorted_triple(t[0], t[1], t[2]));
    std::vector<Index> open_facets = missing_facets(m, keys);
    std::vector<std::array<Index, 2>> open_edges;
    {
      std::vector<std::uint64_t> seen;
      for(Index f : open_facets)
        for(int k = 0; k < 3; ++k)
          seen.push_back(edge_key(surface[f][k], surface[f][(k + 1) % 3]));
      std::sort(seen.begin(), seen.end());
      seen.erase(std::unique(seen.begin(), seen.end()), seen.end());
      for(std::uint64_t e : seen)
        open_edges.push_back({Index(e >> 32), Index(e & 0xFFFFFFFFu)});
    }
    auto missing_edges = [&]() {
      open_edges.erase(std::remove_if(open_edges.begin(), open_edges.end(),
                                      [&](const std::array<Index, 2>& e) { return ws.has_edge(e[0], e[1]); }),
                       open_edges.end());
      return open_edges;
    };
    auto missing_facets_now = [&]() {
      open_facets.erase(std::remove_if(open_facets.begin(), open_facets.end(),
                                       [&](Index f) { return ws.has_face(surface[f][0], surface[f][1], surface[f][2]); }),
                        open_facets.end());
      return open_facets;
    };

    std::vector<Index> missing = missing_facets_now();
    if(first)
      report.facets_missing = missing.size();
    const std::size_t steiner_base = ws.counts().steiner_points;
    const std::size_t steiner_budget = 16 * missing.size() + 64;
    auto steiner_left = [&]() { return ws.counts().steiner_points - steiner_base < steiner_budget; };
    auto flip_budget = [&](Index a, Index b) {
      std::vector<Index> cells;
      edges.segment_cavity(a, b, cells);
      return 4 * cells.size() + 16;
    };

    // Surface edges and the two triples of each.
    std::unordered_map<std::uint64_t, std::array<Index, 2>> edge_facets;
    for(Index f = 0; f < surface.size(); ++f)
      for(int k = 0; k < 3; ++k)
      {
        auto it = edge_facets.emplace(edge_key(surface[f][k], surface[f][(k + 1) % 3]),
                                      std::array<Index, 2>{f, no_index});
        if(!it.second)
          it.first->second[1] = f;
      }
    auto reflex_flips = [&](Index a, Index b) {
      if(!plan.reflex_trials)
        return false;
      edges.allow_reflex_trials(true);
      const bool made = edges.by_flips(a, b, flip_budget(a, b));
      edges.allow_reflex_trials(false);
      return made;
    };
    std::unordered_map<std::uint64_t, int> attempts;
    if(first)
      report.edges_missing = missing_edges().size();
    busy.assign(m.points.size(), 0);

    for(;;)
    {
      ++report.rounds;
      for(const auto& e : missing_edges())
      {
        // The flips, then the Schönhardt point, then (second pass) the
        // flips again with the reflex-edge trials (recover_edges.h), which
        // change more: where the cheaper moves make the edge, the mesh
        // stays theirs.
        if(edges.by_flips(e[0], e[1], flip_budget(e[0], e[1])))
          ++report.edges_recovered_by_flips;
        else if(edges.by_schoenhardt_point(e[0], e[1]))
          ++report.edges_recovered_with_steiner;
        else if(reflex_flips(e[0], e[1]))
          ++report.edges_recovered_by_flips;
        else if(edges.by_cavity(e[0], e[1], &surface[edge_facets.at(edge_key(e[0], e[1]))[0]]))
          ++report.edges_recovered_by_cavities;
      }
      missing = missing_facets_now();
      for(Index f : missing)
        if(faces.by_flips(surface[f][0], surface[f][1], surface[f][2], 64))
          ++report.facets_recovered_by_flips;
      missing = missing_facets_now();
      if(!missing.empty())
      {
        busy.assign(m.points.size(), 0);
        std::vector<Triple> oriented;
        for(Index f : missing)
        {
          oriented.push_back(surface[f]);
          for(Index v : surface[f])
            busy[v] = 1;
        }
        for(const std::vector<Triple>& patch : faces.missing_patches(oriented))
          if(faces.recover_patch(patch, 4))
            report.facets_recovered_by_cavities += patch.size();
        missing = missing_facets_now();
      }
      if(missing.empty() || !first)
        break;
      // Free Steiner points: by each missing edge (outside first), then under
      // each missing triple whose edges are all there.
      bool added = false;
      for(const auto& e : missing_edges())
      {
        if(!steiner_left())
          break;
        const auto& fg = edge_facets.at(edge_key(e[0], e[1]));
        int& tries = attempts[edge_key(e[0], e[1])];
        if(fg[1] != no_index && tries < 24)
          added = edges.add_steiner_point(e[0], e[1], surface[fg[0]], surface[fg[1]], tries++) || added;
      }
      for(Index f : missing)
      {
        if(!steiner_left())
          break;
        const Triple& t = surface[f];
        if(ws.has_edge(t[0], t[1]) && ws.has_edge(t[1], t[2]) && ws.has_edge(t[2], t[0]))
          added = faces.add_inner_point(t[0], t[1], t[2]) || added;
      }
      if(!added)
        break;
    }
    if(first)
      report.edges_still_missing = missing_edges().size();
    return missing_facets_now();
  };

  std::vector<Triple> facet_keys;
  facet_keys.reserve(facets.size());
  for(const Triple& t : facets)
    facet_keys.push_back(sorted_triple(t[0], t[1], t[2]));
  std::vector<Index> missing;
  if(plan.conforming_delaunay)
  {
    missing = missing_facets(m, facet_keys);
    report.facets_missing = missing.size();
    if(!missing.empty())
      conforming_refinement(ws, edges, facets, hard_faces, hard_edges, missing.size(), report);
  }
  else
    missing = rounds(facets, true);
  if(!missing.empty() && plan.surface_points && !plan.conforming_delaunay)
  {
    // The last resort, when asked for: points on the surface, halving what
    // is still missing, then taken off it again (surface_steiner_points.h).
    // At most 64 points per facet missing now plus 1,024, 64 passes, and
    // no pass once the pieces missing outnumber 8 per facet missing now
    // plus 64 (they diverge then, and each pass costs more): all scale
    // with what is missing and stop input that does not converge (the
    // halvings are not proven to: doc/boundary_recovery.md).
    Surface_steiner_points<GT> surface(ws, edges, facets);
    const std::size_t budget = 64 * missing.size() + 1024;
    const std::size_t diverged = 8 * missing.size() + 64;
    std::vector<Triple> pieces;
    std::vector<Index> ids;
    surface.pieces(pieces, ids); // the facets, in order: `missing` indexes them
    for(int pass = 0; pass < 64; ++pass)
    {
      if(pass > 0)
      {
        surface.flip_to_mesh();
        surface.pieces(pieces, ids);
        missing = rounds(pieces, false);
        surface.flip_to_mesh();
        surface.pieces(pieces, ids);
        missing = missing_facets(m, [&]() {
          std::vector<Triple> keys;
          for(const Triple& t : pieces)
            keys.push_back(sorted_triple(t[0], t[1], t[2]));
          return keys;
        }());
      }
      if(missing.empty() || missing.size() > diverged)
        break;
      ++report.split_passes;
      bool split = false;
      std::vector<std::uint64_t> cut = border_edges_missing(pieces, missing, surface, ws);
      // The facets' edges first; edges inside a facet only when none is left.
      if(cut.empty())
        for(Index f : missing)
          for(int k = 0; k < 3; ++k)
          {
            const Index a = pieces[f][k], b = pieces[f][(k + 1) % 3];
            if(!ws.has_edge(a, b))
              cut.push_back(edge_key(a, b));
          }
      std::sort(cut.begin(), cut.end());
      cut.erase(std::unique(cut.begin(), cut.end()), cut.end());
      for(std::uint64_t e : cut)
        if(surface.inserted() < budget)
        {
          split = surface.split_edge(Index(e >> 32), Index(e & 0xFFFFFFFFu)) || split;
        }
      // Pieces whose edges are all there but which no fill makes: at their
      // centroid, in the same pass.
      for(Index f : missing)
        if(surface.inserted() < budget && ws.has_edge(pieces[f][0], pieces[f][1]) &&
           ws.has_edge(pieces[f][1], pieces[f][2]) && ws.has_edge(pieces[f][2], pieces[f][0]))
          split = surface.split_piece(ids[f]) || split;
      if(!split)
        break;
    }
    report.surface_points = surface.inserted();
    report.surface_points_left = surface.suppress_all();
    surface.release(hard_faces, hard_edges);
  }
  missing = missing_facets(m, facet_keys);
  if(report.surface_points > 0)
  {
    // The first rounds counted the facets' edges left; count them again.
    std::vector<std::uint64_t> left;
    for(Index f : missing)
      for(int k = 0; k < 3; ++k)
        if(!ws.has_edge(facets[f][k], facets[f][(k + 1) % 3]))
          left.push_back(edge_key(facets[f][k], facets[f][(k + 1) % 3]));
    std::sort(left.begin(), left.end());
    report.edges_still_missing = std::size_t(std::unique(left.begin(), left.end()) - left.begin());
  }
  report.facets_still_missing = missing.size();
  report.counts = ws.counts();
  return missing;
}

/*!
 * Makes every facet of `facets` (outward vertex triples of core vertices)
 * a face of `m`, the tetrahedralization of the bounding cube. `kind[v]` is
 * the surface vertex of core vertex v or `no_index`; the first `corners`
 * vertices are the cube's. Free Steiner points are appended to `m.points`
 * (and `kind`). Returns the indices (into `facets`) of the facets still
 * missing.
 *
 * Up to four passes from the same start, each only if the ones before
 * left a facet missing; the pass with the fewest facets missing is kept
 * (the earlier on a tie):
 *  1. the flips, the Schönhardt point, the cavities and the free Steiner
 *     points, with the exact kernel program;
 *  2. the same with the reflex-edge trials and the bounded kernel solver;
 *  3. the second's plan, then points put on the surface where its rounds
 *     fail and taken off again (TetGen's -Y does the same with its segment
 *     points); a point it cannot take off leaves its facets missing;
 *  4. no rounds: conforming_refinement() from the Delaunay mesh as given,
 *     then every point taken off.
 * Of the 8 CAD parts' 160 corpus runs the first three fail 15 (session 20),
 * all four 1 (session 24), which session 25's mends keep
 * (doc/boundary_recovery.md, "Four passes"). A mesh an earlier
 * pass recovers is bit for bit what that pass alone gives. `surface_points`
 * (the experimental option) puts points on the surface in every pass;
 * `conforming_only` runs the fourth pass alone.
 *
 * Limits: each flip search stops after a number of flips proportional to
 * the cells the edge or facet crosses, and the Steiner points are at most
 * 16 per missing facet plus 64; the fourth pass's in conforming_refinement().
 * All scale with what is missing and only stop work on input the checks
 * should have refused (a recovery that makes no progress stops at once).
 */
template <class GT, class Point_3>
std::vector<Index> recover_boundary(Working_mesh<Point_3>& m, const std::vector<Triple>& facets,
                                    const Face_set& hard_faces, std::vector<Index>& kind, Index corners,
                                    Boundary_recovery_report& report, bool surface_points = false,
                                    bool conforming_only = false)
{
  Recovery_plan plan;
  if(conforming_only)
  {
    plan.conforming_delaunay = true;
    std::vector<Index> left = recover_boundary_pass<GT>(m, facets, hard_faces, kind, corners, report, plan);
    report.kept_pass = 4;
    return left;
  }
  Working_mesh<Point_3> start = m;
  std::vector<Index> start_kind = kind;
  plan.surface_points = surface_points;
  std::vector<Index> best = recover_boundary_pass<GT>(m, facets, hard_faces, kind, corners, report, plan);
  if(best.empty())
    return best;
  const std::size_t first_missing = best.size();
  std::size_t second_missing = 0, third_missing = 0;
  int kept = 1;
  plan.reflex_trials = true;
  plan.kernel_solver = Kernel_solver::bounded;
  for(int pass = 2; pass <= 4 && !best.empty(); ++pass)
  {
    if(pass == 3)
    {
      if(surface_points)
        continue; // the second pass had them already
      plan.surface_points = true;
    }
    if(pass == 4)
      plan.conforming_delaunay = true;
    Working_mesh<Point_3> kept_mesh = std::move(m);
    std::vector<Index> kept_kind = std::move(kind);
    const Boundary_recovery_report kept_report = report;
    // The last pass takes the start itself; an earlier one, a copy.
    const bool last = pass == 4;
    if(last)
    {
      m = std::move(start);
      kind = std::move(start_kind);
    }
    else
    {
      m = start;
      kind = start_kind;
    }
    std::vector<Index> again = recover_boundary_pass<GT>(m, facets, hard_faces, kind, corners, report, plan);
    if(pass == 2)
      second_missing = again.size();
    if(pass == 3)
      third_missing = again.size();
    if(again.size() < best.size())
    {
      best = std::move(again);
      kept = pass;
    }
    else
    {
      m = std::move(kept_mesh);
      kind = std::move(kept_kind);
      report = kept_report;
    }
  }
  report.first_pass_missing = first_missing;
  report.second_pass_missing = (!surface_points && second_missing > 0) ? second_missing : 0;
  report.third_pass_missing = third_missing;
  report.kept_pass = kept;
  return best;
}

} // namespace internal
} // namespace RevisedDelaunay

#endif // REVISED_DELAUNAY_INTERNAL_RECOVERY_RECOVER_BOUNDARY_H
