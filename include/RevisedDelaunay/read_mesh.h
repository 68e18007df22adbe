// Reading a tetrahedral mesh back: the formats write_mesh() writes, as
// other tools (Gmsh, meshio, ParaView, TetGen's converters) write them too.
#ifndef REVISED_DELAUNAY_READ_MESH_H
#define REVISED_DELAUNAY_READ_MESH_H

#include <RevisedDelaunay/Errors.h>
#include <RevisedDelaunay/Tetrahedral_mesh_3.h>
#include <RevisedDelaunay/internal/io/mesh_readers.h>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <string>

namespace RevisedDelaunay {

/// What `read_mesh()` changed or skipped.
struct Read_mesh_report
{
  std::size_t flipped_tets = 0;   ///< negatively oriented in the file, reordered
  std::size_t flat_tets = 0;      ///< zero volume (kept; a simulation refuses them)
  std::size_t unused_points = 0;  ///< points of no tet (kept)
};

/*!
 * \brief Reads a tet mesh from `path`, by extension: `.mesh` (Medit ASCII),
 * `.vtu` (VTK XML: ASCII, binary inline or appended, raw or zlib) or `.msh`
 * (Gmsh 2.2 or 4.1, ASCII). Only the tetrahedra are kept. Negatively
 * oriented tets are reordered (counted in `report`), the adjacency and the
 * boundary are built. Throws `Input_error`: a missing or unreadable file,
 * an unknown extension, no tets, non-finite coordinates, an index out of
 * range, or a face shared by more than two tets.
 */
template <class GT = CGAL::Exact_predicates_inexact_constructions_kernel>
Tetrahedral_mesh_3<GT> read_mesh(const std::string& path, Read_mesh_report* report = nullptr)
{
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  internal::Tet_soup soup;
  if(ext == ".mesh")
    soup = internal::read_medit_soup(path);
  else if(ext == ".vtu")
    soup = internal::read_vtu_soup(path);
  else if(ext == ".msh")
    soup = internal::read_gmsh_soup(path);
  else
    throw Input_error(Input_error_kind::unknown_format,
                      path + ": unknown mesh format '" + ext + "' (.mesh, .vtu and .msh are read)");
  if(soup.tets.empty())
    throw Input_error(Input_error_kind::empty_input, path + ": no tetrahedra");
  Read_mesh_report r;
  Tetrahedral_mesh_3<GT> mesh;
  mesh.points.reserve(soup.points.size());
  for(std::size_t i = 0; i < soup.points.size(); ++i)
  {
    const auto& p = soup.points[i];
    if(!std::isfinite(p[0]) || !std::isfinite(p[1]) || !std::isfinite(p[2]))
      throw Input_error(Input_error_kind::non_finite_coordinates,
                        path + ": point " + std::to_string(i) + " has a non-finite coordinate");
    mesh.points.emplace_back(p[0], p[1], p[2]);
  }
  std::vector<unsigned char> used(mesh.points.size(), 0);
  const auto orientation = GT().orientation_3_object();
  mesh.cells.reserve(soup.tets.size());
  for(std::size_t e = 0; e < soup.tets.size(); ++e)
  {
    std::array<Index, 4> c;
    for(int k = 0; k < 4; ++k)
    {
      const std::int64_t v = soup.tets[e][k];
      if(v < 0 || std::size_t(v) >= mesh.points.size())
        throw Input_error(Input_error_kind::invalid_parameter, path + ": tet " + std::to_string(e) +
                                                                   " names point " + std::to_string(v) +
                                                                   ", out of range");
      c[k] = Index(v);
      used[c[k]] = 1;
    }
    const CGAL::Orientation o =
        orientation(mesh.points[c[0]], mesh.points[c[1]], mesh.points[c[2]], mesh.points[c[3]]);
    if(o == CGAL::NEGATIVE)
    {
      std::swap(c[2], c[3]);
      ++r.flipped_tets;
    }
    else if(o == CGAL::ZERO)
      ++r.flat_tets;
    mesh.cells.push_back(c);
  }
  r.unused_points = std::size_t(std::count(used.begin(), used.end(), 0));
  mesh.input_vertex.assign(mesh.points.size(), no_index);
  if(const std::size_t bad = mesh.update_adjacency())
    throw Input_error(Input_error_kind::non_manifold,
                      path + ": " + std::to_string(bad) + " faces are shared by more than two tets");
  if(report)
    *report = r;
  return mesh;
}

} // namespace RevisedDelaunay

#endif // REVISED_DELAUNAY_READ_MESH_H
