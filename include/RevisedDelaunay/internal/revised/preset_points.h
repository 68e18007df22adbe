// §3.4 of the paper: the preset interior points, on a lattice at the granularity.
#ifndef REVISED_DELAUNAY_INTERNAL_PRESET_POINTS_H
#define REVISED_DELAUNAY_INTERNAL_PRESET_POINTS_H

#include <RevisedDelaunay/space_disassembling_mesh_3.h>

#include <CGAL/Bbox_3.h>

#include <vector>

namespace RevisedDelaunay {

/*!
 * \brief The lattice of the preset interior points.
 * - `cubic`: the vertices of the cubes of edge h (the paper's choice). Eight
 *   co-spherical points per cube: the Delaunay tetrahedralization of each cube
 *   is not unique and, once jittered, produces slivers.
 * - `bcc`: the same vertices plus the centre of every cube (body-centred
 *   cubic). Its Delaunay tets are all congruent (the Sommerville tet, min
 *   dihedral 60°, edges h√3/2 and h), with no co-spherical 8-point cube.
 */
enum class Lattice
{
  cubic,
  bcc
};

inline const char* to_string(Lattice l) { return l == Lattice::cubic ? "cubic" : "bcc"; }

namespace internal {

/*!
 * Points of `lattice` over the cube grid of granularity `g` on `bbox` (the
 * grid of Space-Disassembling, `Cube_grid`, so that both meshers cut space
 * the same way). Grid nodes come first, then (bcc) the cube centres, in grid
 * order: the same box gives the same points.
 */
template <class Point_3>
std::vector<Point_3> preset_points(const CGAL::Bbox_3& bbox, int g, Lattice lattice, double* spacing = nullptr)
{
  const Cube_grid grid(bbox, g);
  if(spacing != nullptr)
    *spacing = grid.h;
  std::vector<Point_3> points;
  points.reserve(grid.number_of_nodes() + (lattice == Lattice::bcc ? grid.number_of_cubes() : 0));
  for(std::size_t v = 0; v < grid.number_of_nodes(); ++v)
  {
    const std::array<double, 3> p = grid.node_point(v);
    points.emplace_back(p[0], p[1], p[2]);
  }
  if(lattice == Lattice::bcc)
    for(std::size_t q = 0; q < grid.number_of_cubes(); ++q)
    {
      const std::array<double, 3> p = grid.node_point(grid.cube_corner(q, 0));
      points.emplace_back(p[0] + 0.5 * grid.h, p[1] + 0.5 * grid.h, p[2] + 0.5 * grid.h);
    }
  return points;
}

} // namespace internal
} // namespace RevisedDelaunay

#endif // REVISED_DELAUNAY_INTERNAL_PRESET_POINTS_H
