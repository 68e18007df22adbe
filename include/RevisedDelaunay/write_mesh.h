// Writers of tetrahedral meshes: Medit .mesh, VTK XML .vtu, Gmsh .msh 4.1 and
// TetGen .node/.ele/.face. Every file is written to a temporary sibling and
// renamed, so an output file is either complete or absent.
#ifndef REVISED_DELAUNAY_WRITE_MESH_H
#define REVISED_DELAUNAY_WRITE_MESH_H

#include <RevisedDelaunay/Errors.h>
#include <RevisedDelaunay/Tetrahedral_mesh_3.h>
#include <RevisedDelaunay/internal/io/atomic_file.h>

#include <CGAL/number_utils.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstddef>
#include <filesystem>
#include <limits>
#include <ostream>
#include <string>
#include <vector>

namespace RevisedDelaunay {

/// The output formats, chosen from the file extension by `write_mesh()`.
enum class Output_format
{
  medit,  ///< `.mesh`: Medit / Gamma Mesh Format, ASCII
  vtu,    ///< `.vtu`: VTK XML UnstructuredGrid, ASCII (ParaView)
  gmsh,   ///< `.msh`: Gmsh MSH 4.1, ASCII
  tetgen  ///< `.node`: TetGen `.node`, `.ele` and `.face`
};

/*!
 * \brief The output format of `path`, from its extension (case-insensitive).
 *
 * Throws `Input_error(Input_error_kind::invalid_parameter)` for an unknown or
 * missing extension.
 */
inline Output_format output_format_from_path(const std::string& path)
{
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if(ext == ".mesh")
    return Output_format::medit;
  if(ext == ".vtu")
    return Output_format::vtu;
  if(ext == ".msh")
    return Output_format::gmsh;
  if(ext == ".node")
    return Output_format::tetgen;
  if(ext.empty())
    throw Input_error(Input_error_kind::invalid_parameter,
                      "output path '" + path +
                          "' has no extension (expected .mesh, .vtu, .msh or .node)");
  throw Input_error(Input_error_kind::invalid_parameter,
                    "unknown output format '" + std::filesystem::path(path).extension().string() +
                        "' (expected .mesh, .vtu, .msh or .node)");
}

namespace internal {

/// Shortest decimal text that reads back to the same double, "C" locale.
inline void write_double(std::ostream& os, double x)
{
#if defined(__cpp_lib_to_chars) && __cpp_lib_to_chars >= 201611L
  char buf[32];
  const std::to_chars_result r = std::to_chars(buf, buf + sizeof(buf), x);
  os.write(buf, r.ptr - buf);
#else
  os << x; // the stream has precision 17 and the classic locale
#endif
}

/*!
 * Checks what a writer relies on, before any file is created: indices in
 * range, finite coordinates, `input_vertex` empty or one entry per vertex.
 * Writing a mesh that readers would reject or misread is an `Output_error`.
 */
template <class GT>
void check_mesh_for_output(const Tetrahedral_mesh_3<GT>& mesh, const std::string& path)
{
  const std::size_t n = mesh.points.size();
  auto fail = [&](const std::string& what) {
    throw Output_error("cannot write '" + path + "': " + what);
  };
  if(n > std::size_t(std::numeric_limits<Index>::max()) - 1)
    fail("too many vertices");
  for(std::size_t v = 0; v < n; ++v)
  {
    const auto& p = mesh.points[v];
    if(!std::isfinite(CGAL::to_double(p.x())) || !std::isfinite(CGAL::to_double(p.y())) ||
       !std::isfinite(CGAL::to_double(p.z())))
      fail("vertex " + std::to_string(v) + " has a non-finite coordinate");
  }
  for(std::size_t c = 0; c < mesh.cells.size(); ++c)
    for(Index v : mesh.cells[c])
      if(v >= n)
        fail("cell " + std::to_string(c) + " refers to vertex " + std::to_string(v) +
             " but the mesh has " + std::to_string(n) + " vertices");
  for(std::size_t f = 0; f < mesh.boundary.size(); ++f)
    for(Index v : mesh.boundary[f].vertices)
      if(v >= n)
        fail("boundary facet " + std::to_string(f) + " refers to vertex " + std::to_string(v) +
             " but the mesh has " + std::to_string(n) + " vertices");
  if(!mesh.input_vertex.empty() && mesh.input_vertex.size() != n)
    fail("input_vertex has " + std::to_string(mesh.input_vertex.size()) + " entries for " +
         std::to_string(n) + " vertices");
}

/// 1 for the vertices of boundary facets, 0 for the others.
template <class GT>
std::vector<unsigned char> boundary_vertex_flags(const Tetrahedral_mesh_3<GT>& mesh)
{
  std::vector<unsigned char> on_boundary(mesh.points.size(), 0);
  for(const Boundary_facet& f : mesh.boundary)
    for(Index v : f.vertices)
      on_boundary[v] = 1;
  return on_boundary;
}

template <class GT>
void write_point(std::ostream& os, const typename Tetrahedral_mesh_3<GT>::Point_3& p)
{
  write_double(os, CGAL::to_double(p.x()));
  os << ' ';
  write_double(os, CGAL::to_double(p.y()));
  os << ' ';
  write_double(os, CGAL::to_double(p.z()));
}

/// `base` without a TetGen extension (.node, .ele, .face), if it has one.
inline std::string tetgen_base(const std::string& path)
{
  for(const char* ext : {".node", ".ele", ".face"})
  {
    const std::string e(ext);
    if(path.size() > e.size() && path.compare(path.size() - e.size(), e.size(), e) == 0)
      return path.substr(0, path.size() - e.size());
  }
  return path;
}

} // namespace internal

/*!
 * \brief Writes `mesh` as an ASCII Medit file (`MeshVersionFormatted 2`,
 * double precision).
 *
 * Indices are 1-based, as the format requires. References:
 * - `Vertices`: 1 for a vertex of a boundary facet, 0 for an interior vertex;
 * - `Triangles`: the boundary facets, oriented outward, reference 1 (one
 *   surface patch: the organ's surface);
 * - `Tetrahedra`: reference 1 (one subdomain).
 *
 * One reference per surface patch and per subdomain is what Medit readers
 * (`CGAL::IO::read_MEDIT`, MMG, meshio) expect.
 * Throws `Output_error` (the file is then absent).
 */
template <class GT>
void write_medit(const std::string& path, const Tetrahedral_mesh_3<GT>& mesh)
{
  internal::check_mesh_for_output(mesh, path);
  const std::vector<unsigned char> on_boundary = internal::boundary_vertex_flags(mesh);
  internal::write_file_atomically(path, [&](std::ostream& os) {
    os << "MeshVersionFormatted 2\nDimension 3\n";
    os << "Vertices\n" << mesh.points.size() << '\n';
    for(std::size_t v = 0; v < mesh.points.size(); ++v)
    {
      internal::write_point<GT>(os, mesh.points[v]);
      os << ' ' << int(on_boundary[v]) << '\n';
    }
    os << "Triangles\n" << mesh.boundary.size() << '\n';
    for(const Boundary_facet& f : mesh.boundary)
      os << f.vertices[0] + 1 << ' ' << f.vertices[1] + 1 << ' ' << f.vertices[2] + 1 << " 1\n";
    os << "Tetrahedra\n" << mesh.cells.size() << '\n';
    for(const auto& c : mesh.cells)
      os << c[0] + 1 << ' ' << c[1] + 1 << ' ' << c[2] + 1 << ' ' << c[3] + 1 << " 1\n";
    os << "End\n";
  });
}

/// A named value per cell, for `write_vtu()` (e.g. each tet's own critical time step).
struct Cell_field
{
  std::string name;
  std::vector<double> values;
};

/*!
 * \brief Writes `mesh` as an ASCII VTK XML UnstructuredGrid (`.vtu`) for
 * ParaView.
 *
 * Cells are the tetrahedra only (VTK_TETRA = 10; the boundary is not
 * repeated as triangles, so that per-cell filters see only tets). Data:
 * - point data `input_vertex` (Int64): the input surface vertex a vertex is,
 *   or -1;
 * - cell data `boundary_facets` (Int32): how many facets of the tet lie on
 *   the boundary (0 to 4); tets with 2 or more are worth a look;
 * - the `fields` (Float64), one value per tet each.
 *
 * Throws `Output_error` (the file is then absent).
 */
template <class GT>
void write_vtu(const std::string& path, const Tetrahedral_mesh_3<GT>& mesh, const std::vector<Cell_field>& fields = {})
{
  internal::check_mesh_for_output(mesh, path);
  for(const Cell_field& f : fields)
    if(f.values.size() != mesh.cells.size())
      throw Output_error(path + ": cell field '" + f.name + "' has " + std::to_string(f.values.size()) +
                         " values for " + std::to_string(mesh.cells.size()) + " tets");
  std::vector<int> boundary_count(mesh.cells.size(), 0);
  for(const Boundary_facet& f : mesh.boundary)
    if(f.cell < boundary_count.size())
      ++boundary_count[f.cell];
  internal::write_file_atomically(path, [&](std::ostream& os) {
    const std::size_t n = mesh.points.size(), m = mesh.cells.size();
    os << "<?xml version=\"1.0\"?>\n"
          "<VTKFile type=\"UnstructuredGrid\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
          "  <UnstructuredGrid>\n"
       << "    <Piece NumberOfPoints=\"" << n << "\" NumberOfCells=\"" << m << "\">\n";
    os << "      <PointData Scalars=\"input_vertex\">\n"
          "        <DataArray type=\"Int64\" Name=\"input_vertex\" format=\"ascii\">\n";
    for(std::size_t v = 0; v < n; ++v)
    {
      const bool known = !mesh.input_vertex.empty() && mesh.input_vertex[v] != no_index;
      os << (known ? static_cast<long long>(mesh.input_vertex[v]) : -1LL) << '\n';
    }
    os << "        </DataArray>\n      </PointData>\n";
    os << "      <CellData Scalars=\"boundary_facets\">\n"
          "        <DataArray type=\"Int32\" Name=\"boundary_facets\" format=\"ascii\">\n";
    for(std::size_t c = 0; c < m; ++c)
      os << boundary_count[c] << '\n';
    os << "        </DataArray>\n";
    for(const Cell_field& f : fields)
    {
      os << "        <DataArray type=\"Float64\" Name=\"" << f.name << "\" format=\"ascii\">\n";
      for(double v : f.values)
      {
        internal::write_double(os, v);
        os << '\n';
      }
      os << "        </DataArray>\n";
    }
    os << "      </CellData>\n";
    os << "      <Points>\n"
          "        <DataArray type=\"Float64\" Name=\"Points\" NumberOfComponents=\"3\" "
          "format=\"ascii\">\n";
    for(const auto& p : mesh.points)
    {
      internal::write_point<GT>(os, p);
      os << '\n';
    }
    os << "        </DataArray>\n      </Points>\n";
    os << "      <Cells>\n"
          "        <DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">\n";
    for(const auto& c : mesh.cells)
      os << c[0] << ' ' << c[1] << ' ' << c[2] << ' ' << c[3] << '\n';
    os << "        </DataArray>\n"
          "        <DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">\n";
    for(std::size_t c = 0; c < m; ++c)
      os << 4 * (c + 1) << '\n';
    os << "        </DataArray>\n"
          "        <DataArray type=\"UInt8\" Name=\"types\" format=\"ascii\">\n";
    for(std::size_t c = 0; c < m; ++c)
      os << "10\n";
    os << "        </DataArray>\n      </Cells>\n"
          "    </Piece>\n  </UnstructuredGrid>\n</VTKFile>\n";
  });
}

/*!
 * \brief Writes `mesh` as an ASCII Gmsh MSH 4.1 file (`4.1 0 8`).
 *
 * Two entities: surface 1 (the boundary) and volume 1 bounded by it, in the
 * physical groups "boundary" (dimension 2, tag 1) and "domain" (dimension 3,
 * tag 1), so that FEM codes reading physical groups (dolfinx, GetDP, ...)
 * find both. Node tag = vertex index + 1; the vertices of boundary facets are
 * classified on the surface, the others on the volume. Elements: the boundary
 * facets as 3-node triangles (type 2, tags 1..b, oriented outward) on the
 * surface, then the tets (type 4, tags b+1..b+m) on the volume.
 *
 * Throws `Output_error` (the file is then absent).
 */
template <class GT>
void write_gmsh(const std::string& path, const Tetrahedral_mesh_3<GT>& mesh)
{
  internal::check_mesh_for_output(mesh, path);
  const std::vector<unsigned char> on_boundary = internal::boundary_vertex_flags(mesh);
  internal::write_file_atomically(path, [&](std::ostream& os) {
    const std::size_t n = mesh.points.size(), m = mesh.cells.size(), b = mesh.boundary.size();
    std::array<double, 6> box{0, 0, 0, 0, 0, 0};
    if(n > 0)
    {
      const double inf = std::numeric_limits<double>::infinity();
      box = {inf, inf, inf, -inf, -inf, -inf};
      for(const auto& p : mesh.points)
      {
        const double xyz[3] = {CGAL::to_double(p.x()), CGAL::to_double(p.y()),
                               CGAL::to_double(p.z())};
        for(int k = 0; k < 3; ++k)
        {
          box[k] = (std::min)(box[k], xyz[k]);
          box[k + 3] = (std::max)(box[k + 3], xyz[k]);
        }
      }
    }
    auto write_box = [&]() {
      for(int k = 0; k < 6; ++k)
      {
        os << ' ';
        internal::write_double(os, box[k]);
      }
    };

    os << "$MeshFormat\n4.1 0 8\n$EndMeshFormat\n";
    os << "$PhysicalNames\n2\n2 1 \"boundary\"\n3 1 \"domain\"\n$EndPhysicalNames\n";
    // entity line: tag, bounding box, physical tags, bounding entities
    os << "$Entities\n0 0 1 1\n1";
    write_box();
    os << " 1 1 0\n1";
    write_box();
    os << " 1 1 1 1\n$EndEntities\n";

    std::size_t n_surface = 0;
    for(unsigned char f : on_boundary)
      n_surface += f;
    const std::size_t n_volume = n - n_surface;
    const int blocks = (n_surface > 0) + (n_volume > 0);
    os << "$Nodes\n" << blocks << ' ' << n << ' ' << (n > 0 ? 1 : 0) << ' ' << n << '\n';
    for(int dim = 2; dim <= 3; ++dim)
    {
      const unsigned char flag = (dim == 2) ? 1 : 0;
      const std::size_t count = (dim == 2) ? n_surface : n_volume;
      if(count == 0)
        continue;
      os << dim << " 1 0 " << count << '\n';
      for(std::size_t v = 0; v < n; ++v)
        if(on_boundary[v] == flag)
          os << v + 1 << '\n';
      for(std::size_t v = 0; v < n; ++v)
        if(on_boundary[v] == flag)
        {
          internal::write_point<GT>(os, mesh.points[v]);
          os << '\n';
        }
    }
    os << "$EndNodes\n";

    const int element_blocks = (b > 0) + (m > 0);
    os << "$Elements\n"
       << element_blocks << ' ' << b + m << ' ' << (b + m > 0 ? 1 : 0) << ' ' << b + m << '\n';
    std::size_t tag = 1;
    if(b > 0)
    {
      os << "2 1 2 " << b << '\n';
      for(const Boundary_facet& f : mesh.boundary)
        os << tag++ << ' ' << f.vertices[0] + 1 << ' ' << f.vertices[1] + 1 << ' '
           << f.vertices[2] + 1 << '\n';
    }
    if(m > 0)
    {
      os << "3 1 4 " << m << '\n';
      for(const auto& c : mesh.cells)
        os << tag++ << ' ' << c[0] + 1 << ' ' << c[1] + 1 << ' ' << c[2] + 1 << ' ' << c[3] + 1
           << '\n';
    }
    os << "$EndElements\n";
  });
}

/*!
 * \brief Writes `mesh` as TetGen files `<base>.node`, `<base>.ele` and
 * `<base>.face`, where `<base>` is `path` without a `.node`, `.ele` or
 * `.face` extension ("out.node" and "out" both give out.node, out.ele,
 * out.face).
 *
 * Indices start at 1 (TetGen's default; readers, meshio included, take the
 * base from the first node). `.node` has one boundary marker per vertex
 * (1 on the boundary, 0 inside); `.ele` has no attributes; `.face` lists the
 * boundary facets, oriented outward, with boundary marker 1.
 *
 * Each file is written atomically, and no file is renamed unless all three
 * were written. Throws `Output_error`.
 */
template <class GT>
void write_tetgen(const std::string& path, const Tetrahedral_mesh_3<GT>& mesh)
{
  internal::check_mesh_for_output(mesh, path);
  const std::string base = internal::tetgen_base(path);
  const std::vector<unsigned char> on_boundary = internal::boundary_vertex_flags(mesh);

  internal::Atomic_output_file node(base + ".node");
  internal::Atomic_output_file ele(base + ".ele");
  internal::Atomic_output_file face(base + ".face");
  try
  {
    std::ostream& os = node.stream();
    os << "# RevisedDelaunay: <#points> <dim> <#attributes> <#markers>; indices from 1\n";
    os << mesh.points.size() << " 3 0 1\n";
    for(std::size_t v = 0; v < mesh.points.size(); ++v)
    {
      os << v + 1 << ' ';
      internal::write_point<GT>(os, mesh.points[v]);
      os << ' ' << int(on_boundary[v]) << '\n';
    }

    std::ostream& oe = ele.stream();
    oe << "# RevisedDelaunay: <#tets> <nodes per tet> <#attributes>; indices from 1\n";
    oe << mesh.cells.size() << " 4 0\n";
    for(std::size_t c = 0; c < mesh.cells.size(); ++c)
    {
      const auto& t = mesh.cells[c];
      oe << c + 1 << ' ' << t[0] + 1 << ' ' << t[1] + 1 << ' ' << t[2] + 1 << ' ' << t[3] + 1
         << '\n';
    }

    std::ostream& of = face.stream();
    of << "# RevisedDelaunay: <#faces> <#markers>; indices from 1\n";
    of << mesh.boundary.size() << " 1\n";
    for(std::size_t f = 0; f < mesh.boundary.size(); ++f)
    {
      const auto& t = mesh.boundary[f].vertices;
      of << f + 1 << ' ' << t[0] + 1 << ' ' << t[1] + 1 << ' ' << t[2] + 1 << " 1\n";
    }
  }
  catch(const std::exception& e)
  {
    node.fail(e.what());
  }
  // All three are complete on disk before the first rename.
  node.close();
  ele.close();
  face.close();
  node.commit();
  ele.commit();
  face.commit();
}

/*!
 * \brief Writes `mesh` to `path` in the format given by its extension:
 * `.mesh` (Medit), `.vtu` (VTK XML), `.msh` (Gmsh 4.1) or `.node` (TetGen,
 * with `.ele` and `.face` next to it).
 *
 * Throws `Input_error(invalid_parameter)` for an unknown extension (before
 * touching the file system) and `Output_error` when writing fails.
 */
template <class GT>
void write_mesh(const std::string& path, const Tetrahedral_mesh_3<GT>& mesh)
{
  switch(output_format_from_path(path))
  {
    case Output_format::medit: write_medit(path, mesh); break;
    case Output_format::vtu: write_vtu(path, mesh); break;
    case Output_format::gmsh: write_gmsh(path, mesh); break;
    case Output_format::tetgen: write_tetgen(path, mesh); break;
  }
}

} // namespace RevisedDelaunay

#endif // REVISED_DELAUNAY_WRITE_MESH_H
