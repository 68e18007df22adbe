// §3.8 of the paper, and beyond: find the surface facets missing from the
// tetrahedralization, recover them by flips, and split the tets into inside
// and outside across the recovered surface.
#ifndef REVISED_DELAUNAY_INTERNAL_BOUNDARY_RECOVERY_H
#define REVISED_DELAUNAY_INTERNAL_BOUNDARY_RECOVERY_H

#include <RevisedDelaunay/Tetrahedral_mesh_3.h>
#include <RevisedDelaunay/internal/delaunay_predicates.h>

#include <CGAL/Gmpzf.h>
#include <CGAL/Kernel/global_functions.h>
#include <CGAL/QP_functions.h>
#include <CGAL/QP_models.h>

#include <CGAL/enum.h>

#include <algorithm>
#include <cmath>
#include <array>
#include <cstdint>
#include <map>
#include <unordered_map>
#include <unordered_set>
#include <utility>
#include <vector>

namespace RevisedDelaunay {
namespace internal {

using Triple = std::array<Index, 3>;

inline Triple sorted_triple(Index a, Index b, Index c)
{
  Triple t{a, b, c};
  std::sort(t.begin(), t.end());
  return t;
}

using Triple_hash = Vertex_triple_hash; // Tetrahedral_mesh_3.h

/*!
 * A tetrahedralization under repair: cells (positively oriented) with their
 * neighbours, and dead slots left by flips. Vertex indices are the Delaunay
 * core's.
 */
template <class Point_3>
struct Working_mesh
{
  std::vector<Point_3> points;
  std::vector<std::array<Index, 4>> cells;
  std::vector<std::array<Index, 4>> neighbors;
  std::vector<char> alive;

  Triple face(Index c, int i) const
  {
    return sorted_triple(cells[c][(i + 1) & 3], cells[c][(i + 2) & 3], cells[c][(i + 3) & 3]);
  }
  int index_of(Index c, Index v) const
  {
    for(int i = 0; i < 4; ++i)
      if(cells[c][i] == v)
        return i;
    return -1;
  }
  int neighbor_index(Index c, Index nb) const
  {
    for(int i = 0; i < 4; ++i)
      if(neighbors[c][i] == nb)
        return i;
    return -1;
  }
};

/// Indices of the facets (sorted triples) that are no face of `m`.
template <class Point_3>
std::vector<Index> missing_facets(const Working_mesh<Point_3>& m, const std::vector<Triple>& facets)
{
  // The facets are far fewer than the faces: hash them, and scan the faces.
  std::unordered_map<Triple, Index, Triple_hash> index;
  index.reserve(2 * facets.size() + 16);
  for(Index f = 0; f < facets.size(); ++f)
    index.emplace(facets[f], f);
  std::vector<char> found(facets.size(), 0);
  for(Index c = 0; c < m.cells.size(); ++c)
    if(m.alive[c])
      for(int i = 0; i < 4; ++i)
      {
        auto it = index.find(m.face(c, i));
        if(it != index.end())
          found[it->second] = 1;
      }
  std::vector<Index> missing;
  for(Index f = 0; f < facets.size(); ++f)
    if(!found[index.at(facets[f])]) // a facet listed twice maps to its first listing
      missing.push_back(f);
  return missing;
}

/*!
 * Adjacency errors of a working mesh, 0 when sound: one per link that does
 * not point back, points at a dead cell or does not share the face, and one
 * per face found more than once among the faces left once the linked pairs
 * count once (a face of three cells or more, or two cells sharing a face
 * without a link).
 */
template <class Point_3>
std::size_t adjacency_errors(const Working_mesh<Point_3>& m)
{
  std::size_t errors = 0;
  // One entry per face: a pair of cells that point at each other is listed
  // once, by its lower cell. A face of three or more cells then shows as two
  // entries of one triple. Sorted by hash, cheaper than a map of the faces.
  struct Entry
  {
    std::size_t hash;
    Index cell;
    int i;
  };
  std::vector<Entry> faces;
  faces.reserve(2 * m.cells.size() + 16);
  const Triple_hash hash;
  for(Index c = 0; c < m.cells.size(); ++c)
  {
    if(!m.alive[c])
      continue;
    for(int i = 0; i < 4; ++i)
    {
      const Triple f = m.face(c, i);
      const Index nb = m.neighbors[c][i];
      if(nb != no_index)
      {
        const int j = m.neighbor_index(nb, c);
        if(!m.alive[nb] || j < 0 || m.face(nb, j) != f)
        {
          ++errors;
          continue;
        }
        if(nb < c)
          continue;
      }
      faces.push_back({hash(f), c, i});
    }
  }
  // Grouped by hash; the order within a group does not matter (it is sorted
  // by triple below), so the count is deterministic.
  std::sort(faces.begin(), faces.end(), [](const Entry& x, const Entry& y) { return x.hash < y.hash; });
  std::vector<Triple> run;
  for(std::size_t k = 0; k < faces.size();)
  {
    std::size_t l = k + 1;
    while(l < faces.size() && faces[l].hash == faces[k].hash)
      ++l;
    if(l - k > 1) // equal hashes: count the triples that repeat
    {
      run.clear();
      for(std::size_t j = k; j < l; ++j)
        run.push_back(m.face(faces[j].cell, faces[j].i));
      std::sort(run.begin(), run.end());
      // One error per triple listed more than once.
      for(auto it = run.begin(); (it = std::adjacent_find(it, run.end())) != run.end();)
      {
        ++errors;
        const Triple t = *it;
        it = std::find_if(it, run.end(), [&](const Triple& x) { return x != t; });
      }
    }
    k = l;
  }
  return errors;
}

/*!
 * Labels the cells inside or outside. Cells connected across faces that are
 * not surface facets form components; a component touching a cell flagged
 * in `outside_seed` (the bounding cube's corners) is outside, the others take
 * the side of the centroid test's volume-weighted majority over at most
 * `samples` of their cells, evenly spread (the outside pieces are sampled
 * too, for the count of disagreements). When every surface facet is a
 * face, the components are exactly the pieces the surface bounds, so the
 * boundary of the inside cells is the surface facet for facet, and a few
 * samples decide a component as well as all its cells would.
 * `centroid_inside(c)` is the paper's test on cell `c`, `volume(c)` its
 * volume; `tested` counts the cells tested, `disagreements` those among them
 * whose label differs from their test.
 */
template <class Point_3, class Centroid_test, class Volume>
std::vector<char> classify_cells(const Working_mesh<Point_3>& m,
                                 const std::unordered_set<Triple, Triple_hash>& surface_faces,
                                 const std::vector<char>& outside_seed, const Centroid_test& centroid_inside,
                                 const Volume& volume, std::size_t samples, std::size_t& components,
                                 std::size_t& tested, std::size_t& disagreements)
{
  const std::size_t n = m.cells.size();
  std::vector<Index> comp(n, no_index);
  std::vector<char> inside(n, 0);
  std::vector<Index> stack, members;
  components = 0;
  tested = 0;
  disagreements = 0;
  samples = std::max<std::size_t>(samples, 1);
  for(Index s = 0; s < n; ++s)
  {
    if(!m.alive[s] || comp[s] != no_index)
      continue;
    const Index id = static_cast<Index>(components++);
    members.clear();
    stack.assign(1, s);
    comp[s] = id;
    bool seeded_outside = false;
    while(!stack.empty())
    {
      const Index c = stack.back();
      stack.pop_back();
      members.push_back(c);
      seeded_outside = seeded_outside || outside_seed[c];
      for(int i = 0; i < 4; ++i)
      {
        const Index nb = m.neighbors[c][i];
        if(nb == no_index || comp[nb] != no_index)
          continue;
        if(surface_faces.count(m.face(c, i)))
          continue;
        comp[nb] = id;
        stack.push_back(nb);
      }
    }
    // Sorted, so that the samples do not depend on the order of the fill.
    std::sort(members.begin(), members.end());
    const std::size_t step = (members.size() + samples - 1) / samples;
    double vin = 0, vout = 0;
    std::size_t said_in = 0, said_out = 0;
    for(std::size_t k = 0; k < members.size(); k += step)
    {
      const bool in = centroid_inside(members[k]);
      (in ? vin : vout) += volume(members[k]);
      ++(in ? said_in : said_out);
    }
    // A piece reaching the bounding cube is outside whatever the test says;
    // its samples still count, so that a leak into it shows in the report.
    const char in = (!seeded_outside && vin > vout) ? 1 : 0;
    for(Index c : members)
      inside[c] = in;
    tested += said_in + said_out;
    disagreements += in ? said_out : said_in;
  }
  return inside;
}

/// What the flip and Steiner recovery did.
struct Recovery_counts
{
  std::size_t flips23 = 0, flips32 = 0, steiner_points = 0;
  std::size_t patches = 0;            ///< patches re-filled as cones
  std::size_t regions_left_empty = 0; ///< outer sides of patches left empty
  std::size_t outer_steiner_points = 0; ///< on the outer side: the cut drops them
};

/*!
 * \brief Recovery of missing surface facets by local flips, and by Steiner
 * points on the inner side of the surface when flips are blocked (in the
 * spirit of TetGen's `-Y`: nothing is ever inserted on the surface).
 *
 * Every change replaces a set of cells by new ones checked positively
 * oriented with exact predicates, and no change removes a face that is a
 * surface facet, so recovered facets stay. Work is bounded per facet.
 */
template <class GT>
class Facet_recovery
{
  using Point_3 = typename GT::Point_3;
  using Cell = std::array<Index, 4>;

public:
  Facet_recovery(Working_mesh<Point_3>& m, const std::unordered_set<Triple, Triple_hash>& surface_faces,
                 std::vector<Index>& vertex_kind)
    : m_(m), m_surface(surface_faces), m_kind(vertex_kind)
  {
    m_vcell.assign(m_.points.size(), no_index);
    for(Index c = 0; c < m_.cells.size(); ++c)
      if(m_.alive[c])
        for(Index v : m_.cells[c])
          m_vcell[v] = c;
  }

  /// Tries to make the oriented facet (a, b, c), outward normal, a face.
  bool recover(Index a, Index b, Index c, int max_steps, int max_steiner)
  {
    int steiner = 0;
    for(int step = 0; step < max_steps; ++step)
    {
      if(has_face(a, b, c))
        return true;
      bool progress = false;
      const Index e[3][2] = {{a, b}, {b, c}, {c, a}};
      for(int k = 0; k < 3 && !progress; ++k)
        if(!has_edge(e[k][0], e[k][1]))
          progress = recover_edge_step(e[k][0], e[k][1]) || recover_edge_step(e[k][1], e[k][0]);
      bool edges = has_edge(a, b) && has_edge(b, c) && has_edge(c, a);
      if(!progress && edges)
        progress = remove_crossing_edge(a, b, c, steiner < max_steiner, steiner);
      if(!progress && !edges && steiner < max_steiner)
        progress = insert_inner_point(a, b, c, steiner);
      if(!progress)
        return has_face(a, b, c);
    }
    return has_face(a, b, c);
  }

  /*!
   * Recovers a patch of missing facets (outward, joined by missing edges)
   * at once, where flips fail: the cells meeting the patch form a cavity that
   * the patch cuts in two; each side is re-filled as a cone from one of its
   * vertices or from a point of its kernel (a Steiner point off the
   * surface). The outer side, which the cut drops anyway, may be left empty
   * when it is not star-shaped. Returns false, the mesh untouched, when the
   * cavity is not of that shape.
   */
  bool recover_patch(const std::vector<Triple>& missing)
  {
    std::vector<Triple> patch = missing;
    std::vector<Index> cavity;
    if(!patch_cavity(patch, cavity))
      return false;
    // When the inner side is not star-shaped, the cavity grows into it.
    std::vector<Cell> faces, below, above;
    std::unordered_set<Triple, Triple_hash> open;
    std::vector<Cell> fresh;
    std::vector<Point_3> added;
    for(int growth = 0;; ++growth)
    {
      faces.clear();
      below.clear();
      above.clear();
      open.clear();
      std::unordered_map<Index, char> in_cavity;
      for(Index c : cavity)
        in_cavity.emplace(c, 1);
      // A surface facet with the cavity on both sides would be lost: it
      // joins the patch, to be rebuilt with it.
      absorb_inner_facets(cavity, in_cavity, patch);
      // The cavity's boundary faces, outward, and the vertices they hold.
      std::unordered_set<Index> on_boundary;
      for(Index c : cavity)
        for(int i = 0; i < 4; ++i)
        {
          const Index nb = m_.neighbors[c][i];
          if(nb != no_index && in_cavity.count(nb))
            continue;
          const Cell f{m_.cells[c][outward_facet[i][0]], m_.cells[c][outward_facet[i][1]],
                       m_.cells[c][outward_facet[i][2]], nb};
          faces.push_back(f);
          on_boundary.insert({f[0], f[1], f[2]});
        }
      // A surface vertex inside the cavity would be lost.
      for(Index c : cavity)
        for(Index v : m_.cells[c])
          if(!on_boundary.count(v) && m_kind[v] != no_index)
            return false;
      // The patch's edges present in the mesh split the cavity's boundary into
      // the faces above the patch and those below.
      // Only the patch's border separates (an edge of one patch facet).
      std::unordered_map<std::uint64_t, int> edge_uses;
      std::unordered_set<Index> patch_vertices;
      for(const Triple& t : patch)
        for(int k = 0; k < 3; ++k)
        {
          patch_vertices.insert(t[k]);
          ++edge_uses[edge_key(t[k], t[(k + 1) % 3])];
        }
      std::unordered_set<std::uint64_t> separators;
      for(const Triple& t : patch)
        for(int k = 0; k < 3; ++k)
          if(edge_uses[edge_key(t[k], t[(k + 1) % 3])] == 1 && has_edge(t[k], t[(k + 1) % 3]))
            separators.insert(edge_key(t[k], t[(k + 1) % 3]));
      std::vector<Index> comp = boundary_components(faces, separators);
      // Which side each component is on: votes of its vertices off the patch,
      // by their side of the patch facets that the cells holding them meet.
      std::unordered_map<Index, long> side_vote;
      for(Index c : cavity)
        for(const Triple& t : patch)
        {
          if(!cell_meets_patch(c, {t}))
            continue;
          for(Index v : m_.cells[c])
            if(!patch_vertices.count(v))
            {
              const CGAL::Orientation o = orient(t[0], t[1], t[2], v);
              side_vote[v] += (o == CGAL::POSITIVE) - (o == CGAL::NEGATIVE);
            }
        }
      Index ncomp = 0;
      for(Index k : comp)
        ncomp = std::max(ncomp, k + 1);
      if(ncomp != 2)
        return false;
      long vote[2] = {0, 0};
      for(std::size_t k = 0; k < faces.size(); ++k)
        for(int j = 0; j < 3; ++j)
        {
          auto it = side_vote.find(faces[k][j]);
          if(it != side_vote.end())
            vote[comp[k]] += it->second > 0 ? 1 : (it->second < 0 ? -1 : 0);
        }
      // A face holding an edge of a patch facet is on the side of that facet's
      // plane its third vertex is on (a local, and so a reliable, vote).
      for(std::size_t k = 0; k < faces.size(); ++k)
        for(const Triple& t : patch)
          for(int j = 0; j < 3; ++j)
          {
            const Index u = faces[k][j], v = faces[k][(j + 1) % 3], z = faces[k][(j + 2) % 3];
            const bool shares = (u == t[0] || u == t[1] || u == t[2]) && (v == t[0] || v == t[1] || v == t[2]);
            if(!shares || z == t[0] || z == t[1] || z == t[2])
              continue;
            const CGAL::Orientation o = orient(t[0], t[1], t[2], z);
            vote[comp[k]] += 4 * ((o == CGAL::POSITIVE) - (o == CGAL::NEGATIVE));
          }
      if(vote[0] == 0 || vote[1] == 0 || (vote[0] > 0) == (vote[1] > 0))
        return false;
      const Index upper = vote[0] > 0 ? 0 : 1;
      for(std::size_t k = 0; k < faces.size(); ++k)
        (comp[k] == upper ? above : below).push_back(Cell{faces[k][0], faces[k][1], faces[k][2], no_index});
      for(const Triple& t : patch)
      {
        below.push_back(Cell{t[0], t[1], t[2], no_index});
        above.push_back(Cell{t[0], t[2], t[1], no_index});
        open.insert(sorted_triple(t[0], t[1], t[2]));
      }
      if(fill_star_shaped(below, fresh, added))
        break;
      if(growth == 3)
        return false;
      for(std::size_t k = 0; k < faces.size(); ++k)
      {
        const Cell& f = faces[k];
        // Cells on the patch's border stay out: with all cells around a
        // border edge inside, the two sides would merge.
        if(comp[k] != upper && f[3] != no_index && !in_cavity.count(f[3]) &&
           !m_surface.count(sorted_triple(f[0], f[1], f[2])) && !holds_separator(f[3], separators))
        {
          in_cavity.emplace(f[3], 1);
          cavity.push_back(f[3]);
        }
      }
    }
    const std::size_t inner_steiner = added.size();
    bool left_empty = false;
    if(!fill_star_shaped(above, fresh, added))
    {
      // The outer side stays empty: its faces become open.
      for(const Cell& f : above)
        open.insert(sorted_triple(f[0], f[1], f[2]));
      left_empty = true;
    }
    // Steiner points got provisional indices past the end (see fill_star_shaped).
    const std::size_t first_new = m_.points.size();
    for(const Point_3& p : added)
    {
      m_.points.push_back(p);
      m_kind.push_back(no_index);
      m_vcell.push_back(no_index);
    }
    if(!replace(cavity, fresh, &open))
    {
      m_.points.resize(first_new);
      m_kind.resize(first_new);
      m_vcell.resize(first_new);
      return false;
    }
    m_counts.steiner_points += inner_steiner;
    m_counts.outer_steiner_points += added.size() - inner_steiner;
    m_counts.regions_left_empty += left_empty;
    ++m_counts.patches;
    // A vertex of the cavity's boundary may have pointed into the cavity:
    // point it at a cell outside instead.
    for(const Cell& f : faces)
      for(int j = 0; j < 3; ++j)
      {
        const Index v = f[j], s0 = m_vcell[v];
        if((s0 == no_index || !m_.alive[s0] || m_.index_of(s0, v) < 0) && f[3] != no_index)
          m_vcell[v] = f[3];
      }
    return true;
  }

  /// The missing facets (outward, core indices) grouped into patches joined
  /// by edges missing from the mesh; sorted for determinism.
  std::vector<std::vector<Triple>> missing_patches(const std::vector<Triple>& facets)
  {
    const std::vector<Index> root =
        edge_joined_roots(facets, [&](Index a, Index b) { return !has_edge(a, b); });
    std::map<Index, std::vector<Triple>> groups;
    for(Index k = 0; k < facets.size(); ++k)
      groups[root[k]].push_back(facets[k]);
    std::vector<std::vector<Triple>> out;
    for(auto& g : groups)
      out.push_back(std::move(g.second));
    return out;
  }

  const Recovery_counts& counts() const { return m_counts; }

private:
  /*!
   * Adds to `patch` the surface facets that are inner faces of the cavity,
   * those next to the patch first; each is oriented against the patch facet
   * it shares an edge with (the surface is consistently oriented).
   */
  void absorb_inner_facets(const std::vector<Index>& cavity, const std::unordered_map<Index, char>& in_cavity,
                           std::vector<Triple>& patch) const
  {
    std::unordered_set<Triple, Triple_hash> in_patch;
    std::unordered_map<std::uint64_t, std::pair<Index, Index>> directed; // edge key -> (u, v), u->v in the patch
    auto add = [&](const Triple& t) {
      patch.push_back(t);
      in_patch.insert(sorted_triple(t[0], t[1], t[2]));
      for(int k = 0; k < 3; ++k)
        directed[edge_key(t[k], t[(k + 1) % 3])] = {t[k], t[(k + 1) % 3]};
    };
    {
      std::vector<Triple> start;
      start.swap(patch);
      for(const Triple& t : start)
        add(t);
    }
    std::vector<Triple> inner;
    for(Index c : cavity)
      for(int i = 0; i < 4; ++i)
      {
        const Index nb = m_.neighbors[c][i];
        if(nb == no_index || nb < c || !in_cavity.count(nb))
          continue; // each inner face once
        const Triple f = m_.face(c, i);
        const Triple key = sorted_triple(f[0], f[1], f[2]);
        if(m_surface.count(key) && !in_patch.count(key))
          inner.push_back(key);
      }
    std::sort(inner.begin(), inner.end()); // deterministic
    for(bool grown = true; grown;)
    {
      grown = false;
      for(const Triple& f : inner)
      {
        if(in_patch.count(f))
          continue;
        for(int k = 0; k < 3 && !grown; ++k)
        {
          auto it = directed.find(edge_key(f[k], f[(k + 1) % 3]));
          if(it == directed.end())
            continue;
          const Index u = it->second.first, v = it->second.second;
          const Index w = f[0] + f[1] + f[2] - u - v;
          add(Triple{v, u, w}); // the patch runs u->v, its neighbour v->u
          grown = true;
        }
      }
    }
  }

  bool holds_separator(Index c, const std::unordered_set<std::uint64_t>& separators) const
  {
    const Cell& t = m_.cells[c];
    for(int i = 0; i < 4; ++i)
      for(int j = i + 1; j < 4; ++j)
        if(separators.count(edge_key(t[i], t[j])))
          return true;
    return false;
  }

public:

private:
  CGAL::Orientation orient(Index p, Index q, Index r, Index s) const
  {
    return CGAL::orientation(m_.points[p], m_.points[q], m_.points[r], m_.points[s]);
  }

  /// Cells around vertex v (its star), by walking across faces holding v.
  const std::vector<Index>& star(Index v)
  {
    m_star.clear();
    const Index s = m_vcell[v];
    if(s == no_index || !m_.alive[s] || m_.index_of(s, v) < 0)
      return m_star;
    m_star.push_back(s);
    for(std::size_t k = 0; k < m_star.size(); ++k)
    {
      const Index c = m_star[k];
      const int iv = m_.index_of(c, v);
      for(int i = 0; i < 4; ++i)
      {
        if(i == iv)
          continue;
        const Index nb = m_.neighbors[c][i];
        if(nb != no_index && std::find(m_star.begin(), m_star.end(), nb) == m_star.end())
          m_star.push_back(nb);
      }
    }
    return m_star;
  }

  bool has_edge(Index a, Index b)
  {
    for(Index c : star(a))
      if(m_.index_of(c, b) >= 0)
        return true;
    return false;
  }

  bool has_face(Index a, Index b, Index c)
  {
    for(Index t : star(a))
      if(m_.index_of(t, b) >= 0 && m_.index_of(t, c) >= 0)
        return true;
    return false;
  }

  /// Cells around edge (a, b).
  std::vector<Index> ring(Index a, Index b)
  {
    std::vector<Index> r;
    for(Index c : star(a))
      if(m_.index_of(c, b) >= 0)
        r.push_back(c);
    return r;
  }

  /*!
   * Replaces the cells `old` by `fresh` (checked positive here) when both
   * tile the same region: faces of `fresh` pair among themselves or with the
   * outer faces of `old`. Returns false, with the mesh untouched, otherwise,
   * or if an inner face of `old` that disappears is a surface facet.
   */
  bool replace(const std::vector<Index>& old, const std::vector<Cell>& fresh,
               const std::unordered_set<Triple, Triple_hash>* may_open = nullptr)
  {
    for(const Cell& t : fresh)
      if(orient(t[0], t[1], t[2], t[3]) != CGAL::POSITIVE)
        return false;
    std::unordered_map<Triple, std::pair<Index, int>, Triple_hash> outer;
    std::unordered_set<Triple, Triple_hash> inner_old;
    for(Index c : old)
      for(int i = 0; i < 4; ++i)
      {
        const Index nb = m_.neighbors[c][i];
        const Triple f = m_.face(c, i);
        if(nb != no_index && std::find(old.begin(), old.end(), nb) != old.end())
          inner_old.insert(f);
        else
        {
          // The neighbour's local index of this face, found by its vertices.
          int j = -1;
          if(nb != no_index)
            for(int k = 0; k < 4; ++k)
              if(m_.face(nb, k) == f)
                j = k;
          if(nb != no_index && (j < 0 || !m_.alive[nb]))
            return false;
          outer.emplace(f, std::make_pair(nb, j));
        }
      }
    std::unordered_map<Triple, std::pair<int, int>, Triple_hash> fresh_faces; // face -> (cell k, local)
    std::unordered_set<Triple, Triple_hash> inner_new;
    std::size_t used_outer = 0;
    for(int k = 0; k < int(fresh.size()); ++k)
      for(int i = 0; i < 4; ++i)
      {
        const Triple f = sorted_triple(fresh[k][(i + 1) & 3], fresh[k][(i + 2) & 3], fresh[k][(i + 3) & 3]);
        if(outer.count(f))
        {
          ++used_outer;
          continue;
        }
        auto it = fresh_faces.find(f);
        if(it == fresh_faces.end())
          fresh_faces.emplace(f, std::make_pair(k, i));
        else
        {
          inner_new.insert(f);
          fresh_faces.erase(it);
        }
      }
    // Faces in `may_open` may stay without a cell on one side: the region
    // beyond them (outside the surface) is left empty.
    for(const auto& f : fresh_faces)
      if(!may_open || !may_open->count(f.first))
        return false;
    if(used_outer != outer.size())
      for(const auto& o : outer)
      {
        bool used = false;
        for(const Cell& t : fresh)
          for(int i = 0; i < 4 && !used; ++i)
            used = sorted_triple(t[(i + 1) & 3], t[(i + 2) & 3], t[(i + 3) & 3]) == o.first;
        if(!used && (!may_open || !may_open->count(o.first)))
          return false;
      }
    for(const Triple& f : inner_old)
      if(!inner_new.count(f) && m_surface.count(f))
        return false;
    // Commit: reuse the old slots, then append.
    std::vector<Index> id(fresh.size());
    for(std::size_t k = 0; k < fresh.size(); ++k)
    {
      if(k < old.size())
        id[k] = old[k];
      else
      {
        id[k] = static_cast<Index>(m_.cells.size());
        m_.cells.push_back(Cell());
        m_.neighbors.push_back(Cell());
        m_.alive.push_back(1);
      }
    }
    for(std::size_t k = fresh.size(); k < old.size(); ++k)
      m_.alive[old[k]] = 0;
    std::unordered_map<Triple, std::pair<Index, int>, Triple_hash> open;
    // Outer faces that stay open lose their neighbour.
    for(const auto& o : outer)
      if(o.second.first != no_index)
        m_.neighbors[o.second.first][o.second.second] = no_index;
    for(std::size_t k = 0; k < fresh.size(); ++k)
    {
      const Index t = id[k];
      m_.cells[t] = fresh[k];
      m_.neighbors[t] = Cell{no_index, no_index, no_index, no_index};
      for(int i = 0; i < 4; ++i)
      {
        const Triple f = m_.face(t, i);
        auto o = outer.find(f);
        if(o != outer.end())
        {
          m_.neighbors[t][i] = o->second.first;
          if(o->second.first != no_index)
            m_.neighbors[o->second.first][o->second.second] = t;
          continue;
        }
        auto it = open.find(f);
        if(it == open.end())
          open.emplace(f, std::make_pair(t, i));
        else
        {
          m_.neighbors[t][i] = it->second.first;
          m_.neighbors[it->second.first][it->second.second] = t;
        }
      }
      for(Index v : fresh[k])
        m_vcell[v] = t;
    }
    return true;
  }

  /*!
   * 2-3 flip of face i of cell c: the two apexes get joined. The new cells
   * are oriented combinatorially, from the outward order (u, v, w) of the
   * face in c; `replace()` then checks them with exact predicates, so a
   * non-convex pair (an inverted new cell) is refused, never re-oriented.
   */
  bool flip23(Index c, int i)
  {
    const Index d = m_.neighbors[c][i];
    if(d == no_index)
      return false;
    const Index p = m_.cells[c][i];
    int j = -1;
    for(int k = 0; k < 4; ++k)
      if(m_.neighbors[d][k] == c)
        j = k;
    if(j < 0)
      return false;
    const Index q = m_.cells[d][j];
    const Index u = m_.cells[c][outward_facet[i][0]], v = m_.cells[c][outward_facet[i][1]],
                w = m_.cells[c][outward_facet[i][2]];
    if(m_surface.count(sorted_triple(u, v, w)))
      return false;
    const std::vector<Cell> fresh{Cell{u, v, p, q}, Cell{v, w, p, q}, Cell{w, u, p, q}};
    if(!replace({c, d}, fresh))
      return false;
    ++m_counts.flips23;
    return true;
  }

  /// 3-2 flip of the edge (d, e) if it has three cells around it.
  bool flip32(Index d, Index e)
  {
    const std::vector<Index> r = ring(d, e);
    if(r.size() != 3)
      return false;
    std::vector<Index> others;
    for(Index c : r)
      for(Index v : m_.cells[c])
        if(v != d && v != e && std::find(others.begin(), others.end(), v) == others.end())
          others.push_back(v);
    if(others.size() != 3)
      return false;
    // Cyclic order around d->e from the first ring cell: (d, e, x, y) is an
    // even permutation of that (positive) cell.
    Index x = no_index, y = no_index;
    for(Index v : m_.cells[r[0]])
      if(v != d && v != e)
        (x == no_index ? x : y) = v;
    const Index want[4] = {d, e, x, y};
    int pos[4];
    for(int k = 0; k < 4; ++k)
      pos[k] = m_.index_of(r[0], want[k]);
    int inversions = 0;
    for(int k = 0; k < 4; ++k)
      for(int l = k + 1; l < 4; ++l)
        inversions += pos[k] > pos[l];
    if(inversions % 2 == 1)
      std::swap(x, y);
    Index z = no_index;
    for(Index v : others)
      if(v != x && v != y)
        z = v;
    const std::vector<Cell> fresh{Cell{x, y, z, e}, Cell{y, x, z, d}};
    if(!replace(r, fresh))
      return false;
    ++m_counts.flips32;
    return true;
  }

  /// Removes edge (d, e): 3-2 flip, after 2-3 flips lowering its degree.
  bool remove_edge(Index d, Index e)
  {
    for(int guard = 0; guard < 16; ++guard)
    {
      if(flip32(d, e))
        return true;
      const std::vector<Index> r = ring(d, e);
      if(r.size() <= 3)
        return false;
      bool flipped = false;
      // A face (d, e, x) between two ring cells: flip it away (degree - 1).
      for(Index c : r)
      {
        for(int i = 0; i < 4 && !flipped; ++i)
        {
          const Index v = m_.cells[c][i];
          if(v == d || v == e)
            continue;
          // face i of c holds d, e and one more vertex
          const Index nb = m_.neighbors[c][i];
          if(nb == no_index || std::find(r.begin(), r.end(), nb) == r.end())
            continue;
          flipped = flip23(c, i);
        }
        if(flipped)
          break;
      }
      if(!flipped)
        return false;
    }
    return false;
  }

  /// One step toward edge (a, b): flips the first face segment ab crosses
  /// from a, or removes the first edge it crosses.
  bool recover_edge_step(Index a, Index b)
  {
    const std::vector<Index> s = star(a);
    for(Index c : s)
    {
      const int ia = m_.index_of(c, a);
      int zero = -1, nzero = 0;
      bool inside = true;
      for(int j = 0; j < 4 && inside; ++j)
      {
        if(j == ia)
          continue;
        Index q[4] = {m_.cells[c][0], m_.cells[c][1], m_.cells[c][2], m_.cells[c][3]};
        q[j] = b;
        const CGAL::Orientation o = orient(q[0], q[1], q[2], q[3]);
        if(o == CGAL::NEGATIVE)
          inside = false;
        else if(o == CGAL::ZERO)
        {
          zero = j;
          ++nzero;
        }
      }
      if(!inside)
        continue;
      if(nzero == 0)
        return flip23(c, ia) || flip_along(c, ia, a, b);
      if(nzero == 1)
      {
        // ab runs in the plane of face `zero`: it crosses the edge of that
        // face opposite a.
        Index u = no_index, w = no_index;
        for(int j = 0; j < 4; ++j)
          if(j != ia && j != zero)
            (u == no_index ? u : w) = m_.cells[c][j];
        return remove_edge(u, w);
      }
      return false; // through a vertex: nothing a flip can do
    }
    return false;
  }

  /*!
   * When the first face on segment ab cannot be flipped, flips another face
   * the segment crosses further on (it unblocks the first one often). The
   * walk starts across face `i` of cell `c` and stops at a degeneracy.
   */
  bool flip_along(Index c, int i, Index a, Index b)
  {
    std::vector<std::pair<Index, int>> crossed;
    Index cur = m_.neighbors[c][i], prev = c;
    for(int guard = 0; guard < 256 && cur != no_index; ++guard)
    {
      if(m_.index_of(cur, b) >= 0)
        break;
      int exit = -1;
      for(int f = 0; f < 4 && exit < 0; ++f)
      {
        if(m_.neighbors[cur][f] == prev)
          continue;
        const Index u = m_.cells[cur][(f + 1) & 3], v = m_.cells[cur][(f + 2) & 3], w = m_.cells[cur][(f + 3) & 3];
        if(crosses(a, b, u, v, w))
          exit = f;
      }
      if(exit < 0)
        break;
      crossed.emplace_back(cur, exit);
      prev = cur;
      cur = m_.neighbors[cur][exit];
    }
    for(const auto& f : crossed)
      if(flip23(f.first, f.second))
        return true;
    return false;
  }

  /// Whether segment (d, e) crosses the open triangle (a, b, c).
  bool crosses(Index d, Index e, Index a, Index b, Index c) const
  {
    if(d == a || d == b || d == c || e == a || e == b || e == c)
      return false;
    const CGAL::Orientation od = orient(a, b, c, d), oe = orient(a, b, c, e);
    if(od == CGAL::ZERO || oe == CGAL::ZERO || od == oe)
      return false;
    const CGAL::Orientation o1 = orient(d, e, a, b), o2 = orient(d, e, b, c), o3 = orient(d, e, c, a);
    return o1 != CGAL::ZERO && o1 == o2 && o2 == o3;
  }

  /*!
   * With the three edges present, an edge crossing the triangle is what keeps
   * the facet out. Remove it by flips, else split it at a point on the inner
   * side of the facet (a Steiner point inside the volume).
   */
  bool remove_crossing_edge(Index a, Index b, Index c, bool allow_steiner, int& steiner)
  {
    // Crossing edges are edges of the cells around the triangle's edges.
    std::vector<std::pair<Index, Index>> crossing;
    const Index ends[3][2] = {{a, b}, {b, c}, {c, a}};
    for(const auto& en : ends)
    for(Index t : ring(en[0], en[1]))
      for(int i = 0; i < 4; ++i)
        for(int j = i + 1; j < 4; ++j)
        {
          const Index d = m_.cells[t][i], e = m_.cells[t][j];
          if(crosses(d, e, a, b, c))
            crossing.emplace_back(std::min(d, e), std::max(d, e));
        }
    std::sort(crossing.begin(), crossing.end());
    crossing.erase(std::unique(crossing.begin(), crossing.end()), crossing.end());
    for(const auto& de : crossing)
      if(remove_edge(de.first, de.second))
        return true;
    if(!allow_steiner || crossing.empty())
      return false;
    // Split the first crossing edge on the inner side: for the outward facet
    // (a, b, c), inner points x have orientation(a, b, c, x) NEGATIVE.
    const Index d = crossing.front().first, e = crossing.front().second;
    const bool d_inner = orient(a, b, c, d) == CGAL::NEGATIVE;
    const Index in = d_inner ? d : e, out = d_inner ? e : d;
    const double sd = std::abs(signed_volume(a, b, c, in)), se = std::abs(signed_volume(a, b, c, out));
    const double t_cross = sd / (sd + se); // crossing point from `in` toward `out`
    const double t = 0.5 * t_cross;         // halfway between `in` and the surface
    const Point_3& P = m_.points[in];
    const Point_3& Q = m_.points[out];
    const Point_3 s(CGAL::to_double(P.x()) + t * (CGAL::to_double(Q.x()) - CGAL::to_double(P.x())),
                    CGAL::to_double(P.y()) + t * (CGAL::to_double(Q.y()) - CGAL::to_double(P.y())),
                    CGAL::to_double(P.z()) + t * (CGAL::to_double(Q.z()) - CGAL::to_double(P.z())));
    if(!split_edge(in, out, s))
      return false;
    ++steiner;
    ++m_counts.steiner_points;
    return true;
  }

  /*!
   * A facet with an edge that flips cannot create: a Steiner point on the
   * inner side, off the facet's centroid by a fifth of its mean edge along
   * the inward normal, splits the cell holding it (1-4); the flips then get
   * new vertices to work with. Never on the surface.
   */
  bool insert_inner_point(Index a, Index b, Index c, int& steiner)
  {
    const Point_3 &A = m_.points[a], &B = m_.points[b], &C = m_.points[c];
    double g[3], n[3], u[3], w[3];
    const double P[3][3] = {{CGAL::to_double(A.x()), CGAL::to_double(A.y()), CGAL::to_double(A.z())},
                            {CGAL::to_double(B.x()), CGAL::to_double(B.y()), CGAL::to_double(B.z())},
                            {CGAL::to_double(C.x()), CGAL::to_double(C.y()), CGAL::to_double(C.z())}};
    double len = 0;
    for(int k = 0; k < 3; ++k)
    {
      g[k] = (P[0][k] + P[1][k] + P[2][k]) / 3;
      u[k] = P[1][k] - P[0][k];
      w[k] = P[2][k] - P[0][k];
    }
    n[0] = u[1] * w[2] - u[2] * w[1];
    n[1] = u[2] * w[0] - u[0] * w[2];
    n[2] = u[0] * w[1] - u[1] * w[0];
    const double nn = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    if(!(nn > 0))
      return false;
    for(int i = 0; i < 3; ++i)
    {
      double e = 0;
      for(int k = 0; k < 3; ++k)
        e += (P[(i + 1) % 3][k] - P[i][k]) * (P[(i + 1) % 3][k] - P[i][k]);
      len += std::sqrt(e) / 3;
    }
    // (a, b, c) is outward: the inner side is against its normal.
    const Point_3 S(g[0] - 0.2 * len * n[0] / nn, g[1] - 0.2 * len * n[1] / nn, g[2] - 0.2 * len * n[2] / nn);
    if(CGAL::orientation(A, B, C, S) != CGAL::NEGATIVE)
      return false;
    // The cell holding S, among the cells around the facet's vertices.
    for(Index v : {a, b, c})
      for(Index cell : std::vector<Index>(star(v)))
      {
        bool inside = true;
        for(int i = 0; i < 4 && inside; ++i)
        {
          Point_3 q[4] = {m_.points[m_.cells[cell][0]], m_.points[m_.cells[cell][1]], m_.points[m_.cells[cell][2]],
                          m_.points[m_.cells[cell][3]]};
          q[i] = S;
          inside = CGAL::orientation(q[0], q[1], q[2], q[3]) == CGAL::POSITIVE;
        }
        if(!inside)
          continue;
        const Index s = static_cast<Index>(m_.points.size());
        m_.points.push_back(S);
        m_kind.push_back(no_index);
        m_vcell.push_back(no_index);
        std::vector<Cell> fresh;
        for(int i = 0; i < 4; ++i)
        {
          Cell t = m_.cells[cell];
          t[i] = s;
          fresh.push_back(t);
        }
        if(!replace({cell}, fresh))
        {
          m_.points.pop_back();
          m_kind.pop_back();
          m_vcell.pop_back();
          return false;
        }
        ++steiner;
        ++m_counts.steiner_points;
        return true;
      }
    return false;
  }

  static std::uint64_t edge_key(Index a, Index b)
  {
    return (std::uint64_t(std::min(a, b)) << 32) | std::max(a, b);
  }

  /// Whether closed segment xy meets the open triangle (a, b, c).
  bool segment_meets_open_triangle(Index x, Index y, Index a, Index b, Index c) const
  {
    const CGAL::Orientation ox = orient(a, b, c, x), oy = orient(a, b, c, y);
    if(ox == CGAL::ZERO && oy == CGAL::ZERO)
    {
      // In the facet's plane: an end strictly inside, or a proper crossing of an edge.
      const Point_3 &A = m_.points[a], &B = m_.points[b], &C = m_.points[c];
      for(Index e : {x, y})
      {
        const Point_3& E = m_.points[e];
        if(CGAL::coplanar_orientation(A, B, C, E) == CGAL::POSITIVE &&
           CGAL::coplanar_orientation(B, C, A, E) == CGAL::POSITIVE &&
           CGAL::coplanar_orientation(C, A, B, E) == CGAL::POSITIVE)
          return true;
      }
      const Index tri[3] = {a, b, c};
      for(int k = 0; k < 3; ++k)
        if(segments_cross(x, y, tri[k], tri[(k + 1) % 3]))
          return true;
      return false;
    }
    if(ox == CGAL::ZERO || oy == CGAL::ZERO || ox == oy)
      return false;
    const CGAL::Orientation o1 = orient(x, y, a, b), o2 = orient(x, y, b, c), o3 = orient(x, y, c, a);
    return o1 != CGAL::ZERO && o1 == o2 && o2 == o3;
  }

  /// Whether segments xy and ab cross at a point inside both.
  bool segments_cross(Index x, Index y, Index a, Index b) const
  {
    if(x == a || x == b || y == a || y == b || orient(x, y, a, b) != CGAL::ZERO)
      return false;
    const Point_3 &X = m_.points[x], &Y = m_.points[y], &A = m_.points[a], &B = m_.points[b];
    if(CGAL::collinear(X, Y, A) || CGAL::collinear(X, Y, B) || CGAL::collinear(A, B, X) ||
       CGAL::collinear(A, B, Y))
      return false;
    return CGAL::coplanar_orientation(X, Y, A, B) == CGAL::NEGATIVE &&
           CGAL::coplanar_orientation(A, B, X, Y) == CGAL::NEGATIVE;
  }

  /// Whether (closed) cell c meets the patch's relative interior: one of its
  /// edges meets an open facet, or crosses a missing edge of the patch.
  bool cell_meets_patch(Index c, const std::vector<Triple>& patch)
  {
    const Cell& t = m_.cells[c];
    // A missing edge through a face of the cell (the patch may touch the
    // cell's edges only at its own vertices then).
    for(const Triple& f : patch)
      for(int k = 0; k < 3; ++k)
      {
        const Index a = f[k], b = f[(k + 1) % 3];
        if(!m_missing_edges.count(edge_key(a, b)))
          continue;
        for(int i = 0; i < 4; ++i)
          if(segment_meets_open_triangle(a, b, t[(i + 1) & 3], t[(i + 2) & 3], t[(i + 3) & 3]))
            return true;
      }
    for(int i = 0; i < 4; ++i)
      for(int j = i + 1; j < 4; ++j)
        for(const Triple& f : patch)
        {
          if(segment_meets_open_triangle(t[i], t[j], f[0], f[1], f[2]))
            return true;
          for(int k = 0; k < 3; ++k)
            if(segments_cross(t[i], t[j], f[k], f[(k + 1) % 3]))
              return true;
        }
    return false;
  }

  /// The cells meeting the patch, grown from the stars of its vertices.
  bool patch_cavity(const std::vector<Triple>& patch, std::vector<Index>& cavity)
  {
    std::unordered_set<Index> seen;
    std::vector<Index> todo;
    m_missing_edges.clear();
    for(const Triple& t : patch)
      for(int k = 0; k < 3; ++k)
        if(!has_edge(t[k], t[(k + 1) % 3]))
          m_missing_edges.insert(edge_key(t[k], t[(k + 1) % 3]));
    for(const Triple& t : patch)
      for(Index v : t)
        for(Index c : star(v))
          if(seen.insert(c).second)
            todo.push_back(c);
    std::sort(todo.begin(), todo.end()); // deterministic order
    cavity.clear();
    for(std::size_t k = 0; k < todo.size(); ++k)
    {
      const Index c = todo[k];
      if(!cell_meets_patch(c, patch))
        continue;
      cavity.push_back(c);
      if(cavity.size() > 4096)
        return false;
      for(int i = 0; i < 4; ++i)
      {
        const Index nb = m_.neighbors[c][i];
        if(nb != no_index && seen.insert(nb).second)
          todo.push_back(nb);
      }
    }
    return !cavity.empty();
  }

  /// Union-find of triangles (the first three entries of each) joined across
  /// the edges (a, b) that `joins` accepts: the root of each one's component.
  template <class Triangle, class Joins>
  static std::vector<Index> edge_joined_roots(const std::vector<Triangle>& triangles, const Joins& joins)
  {
    std::vector<Index> parent(triangles.size());
    for(Index k = 0; k < triangles.size(); ++k)
      parent[k] = k;
    auto find = [&](Index k) {
      while(parent[k] != k)
        k = parent[k] = parent[parent[k]];
      return k;
    };
    std::unordered_map<std::uint64_t, Index> first;
    for(Index k = 0; k < triangles.size(); ++k)
      for(int j = 0; j < 3; ++j)
      {
        const Index a = triangles[k][j], b = triangles[k][(j + 1) % 3];
        if(!joins(a, b))
          continue;
        auto it = first.emplace(edge_key(a, b), k);
        if(!it.second)
          parent[find(k)] = find(it.first->second);
      }
    for(Index k = 0; k < triangles.size(); ++k)
      parent[k] = find(k);
    return parent;
  }

  /// Components of the cavity's boundary faces, joined across edges that are
  /// not separators.
  static std::vector<Index> boundary_components(const std::vector<Cell>& faces,
                                                const std::unordered_set<std::uint64_t>& separators)
  {
    const std::vector<Index> root =
        edge_joined_roots(faces, [&](Index a, Index b) { return !separators.count(edge_key(a, b)); });
    std::vector<Index> comp(faces.size());
    std::unordered_map<Index, Index> id;
    for(Index k = 0; k < faces.size(); ++k)
      comp[k] = id.emplace(root[k], Index(id.size())).first->second;
    return comp;
  }

  /*!
   * Fills the region bounded by the outward faces `region` with a cone from
   * a point that sees every face it is not on: a vertex of the region if one
   * does, else a point of the region's kernel (its index is past the current
   * points; the point goes in `added`). Cells are appended to `fresh`.
   */
  bool fill_star_shaped(const std::vector<Cell>& region, std::vector<Cell>& fresh, std::vector<Point_3>& added)
  {
    std::vector<Index> vertices;
    for(const Cell& f : region)
      vertices.insert(vertices.end(), {f[0], f[1], f[2]});
    std::sort(vertices.begin(), vertices.end());
    vertices.erase(std::unique(vertices.begin(), vertices.end()), vertices.end());
    auto sees_all = [&](const Point_3& p, Index self) {
      for(const Cell& f : region)
      {
        if(f[0] == self || f[1] == self || f[2] == self)
          continue;
        if(CGAL::orientation(m_.points[f[0]], m_.points[f[1]], m_.points[f[2]], p) != CGAL::NEGATIVE)
          return false;
      }
      return true;
    };
    auto cone = [&](Index apex) {
      for(const Cell& f : region)
        if(f[0] != apex && f[1] != apex && f[2] != apex)
          fresh.push_back(Cell{f[1], f[0], f[2], apex});
    };
    for(Index v : vertices)
      if(sees_all(m_.points[v], v))
      {
        cone(v);
        return true;
      }
    Point_3 p;
    if(!kernel_point(region, p) || !sees_all(p, no_index))
      return false;
    cone(static_cast<Index>(m_.points.size() + added.size()));
    added.push_back(p);
    return true;
  }

  /*!
   * A point deep in the kernel of the region (the centre of the largest ball
   * inside all the faces' inner half-spaces), by CGAL's exact LP solver.
   */
  bool kernel_point(const std::vector<Cell>& region, Point_3& p) const
  {
    // Variables x, y, z, r: maximize r subject to n_f . x + r <= n_f . u_f,
    // n_f the unit outward normal of face f; r <= 1 keeps it bounded.
    CGAL::Quadratic_program<double> lp(CGAL::SMALLER, false, 0, false, 0);
    int row = 0;
    double lo[3] = {1e300, 1e300, 1e300}, hi[3] = {-1e300, -1e300, -1e300};
    for(const Cell& f : region)
    {
      double P[3][3];
      for(int j = 0; j < 3; ++j)
      {
        const Point_3& q = m_.points[f[j]];
        P[j][0] = CGAL::to_double(q.x());
        P[j][1] = CGAL::to_double(q.y());
        P[j][2] = CGAL::to_double(q.z());
        for(int k = 0; k < 3; ++k)
        {
          lo[k] = std::min(lo[k], P[j][k]);
          hi[k] = std::max(hi[k], P[j][k]);
        }
      }
      const double u[3] = {P[1][0] - P[0][0], P[1][1] - P[0][1], P[1][2] - P[0][2]};
      const double w[3] = {P[2][0] - P[0][0], P[2][1] - P[0][1], P[2][2] - P[0][2]};
      const double n[3] = {u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2], u[0] * w[1] - u[1] * w[0]};
      const double len = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
      if(!(len > 0))
        continue;
      for(int k = 0; k < 3; ++k)
        lp.set_a(k, row, n[k] / len);
      lp.set_a(3, row, 1.0);
      lp.set_b(row, (n[0] * P[0][0] + n[1] * P[0][1] + n[2] * P[0][2]) / len);
      ++row;
    }
    const double scale = std::max({hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]});
    for(int k = 0; k < 3; ++k)
    {
      lp.set_l(k, true, lo[k]);
      lp.set_u(k, true, hi[k]);
    }
    lp.set_u(3, true, scale);
    lp.set_c(3, -1.0);
    const CGAL::Quadratic_program_solution<CGAL::Gmpzf> s = CGAL::solve_linear_program(lp, CGAL::Gmpzf());
    if(!s.is_optimal())
      return false;
    double x[4];
    int k = 0;
    for(auto it = s.variable_values_begin(); it != s.variable_values_end() && k < 4; ++it, ++k)
      x[k] = CGAL::to_double(*it);
    if(k < 4 || !(x[3] > 1e-9 * scale))
      return false;
    p = Point_3(x[0], x[1], x[2]);
    return true;
  }

  double signed_volume(Index p, Index q, Index r, Index s) const
  {
    return internal::orientation_det(m_.points[p], m_.points[q], m_.points[r], m_.points[s]);
  }

  /// Splits edge (d, e) at s: every cell around it becomes two.
  bool split_edge(Index d, Index e, const Point_3& s)
  {
    const std::vector<Index> r = ring(d, e);
    if(r.empty())
      return false;
    const Index v = static_cast<Index>(m_.points.size());
    m_.points.push_back(s);
    m_kind.push_back(no_index);
    m_vcell.push_back(no_index);
    std::vector<Cell> fresh;
    for(Index c : r)
    {
      Cell t1 = m_.cells[c], t2 = m_.cells[c];
      for(int i = 0; i < 4; ++i)
      {
        if(t1[i] == e)
          t1[i] = v;
        if(t2[i] == d)
          t2[i] = v;
      }
      fresh.push_back(t1);
      fresh.push_back(t2);
    }
    if(!replace(r, fresh))
    {
      m_.points.pop_back();
      m_kind.pop_back();
      m_vcell.pop_back();
      return false;
    }
    return true;
  }

  Working_mesh<Point_3>& m_;
  const std::unordered_set<Triple, Triple_hash>& m_surface;
  std::vector<Index>& m_kind;
  std::vector<Index> m_vcell;
  std::vector<Index> m_star;
  std::unordered_set<std::uint64_t> m_missing_edges; // of the patch being recovered
  Recovery_counts m_counts;
};

} // namespace internal
} // namespace RevisedDelaunay

#endif // REVISED_DELAUNAY_INTERNAL_BOUNDARY_RECOVERY_H
