// Where the boundary of a tet mesh fails to be a 2-manifold.
#ifndef REVISED_DELAUNAY_INTERNAL_BOUNDARY_MANIFOLD_H
#define REVISED_DELAUNAY_INTERNAL_BOUNDARY_MANIFOLD_H

#include <RevisedDelaunay/Tetrahedral_mesh_3.h>

#include <algorithm>
#include <utility>
#include <vector>

namespace RevisedDelaunay {
namespace internal {

/*!
 * Returns the vertices (sorted) around which the boundary facets of `mesh` do
 * not form a single disk: the link of a boundary vertex, made of the edges
 * opposite to it in its boundary facets, must be one closed cycle. Cells
 * meeting along an edge only or at a vertex only break this, and so does an
 * inconsistently oriented boundary. Needs `mesh.boundary` up to date.
 */
template <class GT>
std::vector<Index> non_manifold_boundary_vertices(const Tetrahedral_mesh_3<GT>& mesh)
{
  // Link edges (from, to) of each vertex, gathered in CSR form.
  const std::size_t n = mesh.points.size();
  std::vector<Index> start(n + 1, 0);
  for(const Boundary_facet& f : mesh.boundary)
    for(Index v : f.vertices)
      ++start[v + 1];
  for(std::size_t i = 0; i < n; ++i)
    start[i + 1] += start[i];
  std::vector<std::pair<Index, Index>> link(start[n]);
  std::vector<Index> fill(start.begin(), start.end() - 1);
  for(const Boundary_facet& f : mesh.boundary)
    for(int j = 0; j < 3; ++j)
      link[fill[f.vertices[j]]++] = {f.vertices[(j + 1) % 3], f.vertices[(j + 2) % 3]};

  std::vector<Index> bad;
  for(Index v = 0; v < n; ++v)
  {
    auto b = link.begin() + start[v], e = link.begin() + start[v + 1];
    if(b == e)
      continue;
    std::sort(b, e);
    // Each link vertex must start exactly one edge...
    bool ok = std::adjacent_find(b, e, [](const auto& x, const auto& y) { return x.first == y.first; }) == e;
    // ...and following the edges from the first must come back after all of them.
    std::size_t steps = 0;
    Index cur = b->first;
    while(ok)
    {
      auto it = std::lower_bound(b, e, std::make_pair(cur, Index(0)));
      if(it == e || it->first != cur)
      {
        ok = false; // an edge ends where no edge starts: an open link
        break;
      }
      cur = it->second;
      ++steps;
      if(cur == b->first)
        break;
      if(steps > std::size_t(e - b))
        ok = false;
    }
    if(!ok || steps != std::size_t(e - b))
      bad.push_back(v);
  }
  return bad;
}

} // namespace internal
} // namespace RevisedDelaunay

#endif // REVISED_DELAUNAY_INTERNAL_BOUNDARY_MANIFOLD_H
