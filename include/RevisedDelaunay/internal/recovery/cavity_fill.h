// Re-filling a cavity of the working mesh: the cells of a region are
// replaced by a cone from a point that sees every boundary face of the
// region, a vertex of it or a free point of its kernel (a Steiner point,
// kernel_point.h). A cone from a point that sees every face is a valid
// tetrahedralization of a star-shaped region.
#ifndef REVISED_DELAUNAY_INTERNAL_RECOVERY_CAVITY_FILL_H
#define REVISED_DELAUNAY_INTERNAL_RECOVERY_CAVITY_FILL_H

#include <RevisedDelaunay/delaunay_3.h>
#include <RevisedDelaunay/internal/recovery/kernel_point.h>
#include <RevisedDelaunay/internal/recovery/recovery_workspace.h>


#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

namespace RevisedDelaunay {
namespace internal {

/// A boundary face of a region, outward (x, y, z), the cell beyond it and
/// the region's cell it bounds.
struct Region_face
{
  Index x, y, z;
  Index across;
  Index cell = no_index;
};

template <class GT>
class Cavity_fill
{
  using Point_3 = typename GT::Point_3;
  using Cell = std::array<Index, 4>;

public:
  explicit Cavity_fill(Recovery_workspace<GT>& ws) : m_ws(ws) {}

  /// The cells joining `apex` to the boundary faces it is not on.
  static std::vector<Cell> cone(const std::vector<Region_face>& faces, Index apex)
  {
    std::vector<Cell> out;
    for(const Region_face& f : faces)
      if(f.x != apex && f.y != apex && f.z != apex)
        out.push_back(Cell{f.x, f.z, f.y, apex});
    return out;
  }

  /// The boundary faces of the region (its cells marked by the last visit).
  void boundary(const std::vector<Index>& region, std::vector<Region_face>& out)
  {
    const auto& m = m_ws.mesh();
    m_ws.new_visit();
    for(Index c : region)
      m_ws.mark(c);
    out.clear();
    for(Index c : region)
      for(int i = 0; i < 4; ++i)
      {
        const Index nb = m.neighbors[c][i];
        if(nb != no_index && m_ws.marked(nb))
          continue;
        out.push_back(Region_face{m.cells[c][outward_facet[i][0]], m.cells[c][outward_facet[i][1]],
                                  m.cells[c][outward_facet[i][2]], nb, c});
      }
  }

  /*!
   * Replaces `region` by the cone from its vertex `apex`; while the apex
   * misses some boundary face, the region takes the cell beyond it, unless
   * that face is a surface facet or the cell would put one inside the
   * region. False, the mesh untouched, when the growth is stuck.
   */
  bool cone_with_growth(std::vector<Index> region, Index apex)
  {
    std::vector<Region_face> faces;
    std::vector<Index> grow;
    for(;;)
    {
      boundary(region, faces);
      grow.clear();
      bool stuck = false;
      for(const Region_face& f : faces)
      {
        if(f.x == apex || f.y == apex || f.z == apex)
          continue;
        if(m_ws.orient(f.x, f.y, f.z, apex) == CGAL::NEGATIVE)
          continue;
        if(f.across == no_index || m_ws.is_hard_face(sorted_triple(f.x, f.y, f.z)))
        {
          stuck = true;
          break;
        }
        grow.push_back(f.across);
      }
      if(stuck)
        return false;
      if(grow.empty())
        break;
      if(!grow_region(region, grow))
        return false;
    }
    const std::vector<Cell> fresh = cone(faces, apex);
    if(!m_ws.replace(region, fresh))
    {
      return false;
    }
    ++m_ws.counts().cavities;
    m_ws.counts().cavity_cells += region.size();
    return true;
  }

  /*!
   * TetGen's cavity re-tetrahedralization: the Delaunay tetrahedralization
   * of the vertices of the outward faces `faces` (a closed region's
   * boundary), kept where it is inside the region, goes to `fresh` if every
   * one of `faces` (and of `required`, sorted triples inside the region) is
   * one of its faces. Otherwise the faces it misses go to `missing` (by
   * their position in `faces`) and the result is false.
   */
  bool delaunay_fill(const std::vector<Region_face>& faces, std::vector<Cell>& fresh,
                     std::vector<std::size_t>& missing, const std::vector<Triple>& required = {})
  {
    const auto& m = m_ws.mesh();
    fresh.clear();
    missing.clear();
    std::vector<Index> verts;
    for(const Region_face& f : faces)
      verts.insert(verts.end(), {f.x, f.y, f.z});
    std::sort(verts.begin(), verts.end());
    verts.erase(std::unique(verts.begin(), verts.end()), verts.end());
    std::vector<Point_3> pts;
    for(Index v : verts)
      pts.push_back(m.points[v]);
    Delaunay_3<GT> dt(pts);
    dt.set_reinsert_lost(false);
    const Insert_report ir = dt.insert(pts);
    if(ir.inserted != pts.size())
      return false;
    std::vector<Cell> cells;
    for(Index c = 0; c < dt.cell_capacity(); ++c)
    {
      if(!dt.is_cell(c))
        continue;
      Cell t;
      bool corner = false;
      for(int i = 0; i < 4 && !corner; ++i)
      {
        const Index v = dt.vertex(c, i);
        corner = dt.is_corner(v);
        if(!corner)
          t[i] = verts[dt.input_index(v)];
      }
      if(!corner)
        cells.push_back(t);
    }
    // Faces of the local cells: face -> the (cell, local face) on each side.
    std::unordered_map<Triple, std::array<std::pair<Index, int>, 2>, Triple_hash> local;
    local.reserve(4 * cells.size());
    for(Index k = 0; k < cells.size(); ++k)
      for(int i = 0; i < 4; ++i)
      {
        const Triple f = sorted_triple(cells[k][(i + 1) & 3], cells[k][(i + 2) & 3], cells[k][(i + 3) & 3]);
        auto it = local.find(f);
        if(it == local.end())
          local.emplace(f, std::array<std::pair<Index, int>, 2>{{{k, i}, {no_index, -1}}});
        else
          it->second[1] = {k, i};
      }
    for(std::size_t k = 0; k < faces.size(); ++k)
      if(!local.count(sorted_triple(faces[k].x, faces[k].y, faces[k].z)))
        missing.push_back(k);
    bool all_required = true;
    for(const Triple& r : required)
      all_required = all_required && local.count(r);
    if(!missing.empty() || !all_required)
      return false;
    // Inside: flood from the inner side of each boundary face, never across one.
    Face_set wall;
    for(const Region_face& f : faces)
      wall.insert(sorted_triple(f.x, f.y, f.z));
    std::vector<char> inside(cells.size(), 0);
    std::vector<Index> stack;
    for(const Region_face& f : faces)
      for(const auto& side : local.at(sorted_triple(f.x, f.y, f.z)))
        if(side.first != no_index && !inside[side.first] &&
           m_ws.orient(f.x, f.y, f.z, cells[side.first][side.second]) == CGAL::NEGATIVE)
        {
          inside[side.first] = 1;
          stack.push_back(side.first);
        }
    while(!stack.empty())
    {
      const Index k = stack.back();
      stack.pop_back();
      for(int i = 0; i < 4; ++i)
      {
        const Triple f = sorted_triple(cells[k][(i + 1) & 3], cells[k][(i + 2) & 3], cells[k][(i + 3) & 3]);
        if(wall.count(f))
          continue;
        for(const auto& side : local.at(f))
          if(side.first != no_index && !inside[side.first])
          {
            inside[side.first] = 1;
            stack.push_back(side.first);
          }
      }
    }
    for(Index k = 0; k < cells.size(); ++k)
      if(inside[k])
        fresh.push_back(cells[k]);
    return true;
  }

  /*!
   * `delaunay_fill()` of a region of cells, the region taking the cell
   * beyond each boundary face the local tetrahedralization misses (never
   * across a surface facet), until it holds them all; then it replaces the
   * region if it has the edge `want` (if given). Free vertices inside the
   * region are dropped.
   */
  bool local_delaunay(std::vector<Index> region, const std::array<Index, 2>* want)
  {
    std::vector<Region_face> faces;
    std::vector<Cell> fresh;
    std::vector<std::size_t> missing;
    for(;;)
    {
      boundary(region, faces);
      if(delaunay_fill(faces, fresh, missing))
        break;
      if(missing.empty())
        return false;
      std::vector<Index> grow;
      for(std::size_t k : missing)
      {
        const Region_face& f = faces[k];
        if(f.across == no_index || m_ws.is_hard_face(sorted_triple(f.x, f.y, f.z)))
        {
          return false;
        }
        grow.push_back(f.across);
      }
      if(!grow_region(region, grow))
        return false;
    }
    if(want)
    {
      bool has = false;
      for(const Cell& t : fresh)
        has = has || ((t[0] == (*want)[0] || t[1] == (*want)[0] || t[2] == (*want)[0] || t[3] == (*want)[0]) &&
                      (t[0] == (*want)[1] || t[1] == (*want)[1] || t[2] == (*want)[1] || t[3] == (*want)[1]));
      if(!has)
      {
        return false;
      }
    }
    if(!m_ws.replace(region, fresh))
      return false;
    ++m_ws.counts().cavities;
    m_ws.counts().cavity_cells += region.size();
    return true;
  }

  /// Replaces `region` by `extra` and the cone from `apex` over the outward
  /// `faces` (the region's boundary, less what `extra` covers).
  bool replace_by_cone(const std::vector<Index>& region, const std::vector<Region_face>& faces, Index apex,
                       const std::vector<Cell>& extra = {})
  {
    std::vector<Cell> fresh = cone(faces, apex);
    fresh.insert(fresh.end(), extra.begin(), extra.end());
    if(!m_ws.replace(region, fresh))
      return false;
    ++m_ws.counts().cavities;
    m_ws.counts().cavity_cells += region.size();
    return true;
  }

  /// Replaces `region` by the cone from a new free point of its kernel.
  bool cone_from_kernel_point(const std::vector<Index>& region)
  {
    std::vector<Region_face> faces;
    boundary(region, faces);
    return cone_from_kernel_point(region, faces);
  }

  /// The same over the outward `faces`, with the cells `extra` kept.
  bool cone_from_kernel_point(const std::vector<Index>& region, const std::vector<Region_face>& faces,
                              const std::vector<Cell>& extra = {})
  {
    std::vector<std::array<Index, 3>> tri;
    for(const Region_face& f : faces)
      tri.push_back({f.x, f.y, f.z});
    Point_3 p;
    if(!kernel_point(m_ws.mesh().points, tri, p, m_ws.kernel_solver()))
      return false;
    const Index s = m_ws.add_point(p);
    if(!replace_by_cone(region, faces, s, extra))
    {
      m_ws.remove_last_point();
      return false;
    }
    ++m_ws.counts().steiner_points;
    return true;
  }

private:
  /*!
   * Adds the cells `grow` (deduplicated) to `region`, unless one of them
   * shares a surface facet with a cell of the region: that facet would be
   * inside it and lost. False, the region unchanged, then.
   */
  bool grow_region(std::vector<Index>& region, std::vector<Index>& grow)
  {
    const auto& m = m_ws.mesh();
    std::sort(grow.begin(), grow.end());
    grow.erase(std::unique(grow.begin(), grow.end()), grow.end());
    m_ws.new_visit();
    for(Index c : region)
      m_ws.mark(c);
    for(Index g : grow)
      for(int i = 0; i < 4; ++i)
      {
        const Index nb = m.neighbors[g][i];
        if(nb != no_index && m_ws.marked(nb) && m_ws.is_hard_face(m.face(g, i)))
          return false;
      }
    region.insert(region.end(), grow.begin(), grow.end());
    return true;
  }

  Recovery_workspace<GT>& m_ws;
};

} // namespace internal
} // namespace RevisedDelaunay

#endif // REVISED_DELAUNAY_INTERNAL_RECOVERY_CAVITY_FILL_H
