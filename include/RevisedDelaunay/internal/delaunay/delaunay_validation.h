// Checks of a Delaunay_3 with exact predicates: orientation of every tet,
// conforming adjacency, hull, overlap by volumes, and the empty-sphere
// property on every interior face (or on a seeded random sample of them).
#ifndef REVISED_DELAUNAY_INTERNAL_DELAUNAY_DELAUNAY_VALIDATION_H
#define REVISED_DELAUNAY_INTERNAL_DELAUNAY_DELAUNAY_VALIDATION_H

#include <RevisedDelaunay/Tetrahedral_mesh_3.h>
#include <RevisedDelaunay/internal/delaunay/delaunay_predicates.h>
#include <RevisedDelaunay/internal/delaunay/disarrangement.h>

#include <CGAL/Bbox_3.h>
#include <CGAL/enum.h>
#include <CGAL/number_utils.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

namespace RevisedDelaunay {
namespace internal {

struct Delaunay_validation
{
  std::size_t cells = 0;
  std::size_t inverted = 0;       ///< exact orientation NEGATIVE
  std::size_t flat = 0;           ///< exact orientation ZERO
  std::size_t non_conforming = 0; ///< faces whose neighbour does not point back with the same vertices
  std::size_t hull_facets = 0;
  std::size_t bad_hull_facets = 0; ///< hull facets with a non-corner vertex
  std::size_t faces_checked = 0;   ///< interior faces tested for the empty sphere
  std::size_t non_delaunay = 0;    ///< of which the opposite vertex is strictly inside
  std::size_t unreferenced_vertices = 0; ///< lost vertices included
  double volume_abs_sum = 0;  ///< sum of |volume| of the cells
  double cube_volume = 0;

  /// Relative excess of the covered volume: > 0 means overlapping tets.
  double overlap() const { return cube_volume > 0 ? volume_abs_sum / cube_volume - 1.0 : 0.0; }
  /// Positively oriented, conforming, closed on the cube (then it tiles it).
  bool is_valid_triangulation() const
  {
    return inverted == 0 && flat == 0 && non_conforming == 0 && bad_hull_facets == 0 && hull_facets == 12;
  }
  bool is_delaunay() const { return is_valid_triangulation() && non_delaunay == 0; }
};

/*!
 * Validates `dt` (a `Delaunay_3`). If `max_faces` is not 0 and there are more
 * interior faces, about `max_faces` of them are picked at random (seeded) for
 * the empty-sphere test. Predicates are those of the point's kernel, exact
 * for EPICK.
 */
template <class DT>
Delaunay_validation validate_delaunay(const DT& dt, std::size_t max_faces = 0, std::uint64_t seed = 1)
{
  using Point_3 = typename DT::Point_3;
  Delaunay_validation r;
  const CGAL::Bbox_3 cube = dt.cube();
  r.cube_volume = (cube.xmax() - cube.xmin()) * (cube.ymax() - cube.ymin()) * (cube.zmax() - cube.zmin());
  std::vector<char> used(dt.number_of_vertices(), 0);
  const double interior_faces = 2.0 * static_cast<double>(dt.number_of_cells());
  const double keep = (max_faces == 0 || interior_faces <= static_cast<double>(max_faces))
                          ? 1.0
                          : static_cast<double>(max_faces) / interior_faces;
  Portable_random rng(seed);
  // Exact checks, through the core's traits.
  const auto orientation = dt.geom_traits().orientation_3_object();
  const auto side_of_oriented_sphere = dt.geom_traits().side_of_oriented_sphere_3_object();
  auto facet = [&](Index c, int i) {
    std::array<Index, 3> k{dt.vertex(c, (i + 1) & 3), dt.vertex(c, (i + 2) & 3), dt.vertex(c, (i + 3) & 3)};
    std::sort(k.begin(), k.end());
    return k;
  };
  for(Index c = 0; c < dt.cell_capacity(); ++c)
  {
    if(!dt.is_cell(c))
      continue;
    ++r.cells;
    const Point_3& p0 = dt.point(dt.vertex(c, 0));
    const Point_3& p1 = dt.point(dt.vertex(c, 1));
    const Point_3& p2 = dt.point(dt.vertex(c, 2));
    const Point_3& p3 = dt.point(dt.vertex(c, 3));
    for(int i = 0; i < 4; ++i)
      used[dt.vertex(c, i)] = 1;
    const CGAL::Orientation o = orientation(p0, p1, p2, p3);
    if(o == CGAL::NEGATIVE)
      ++r.inverted;
    else if(o == CGAL::ZERO)
      ++r.flat;
    r.volume_abs_sum += std::fabs(orientation_det(p0, p1, p2, p3)) / 6.0;
    for(int i = 0; i < 4; ++i)
    {
      const Index nb = dt.neighbor(c, i);
      if(nb == no_index)
      {
        ++r.hull_facets;
        const auto k = facet(c, i);
        if(!dt.is_corner(k[0]) || !dt.is_corner(k[1]) || !dt.is_corner(k[2]))
          ++r.bad_hull_facets;
        continue;
      }
      int back = -1;
      if(dt.is_cell(nb))
        for(int j = 0; j < 4; ++j)
          if(dt.neighbor(nb, j) == c)
            back = j;
      if(back < 0 || facet(nb, back) != facet(c, i))
      {
        ++r.non_conforming;
        continue;
      }
      if(nb < c || o != CGAL::POSITIVE) // each face once, from a valid tet
        continue;
      if(keep < 1.0 && rng.uniform01() >= keep)
        continue;
      ++r.faces_checked;
      const Point_3& q = dt.point(dt.vertex(nb, back));
      if(side_of_oriented_sphere(p0, p1, p2, p3, q) == CGAL::ON_POSITIVE_SIDE)
        ++r.non_delaunay;
    }
  }
  for(char u : used)
    if(!u)
      ++r.unreferenced_vertices;
  return r;
}

} // namespace internal
} // namespace RevisedDelaunay

#endif // REVISED_DELAUNAY_INTERNAL_DELAUNAY_DELAUNAY_VALIDATION_H
