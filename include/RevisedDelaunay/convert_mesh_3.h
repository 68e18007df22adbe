// Conversions of Tetrahedral_mesh_3 to Eigen matrices (and back) and to
// CGAL's triangulations, so that a mesh can go on to libigl-style code,
// CGAL::tetrahedral_isotropic_remeshing or CGAL's writers.
#ifndef REVISED_DELAUNAY_CONVERT_MESH_3_H
#define REVISED_DELAUNAY_CONVERT_MESH_3_H

#include <RevisedDelaunay/Errors.h>
#include <RevisedDelaunay/Tetrahedral_mesh_3.h>

#include <CGAL/Mesh_3/tet_soup_to_c3t3.h>
#include <CGAL/number_utils.h>

#include <Eigen/Core>

#include <array>
#include <cmath>
#include <cstddef>
#include <limits>
#include <map>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

namespace RevisedDelaunay {

namespace internal {

template <class Scalar>
Scalar checked_index(Index i, const char* what)
{
  if constexpr(std::is_integral<Scalar>::value)
    if(static_cast<unsigned long long>(i) >
       static_cast<unsigned long long>(std::numeric_limits<Scalar>::max()))
      throw std::overflow_error(std::string("to_eigen: ") + what + " index " + std::to_string(i) +
                                " does not fit the matrix's scalar type");
  return static_cast<Scalar>(i);
}

} // namespace internal

/*!
 * \brief Copies `mesh` into `V` (\#V x 3 coordinates, converted with
 * `CGAL::to_double`) and `T` (\#T x 4 vertex indices, 0-based, each row
 * positively oriented), the libigl convention. Outputs are resized.
 *
 * Throws `std::overflow_error` if an index does not fit `T`'s scalar type.
 */
template <class GT, class DerivedV, class DerivedT>
void to_eigen(const Tetrahedral_mesh_3<GT>& mesh,
              Eigen::PlainObjectBase<DerivedV>& V,
              Eigen::PlainObjectBase<DerivedT>& T)
{
  using SV = typename DerivedV::Scalar;
  using ST = typename DerivedT::Scalar;
  V.resize(static_cast<Eigen::Index>(mesh.points.size()), 3);
  for(std::size_t v = 0; v < mesh.points.size(); ++v)
  {
    const auto& p = mesh.points[v];
    const auto r = static_cast<Eigen::Index>(v);
    V(r, 0) = static_cast<SV>(CGAL::to_double(p.x()));
    V(r, 1) = static_cast<SV>(CGAL::to_double(p.y()));
    V(r, 2) = static_cast<SV>(CGAL::to_double(p.z()));
  }
  T.resize(static_cast<Eigen::Index>(mesh.cells.size()), 4);
  for(std::size_t c = 0; c < mesh.cells.size(); ++c)
    for(int k = 0; k < 4; ++k)
      T(static_cast<Eigen::Index>(c), k) = internal::checked_index<ST>(mesh.cells[c][k], "vertex");
}

/*!
 * \brief As above, plus `F` (\#F x 3): the boundary facets, oriented outward,
 * in the order of `mesh.boundary`.
 */
template <class GT, class DerivedV, class DerivedT, class DerivedF>
void to_eigen(const Tetrahedral_mesh_3<GT>& mesh,
              Eigen::PlainObjectBase<DerivedV>& V,
              Eigen::PlainObjectBase<DerivedT>& T,
              Eigen::PlainObjectBase<DerivedF>& F)
{
  to_eigen(mesh, V, T);
  using SF = typename DerivedF::Scalar;
  F.resize(static_cast<Eigen::Index>(mesh.boundary.size()), 3);
  for(std::size_t f = 0; f < mesh.boundary.size(); ++f)
    for(int k = 0; k < 3; ++k)
      F(static_cast<Eigen::Index>(f), k) =
          internal::checked_index<SF>(mesh.boundary[f].vertices[k], "vertex");
}

/*!
 * \brief Builds `mesh` from `V` (\#V x 3) and `T` (\#T x 4, 0-based indices).
 *
 * A negatively oriented row is stored with its first two vertices swapped, so
 * that every cell is positively oriented as the container requires (exact
 * orientation predicate of `GT`). Adjacency and boundary are computed;
 * `input_vertex` is `no_index` everywhere and boundary facets have no input
 * facet (the matrices carry no such information).
 *
 * Throws `Input_error(invalid_parameter)` for wrong column counts, indices
 * out of range, non-finite coordinates, a flat tet, a tet with a repeated
 * vertex, or a facet shared by more than two tets; `mesh` is then unchanged.
 */
template <class DerivedV, class DerivedT, class GT>
void from_eigen(const Eigen::MatrixBase<DerivedV>& V,
                const Eigen::MatrixBase<DerivedT>& T,
                Tetrahedral_mesh_3<GT>& mesh)
{
  using Point_3 = typename GT::Point_3;
  auto fail = [](const std::string& what) {
    throw Input_error(Input_error_kind::invalid_parameter, "from_eigen: " + what);
  };
  if(V.rows() > 0 && V.cols() != 3)
    fail("V must have 3 columns, it has " + std::to_string(V.cols()));
  if(T.rows() > 0 && T.cols() != 4)
    fail("T must have 4 columns, it has " + std::to_string(T.cols()));
  if(static_cast<unsigned long long>(V.rows()) >= static_cast<unsigned long long>(no_index))
    fail("too many vertices");

  Tetrahedral_mesh_3<GT> result;
  result.points.reserve(static_cast<std::size_t>(V.rows()));
  for(Eigen::Index r = 0; r < V.rows(); ++r)
  {
    const double x = static_cast<double>(V(r, 0)), y = static_cast<double>(V(r, 1)),
                 z = static_cast<double>(V(r, 2));
    if(!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(z))
      fail("row " + std::to_string(r) + " of V has a non-finite coordinate");
    result.points.emplace_back(x, y, z);
  }

  const auto orientation = GT().orientation_3_object();
  result.cells.reserve(static_cast<std::size_t>(T.rows()));
  for(Eigen::Index r = 0; r < T.rows(); ++r)
  {
    typename Tetrahedral_mesh_3<GT>::Cell cell;
    for(int k = 0; k < 4; ++k)
    {
      const long long i = static_cast<long long>(T(r, k));
      if(i < 0 || i >= static_cast<long long>(V.rows()))
        fail("row " + std::to_string(r) + " of T refers to vertex " + std::to_string(i) +
             " but V has " + std::to_string(V.rows()) + " rows");
      cell[k] = static_cast<Index>(i);
    }
    const std::vector<Point_3>& p = result.points;
    switch(orientation(p[cell[0]], p[cell[1]], p[cell[2]], p[cell[3]]))
    {
      case CGAL::POSITIVE: break;
      case CGAL::NEGATIVE: std::swap(cell[0], cell[1]); break;
      default:
        fail("row " + std::to_string(r) + " of T is a flat tet (or repeats a vertex)");
    }
    result.cells.push_back(cell);
  }
  result.input_vertex.assign(result.points.size(), no_index);
  if(const std::size_t bad = result.update_adjacency())
    fail(std::to_string(bad) + " facet(s) shared by more than two tets");
  mesh = std::move(result);
}

namespace internal {

// The surface patch index of the boundary: 1 for integer indices (Remeshing
// triangulation), the pair (outside = 0, inside = 1) for Mesh_3's
// pair-of-subdomains indices (Labeled_mesh_domain_3, Polyhedral_mesh_domain_3).
template <class SPI>
SPI default_surface_patch_index()
{
  if constexpr(std::is_constructible<SPI, int, int>::value)
    return SPI(0, 1);
  else
    return SPI(1);
}

/*!
 * Builds `tr` from the cells of `mesh` with CGAL's tet-soup loader.
 * `build_triangulation` takes 0-based vertex indices in the first four
 * entries of each array (it shifts them by one itself: handle 0 is the
 * infinite vertex) and the subdomain index in the fifth; `border_facets`
 * maps a facet (vertex triple, smallest first) to its surface patch index.
 * Every boundary facet gets an infinite cell glued to it.
 *
 * Vertices used by no cell are skipped (a triangulation vertex needs an
 * incident cell). `vertex_handles`, if given, receives one handle per mesh
 * vertex (a null handle for skipped ones).
 */
template <class Tr, class GT>
void build_triangulation_from_mesh(const Tetrahedral_mesh_3<GT>& mesh, Tr& tr,
                                   int subdomain_index,
                                   const typename Tr::Cell::Surface_patch_index& patch,
                                   std::vector<typename Tr::Vertex_handle>* vertex_handles,
                                   const char* caller)
{
  using Point = typename Tr::Point;
  using Bare_point = typename Tr::Geom_traits::Point_3;
  using Vertex_handle = typename Tr::Vertex_handle;
  using SPI = typename Tr::Cell::Surface_patch_index;

  // The loader prints a warning and builds a point set when there are no cells.
  if(mesh.cells.empty())
    throw Input_error(Input_error_kind::empty_input, std::string(caller) + ": the mesh has no cells");
  if(static_cast<unsigned long long>(mesh.points.size()) >
     static_cast<unsigned long long>(std::numeric_limits<int>::max()))
    throw Input_error(Input_error_kind::invalid_parameter,
                      std::string(caller) + ": too many vertices for CGAL's tet-soup loader");

  constexpr int unused = -1;
  std::vector<int> compact(mesh.points.size(), unused);
  std::vector<Point> points;
  points.reserve(mesh.points.size());
  std::vector<std::array<int, 5>> cells;
  cells.reserve(mesh.cells.size());
  for(std::size_t c = 0; c < mesh.cells.size(); ++c)
  {
    std::array<int, 5> t;
    for(int k = 0; k < 4; ++k)
    {
      const Index v = mesh.cells[c][k];
      if(v >= mesh.points.size())
        throw Input_error(Input_error_kind::invalid_parameter,
                          std::string(caller) + ": cell " + std::to_string(c) +
                              " refers to vertex " + std::to_string(v) + " but the mesh has " +
                              std::to_string(mesh.points.size()) + " vertices");
      if(compact[v] == unused)
      {
        compact[v] = static_cast<int>(points.size());
        const auto& p = mesh.points[v];
        points.push_back(Point(Bare_point(CGAL::to_double(p.x()), CGAL::to_double(p.y()),
                                          CGAL::to_double(p.z()))));
      }
      t[k] = compact[v];
    }
    t[4] = subdomain_index;
    cells.push_back(t);
  }

  // Surface patches are set below from the infinite cells, which the loader
  // glues exactly to the boundary; no need to pass them here.
  const std::map<std::array<int, 3>, SPI> no_border_facets;
  std::vector<Vertex_handle> handles;
  if(!CGAL::build_triangulation<Tr, false>(tr, points, cells, no_border_facets, handles,
                                           /*verbose*/ false))
  {
    tr.clear();
    throw Input_error(Input_error_kind::invalid_parameter,
                      std::string(caller) +
                          ": the cells do not form a valid 3-manifold triangulation "
                          "(a facet in more than two tets, or a non-manifold boundary edge or "
                          "vertex)");
  }

  if(!(patch == SPI()))
    for(auto c : tr.finite_cell_handles())
      for(int i = 0; i < 4; ++i)
        if(tr.is_infinite(c->neighbor(i)))
        {
          c->set_surface_patch_index(i, patch);
          c->neighbor(i)->set_surface_patch_index(c->neighbor(i)->index(c), patch);
          for(int j = 0; j < 4; ++j)
            if(j != i)
              c->vertex(j)->set_dimension(2); // on the surface
        }

  if(vertex_handles)
  {
    vertex_handles->assign(mesh.points.size(), Vertex_handle());
    for(std::size_t v = 0; v < mesh.points.size(); ++v)
      if(compact[v] != unused)
        (*vertex_handles)[v] = handles[static_cast<std::size_t>(compact[v]) + 1];
  }
}

} // namespace internal

/*!
 * \brief Builds a `CGAL::Mesh_complex_3_in_triangulation_3` from `mesh`.
 *
 * The triangulation has the cells of `mesh` (same vertices, same
 * orientation), all in the complex with subdomain index 1, plus one infinite
 * cell per boundary facet; the boundary facets are in the complex with
 * surface patch index `patch` (by default 1, or the pair (0, 1) for Mesh_3's
 * pair-of-subdomains indices). Boundary vertices have dimension 2, the others
 * 3. Coordinates go through `CGAL::to_double`; vertices used by no cell are
 * dropped. `vertex_handles`, if not null, receives the handle of each mesh
 * vertex (null for dropped ones).
 *
 * The result suits `CGAL::tetrahedral_isotropic_remeshing(c3t3, ...)` and
 * `c3t3.output_to_medit(os)`. Caveats, as for any mesh loaded into a CGAL
 * triangulation: the regular (power) property of Mesh_3's triangulation
 * holds only if the mesh is Delaunay, so `Regular_triangulation_3::is_valid()`
 * fails otherwise (`tr.tds().is_valid()` and the orientation of finite cells
 * always hold); and infinite cells are glued to the boundary, which is a
 * geometrically valid triangulation only when the boundary is convex.
 *
 * Throws `Input_error(empty_input)` for a mesh without cells and
 * `Input_error(invalid_parameter)` if the cells are not a valid triangulation
 * of a 3-manifold with boundary; `c3t3` is then empty.
 */
template <class C3T3, class GT>
void to_c3t3(const Tetrahedral_mesh_3<GT>& mesh, C3T3& c3t3,
             const typename C3T3::Surface_patch_index& patch =
                 internal::default_surface_patch_index<typename C3T3::Surface_patch_index>(),
             std::vector<typename C3T3::Vertex_handle>* vertex_handles = nullptr)
{
  using Tr = typename C3T3::Triangulation;
  c3t3.clear();
  // Cells enter the complex below through add_to_complex, which keeps the
  // complex's counters right: build them with the "not in complex" index 0.
  try
  {
    internal::build_triangulation_from_mesh<Tr>(mesh, c3t3.triangulation(), 0,
                                                typename Tr::Cell::Surface_patch_index(),
                                                vertex_handles, "to_c3t3");
  }
  catch(...)
  {
    c3t3.clear();
    throw;
  }
  Tr& tr = c3t3.triangulation();
  const typename C3T3::Subdomain_index subdomain(1);
  for(auto c : tr.finite_cell_handles())
    c3t3.add_to_complex(c, subdomain);
  for(auto c : tr.finite_cell_handles())
    for(int i = 0; i < 4; ++i)
      if(tr.is_infinite(c->neighbor(i)))
      {
        c3t3.add_to_complex(c, i, patch);
        for(int j = 0; j < 4; ++j)
          if(j != i)
            c->vertex(j)->set_dimension(2);
      }
}

/*!
 * \brief Builds a triangulation for `CGAL::tetrahedral_isotropic_remeshing`
 * (e.g. `CGAL::Tetrahedral_remeshing::Remeshing_triangulation_3<K>`) from
 * `mesh`.
 *
 * Cells of `mesh` get subdomain index 1, infinite cells keep 0 (the
 * remesher's "outside"), and boundary facets get surface patch index `patch`
 * (default 1). `CGAL::IO::write_MEDIT(os, tr)` writes the result. Same
 * conventions and caveats as `to_c3t3()`; with a
 * `Triangulation_3` (not regular), `tr.is_valid()` holds for any valid mesh,
 * since it checks the orientation of finite cells only.
 *
 * Throws as `to_c3t3()`; `tr` is then empty.
 */
template <class Tr, class GT>
void to_remeshing_triangulation(
    const Tetrahedral_mesh_3<GT>& mesh, Tr& tr,
    const typename Tr::Cell::Surface_patch_index& patch =
        internal::default_surface_patch_index<typename Tr::Cell::Surface_patch_index>(),
    std::vector<typename Tr::Vertex_handle>* vertex_handles = nullptr)
{
  internal::build_triangulation_from_mesh<Tr>(mesh, tr, 1, patch, vertex_handles,
                                              "to_remeshing_triangulation");
}

} // namespace RevisedDelaunay

#endif // REVISED_DELAUNAY_CONVERT_MESH_3_H
