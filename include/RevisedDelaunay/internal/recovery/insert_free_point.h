// Insertion of a free Steiner point into the working mesh of the boundary
// recovery: a Bowyer-Watson cavity that never crosses a surface facet,
// shrunk until the point sees every face of it (the paper's visibility
// check, §3.7), then re-filled as a cone from the point.
#ifndef REVISED_DELAUNAY_INTERNAL_RECOVERY_INSERT_FREE_POINT_H
#define REVISED_DELAUNAY_INTERNAL_RECOVERY_INSERT_FREE_POINT_H

#include <RevisedDelaunay/internal/recovery/cavity_fill.h>
#include <RevisedDelaunay/internal/recovery/recovery_workspace.h>

#include <algorithm>
#include <array>
#include <vector>

namespace RevisedDelaunay {
namespace internal {

/*!
 * Inserts the free point `p`, strictly inside one of the cells `candidates`
 * or of their neighbours. Returns false, the mesh untouched, when no such
 * cell holds it strictly. With `on_faces`, `p` may also lie on a face or
 * an edge (not a surface facet) of such a cell: every cell holding it then
 * goes into the cavity (a point put on a flat face of the input often lies
 * on a face of the mesh).
 */
template <class GT>
bool insert_free_point(Recovery_workspace<GT>& ws, const typename GT::Point_3& p,
                       const std::vector<Index>& candidates, bool on_faces = false)
{
  using Point_3 = typename GT::Point_3;
  using Cell = std::array<Index, 4>;
  const auto& m = ws.mesh();
  auto holds = [&](Index c) {
    for(int i = 0; i < 4; ++i)
    {
      std::array<Point_3, 4> q;
      for(int k = 0; k < 4; ++k)
        q[k] = m.points[m.cells[c][k]];
      q[i] = p;
      if(ws.orient(q[0], q[1], q[2], q[3]) != CGAL::POSITIVE)
        return false;
    }
    return true;
  };
  Index start = no_index;
  for(Index c : candidates)
    if(m.alive[c] && holds(c))
    {
      start = c;
      break;
    }
  for(std::size_t k = 0; k < candidates.size() && start == no_index; ++k)
    if(m.alive[candidates[k]])
      for(int i = 0; i < 4 && start == no_index; ++i)
      {
        const Index nb = m.neighbors[candidates[k]][i];
        if(nb != no_index && holds(nb))
          start = nb;
      }
  // The cells holding p on their boundary, when allowed: found across the
  // faces p lies on.
  std::vector<Index> seeds;
  if(start == no_index && on_faces)
  {
    auto closure = [&](Index c, int* zeros) {
      *zeros = 0;
      for(int i = 0; i < 4; ++i)
      {
        std::array<Point_3, 4> q;
        for(int k = 0; k < 4; ++k)
          q[k] = m.points[m.cells[c][k]];
        q[i] = p;
        const CGAL::Orientation o = ws.orient(q[0], q[1], q[2], q[3]);
        if(o == CGAL::NEGATIVE)
          return false;
        *zeros += o == CGAL::ZERO;
      }
      return *zeros < 3; // on a vertex: no
    };
    int zeros = 0;
    for(std::size_t k = 0; k < candidates.size() && seeds.empty(); ++k)
      if(m.alive[candidates[k]] && closure(candidates[k], &zeros))
        seeds.push_back(candidates[k]);
    if(seeds.empty())
    {
      return false;
    }
    ws.new_visit();
    ws.mark(seeds[0]);
    for(std::size_t k = 0; k < seeds.size(); ++k)
      for(int i = 0; i < 4; ++i)
      {
        const Index c = seeds[k], nb = m.neighbors[c][i];
        std::array<Point_3, 4> q;
        for(int j = 0; j < 4; ++j)
          q[j] = m.points[m.cells[c][j]];
        q[i] = p;
        if(ws.orient(q[0], q[1], q[2], q[3]) != CGAL::ZERO)
          continue;
        if(nb == no_index || ws.is_hard_face(m.face(c, i)))
        {
          return false; // on the mesh's boundary, or on a surface facet
        }
        if(ws.mark(nb))
          seeds.push_back(nb);
      }
    start = seeds[0];
  }
  if(start == no_index)
    return false;
  if(seeds.empty())
    seeds.push_back(start);
  std::sort(seeds.begin(), seeds.end());
  auto is_seed = [&](Index c) { return std::binary_search(seeds.begin(), seeds.end(), c); };
  const auto in_sphere = GT().side_of_oriented_sphere_3_object();
  auto conflicts = [&](Index c) {
    const Cell& t = m.cells[c];
    return in_sphere(m.points[t[0]], m.points[t[1]], m.points[t[2]], m.points[t[3]], p) == CGAL::ON_POSITIVE_SIDE;
  };
  // The conflict region, never across a surface facet.
  std::vector<Index> cavity = seeds;
  ws.new_visit();
  for(Index c : seeds)
    ws.mark(c);
  for(std::size_t k = 0; k < cavity.size(); ++k)
  {
    const Index c = cavity[k];
    for(int i = 0; i < 4; ++i)
    {
      const Index nb = m.neighbors[c][i];
      if(nb == no_index || ws.marked(nb) || ws.is_hard_face(m.face(c, i)))
        continue;
      ws.mark(nb);
      if(conflicts(nb))
        cavity.push_back(nb);
    }
  }
  // Shrink until p sees every boundary face; the cell holding p stays, and
  // so does only what is still joined to it.
  Cavity_fill<GT> fill(ws);
  std::vector<Region_face> faces;
  for(;;)
  {
    fill.boundary(cavity, faces);
    std::vector<Index> bad;
    for(const Region_face& f : faces)
      if(ws.orient(m.points[f.x], m.points[f.y], m.points[f.z], p) != CGAL::NEGATIVE)
      {
        if(is_seed(f.cell))
        {
          return false; // p sits on the boundary itself: a seed cannot go
        }
        bad.push_back(f.cell);
      }
    if(bad.empty())
      break;
    std::sort(bad.begin(), bad.end());
    std::vector<Index> keep;
    for(Index c : cavity)
      if(!std::binary_search(bad.begin(), bad.end(), c))
        keep.push_back(c);
    std::sort(keep.begin(), keep.end());
    cavity = seeds;
    ws.new_visit();
    for(Index c : seeds)
      ws.mark(c);
    for(std::size_t k = 0; k < cavity.size(); ++k)
      for(int i = 0; i < 4; ++i)
      {
        const Index nb = m.neighbors[cavity[k]][i];
        if(nb != no_index && std::binary_search(keep.begin(), keep.end(), nb) && ws.mark(nb))
          cavity.push_back(nb);
      }
  }
  const Index s = ws.add_point(p);
  if(!ws.replace(cavity, Cavity_fill<GT>::cone(faces, s)))
  {
    // A fixed vertex inside the cavity: split the cell holding p alone.
    if(seeds.size() > 1)
    {
      // The cells holding p alone: p sees each of their outer faces.
      fill.boundary(seeds, faces);
      if(ws.replace(seeds, Cavity_fill<GT>::cone(faces, s)))
      {
        ++ws.counts().steiner_points;
        return true;
      }
      ws.remove_last_point();
      return false;
    }
    std::vector<Cell> fresh;
    for(int i = 0; i < 4; ++i)
    {
      Cell t = m.cells[start];
      t[i] = s;
      fresh.push_back(t);
    }
    if(!ws.replace({start}, fresh))
    {
      ws.remove_last_point();
      return false;
    }
  }
  ++ws.counts().steiner_points;
  return true;
}

} // namespace internal
} // namespace RevisedDelaunay

#endif // REVISED_DELAUNAY_INTERNAL_RECOVERY_INSERT_FREE_POINT_H
