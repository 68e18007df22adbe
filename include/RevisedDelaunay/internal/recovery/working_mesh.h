// The tetrahedralization of the bounding cube that the boundary recovery
// (paper §3.8) repairs, and the checks run on it: which surface facets are
// missing, whether the adjacency is sound, and the cut into inside and
// outside across the recovered surface.
#ifndef REVISED_DELAUNAY_INTERNAL_RECOVERY_WORKING_MESH_H
#define REVISED_DELAUNAY_INTERNAL_RECOVERY_WORKING_MESH_H

#include <RevisedDelaunay/Tetrahedral_mesh_3.h>

#include <algorithm>
#include <array>
#include <cstdint>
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
  // Most faces hold a vertex of no facet (an interior point, a corner):
  // a flag per vertex skips them before the hash.
  std::vector<char> on_facet(m.points.size(), 0);
  for(const Triple& t : facets)
    for(Index v : t)
      if(v < on_facet.size())
        on_facet[v] = 1;
  std::vector<char> found(facets.size(), 0);
  for(Index c = 0; c < m.cells.size(); ++c)
    if(m.alive[c])
      for(int i = 0; i < 4; ++i)
      {
        const auto& t = m.cells[c];
        if(!on_facet[t[(i + 1) & 3]] || !on_facet[t[(i + 2) & 3]] || !on_facet[t[(i + 3) & 3]])
          continue;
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
 * not surface facets form components. When every surface facet is a face
 * of a closed, embedded surface, the components are exactly the pieces the
 * surface bounds, and crossing a facet changes sides: a component touching
 * a cell flagged in `outside_seed` (the bounding cube's corners) is
 * outside, and the others get their side from it by that parity, exactly,
 * whatever the centroid test says of cells near the surface. Only where
 * the parity contradicts itself (two components on one side of a facet: a
 * facet set that is not such a surface) or does not reach (a piece
 * walled off by outer sides left empty), a component takes the side of the
 * centroid test's volume-weighted majority over at most `samples` of its
 * cells, evenly spread, a seeded one staying outside. Every component is
 * sampled, for the count of disagreements. `centroid_inside(c)` is the
 * paper's test on cell `c`, `volume(c)` its volume; `tested` counts the
 * cells tested, `disagreements` those among them whose label differs from
 * their test.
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
  std::vector<Index> stack, members;
  struct Piece
  {
    bool seeded = false;   // touches the bounding cube
    char voted_in = 0;     // the centroid test's majority
    std::size_t said_in = 0, said_out = 0;
  };
  std::vector<Piece> pieces;
  // Cells across a surface facet, found by the fill: each such facet
  // between two pieces once (from the piece filled first).
  std::vector<std::array<Index, 2>> across;
  tested = 0;
  disagreements = 0;
  samples = std::max<std::size_t>(samples, 1);
  for(Index s = 0; s < n; ++s)
  {
    if(!m.alive[s] || comp[s] != no_index)
      continue;
    const Index id = static_cast<Index>(pieces.size());
    Piece piece;
    members.clear();
    stack.assign(1, s);
    comp[s] = id;
    while(!stack.empty())
    {
      const Index c = stack.back();
      stack.pop_back();
      members.push_back(c);
      piece.seeded = piece.seeded || outside_seed[c];
      for(int i = 0; i < 4; ++i)
      {
        const Index nb = m.neighbors[c][i];
        if(nb == no_index || comp[nb] != no_index)
          continue;
        if(surface_faces.count(m.face(c, i)))
        {
          across.push_back({c, nb});
          continue;
        }
        comp[nb] = id;
        stack.push_back(nb);
      }
    }
    // Sorted, so that the samples do not depend on the order of the fill.
    std::sort(members.begin(), members.end());
    const std::size_t step = (members.size() + samples - 1) / samples;
    double vin = 0, vout = 0;
    for(std::size_t k = 0; k < members.size(); k += step)
    {
      const bool in = centroid_inside(members[k]);
      (in ? vin : vout) += volume(members[k]);
      ++(in ? piece.said_in : piece.said_out);
    }
    piece.voted_in = (!piece.seeded && vin > vout) ? 1 : 0;
    pieces.push_back(piece);
  }
  components = pieces.size();
  // The parity, from the seeded pieces (breadth first over `across`; a
  // facet with one piece on both sides says nothing).
  std::vector<std::vector<Index>> next(components);
  for(const auto& e : across)
    if(comp[e[0]] != comp[e[1]])
    {
      next[comp[e[0]]].push_back(comp[e[1]]);
      next[comp[e[1]]].push_back(comp[e[0]]);
    }
  std::vector<signed char> side(components, -1);
  std::vector<Index> queue;
  for(Index k = 0; k < components; ++k)
    if(pieces[k].seeded)
    {
      side[k] = 0;
      queue.push_back(k);
    }
  bool consistent = true;
  for(std::size_t q = 0; q < queue.size() && consistent; ++q)
    for(Index k : next[queue[q]])
    {
      const signed char want = static_cast<signed char>(1 - side[queue[q]]);
      if(side[k] < 0)
      {
        side[k] = want;
        queue.push_back(k);
      }
      else if(side[k] != want)
        consistent = false;
    }
  std::vector<char> label(components);
  for(Index k = 0; k < components; ++k)
  {
    label[k] = consistent && side[k] >= 0 ? char(side[k]) : pieces[k].voted_in;
    tested += pieces[k].said_in + pieces[k].said_out;
    disagreements += label[k] ? pieces[k].said_out : pieces[k].said_in;
  }
  std::vector<char> inside(n, 0);
  for(Index c = 0; c < n; ++c)
    if(m.alive[c])
      inside[c] = label[comp[c]];
  return inside;
}

} // namespace internal
} // namespace RevisedDelaunay

#endif // REVISED_DELAUNAY_INTERNAL_RECOVERY_WORKING_MESH_H
