// Checked surface input: reads OFF, OBJ, STL and PLY files (or takes any CGAL
// face graph) and returns a closed, manifold triangle surface without
// self-intersections, each shell oriented by its nesting (outward; a cavity's
// shell into the cavity), or throws an Input_error naming what is wrong and
// where.
#ifndef REVISED_DELAUNAY_READ_SURFACE_H
#define REVISED_DELAUNAY_READ_SURFACE_H

#include <RevisedDelaunay/Surface_mesh_3.h>
#include <RevisedDelaunay/Errors.h>
#include <RevisedDelaunay/internal/input/surface_checks.h>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>

#include <CGAL/IO/OBJ.h>
#include <CGAL/IO/OFF.h>
#include <CGAL/IO/PLY.h>
#include <CGAL/IO/STL.h>
#include <CGAL/Polygon_mesh_processing/border.h>
#include <CGAL/Polygon_mesh_processing/connected_components.h>
#include <CGAL/Polygon_mesh_processing/orient_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/orientation.h>
#include <CGAL/Polygon_mesh_processing/polygon_mesh_to_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Polygon_mesh_processing/repair_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/shape_predicates.h>
#include <CGAL/Polygon_mesh_processing/triangulate_faces.h>
#include <CGAL/Polygon_mesh_processing/triangulate_hole.h>
#include <CGAL/boost/graph/copy_face_graph.h>
#include <CGAL/boost/graph/helpers.h>

#include <algorithm>
#include <cctype>
#include <cstddef>
#include <cstdint>
#include <exception>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <iterator>
#include <sstream>
#include <string>
#include <type_traits>
#include <vector>

namespace RevisedDelaunay {


/// What the input stage may change on its own.
struct Surface_input_options
{
  /// Fill holes (`PMP::triangulate_refine_and_fair_hole`) instead of rejecting open surfaces.
  bool repair = false;
};

/// What the input stage changed, so callers can show it; `notices` says it in words.
struct Surface_input_report
{
  std::vector<std::string> notices;
  std::size_t polygons_triangulated = 0; ///< input faces with more than three vertices
  bool orientation_flipped = false;      ///< some component was against its nesting and has been reversed
  std::size_t nested_components = 0;     ///< components inside another (cavities' shells, islands in them)
  std::size_t holes_filled = 0, faces_added = 0, vertices_added = 0; ///< by `repair`
};

namespace internal {

/// Sends std::cerr and std::cout to buffers while CGAL's readers run (they
/// print some errors even when not verbose, and the library must stay silent)
/// and keeps the error text for the message. Not thread-safe, like the
/// standard streams themselves.
class Stream_capture
{
public:
  Stream_capture()
    : m_old_err(std::cerr.rdbuf(m_err.rdbuf())), m_old_out(std::cout.rdbuf(m_out.rdbuf()))
  {}
  ~Stream_capture()
  {
    std::cerr.rdbuf(m_old_err);
    std::cout.rdbuf(m_old_out);
  }
  Stream_capture(const Stream_capture&) = delete;
  Stream_capture& operator=(const Stream_capture&) = delete;

  /// The captured error text on one line, without trailing blanks.
  std::string error_text() const
  {
    std::string s = m_err.str();
    std::replace(s.begin(), s.end(), '\n', ' ');
    while(!s.empty() && std::isspace(static_cast<unsigned char>(s.back())))
      s.pop_back();
    return s;
  }

private:
  std::ostringstream m_err, m_out;
  std::streambuf* m_old_err;
  std::streambuf* m_old_out;
};

inline std::string lower_extension(const std::string& path)
{
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return char(std::tolower(c)); });
  return ext;
}

/// First "nan"/"inf" token of a text file, as "'nan' on line 5", or "".
/// CGAL's text readers stop at such tokens, so this tells "non-finite" from
/// "garbage".
inline std::string find_non_finite_token(const std::string& path)
{
  std::ifstream in(path);
  std::string line;
  for(std::size_t number = 1; std::getline(in, line); ++number)
  {
    std::istringstream words(line);
    std::string w;
    while(words >> w)
    {
      std::string l = w;
      std::transform(l.begin(), l.end(), l.begin(),
                     [](unsigned char c) { return char(std::tolower(c)); });
      if(!l.empty() && (l[0] == '+' || l[0] == '-'))
        l.erase(0, 1);
      if(l.compare(0, 3, "nan") == 0 || l == "inf" || l == "infinity")
        return "'" + w + "' on line " + std::to_string(number);
    }
  }
  return std::string();
}

/// Why an ASCII OFF file failed to parse, as "on line 9: ..." or "" when no
/// reason is found. CGAL's OFF reader only says "false"; this re-reads the
/// file line by line, skipping comments, to point at the offending line.
inline std::string diagnose_off(const std::string& path)
{
  std::ifstream in(path);
  std::string line;
  std::size_t number = 0;
  const auto next_line = [&](std::vector<std::string>& words) {
    while(std::getline(in, line))
    {
      ++number;
      const auto hash = line.find('#');
      std::istringstream is(line.substr(0, hash));
      words.clear();
      for(std::string w; is >> w;)
        words.push_back(w);
      if(!words.empty())
        return true;
    }
    return false;
  };
  const auto as_index = [](const std::string& w, std::size_t& value) {
    if(w.empty() || w.find_first_not_of("0123456789") != std::string::npos)
      return false;
    value = std::stoull(w);
    return true;
  };
  std::vector<std::string> words;
  if(!next_line(words))
    return std::string();
  if(words[0].find("OFF") != std::string::npos)
    words.erase(words.begin());
  if(words.empty() && !next_line(words))
    return "the header has no vertex and face counts";
  std::size_t nv = 0, nf = 0;
  if(words.size() < 2 || !as_index(words[0], nv) || !as_index(words[1], nf))
    return "on line " + std::to_string(number) + ": expected the vertex and face counts";
  for(std::size_t v = 0; v < nv; ++v)
  {
    if(!next_line(words))
      return "the file ends after " + plural(v, "vertex", "vertices") + " of " + std::to_string(nv);
    if(words.size() < 3)
      return "on line " + std::to_string(number) + ": vertex " + std::to_string(v) +
             " has fewer than 3 coordinates";
  }
  for(std::size_t f = 0; f < nf; ++f)
  {
    if(!next_line(words))
      return "the file ends after " + plural(f, "face", "faces") + " of " + std::to_string(nf);
    std::size_t n = 0;
    if(!as_index(words[0], n) || words.size() < n + 1)
      return "on line " + std::to_string(number) + ": face " + std::to_string(f) +
             " does not list its vertex count and indices";
    for(std::size_t k = 1; k <= n; ++k)
    {
      std::size_t id = 0;
      if(!as_index(words[k], id))
        return "on line " + std::to_string(number) + ": face " + std::to_string(f) + " has '" +
               words[k] + "' as a vertex index";
      if(id >= nv)
        return "on line " + std::to_string(number) + ": face " + std::to_string(f) +
               " refers to vertex " + std::to_string(id) + " but there are only " +
               plural(nv, "vertex", "vertices");
    }
  }
  return std::string();
}

/// Why an STL file holds no usable facets, or "" for a valid empty STL (an
/// ASCII "solid" with no facet, or a binary file announcing zero facets).
/// CGAL's STL reader skips unparsable content without saying why.
inline std::string diagnose_stl(const std::string& path)
{
  std::ifstream in(path, std::ios::binary);
  std::string head;
  in >> head; // first word, skipping leading blanks
  std::error_code ec;
  const std::uintmax_t size = std::filesystem::file_size(path, ec);
  if(ec)
    return "its size cannot be determined (" + ec.message() + ")";
  if(size < 84)
    return head == "solid" ? std::string()
                           : "it is neither ASCII STL (no 'solid') nor binary STL (" +
                               std::to_string(size) + " bytes, shorter than the 84-byte header)";
  in.clear();
  in.seekg(80);
  unsigned char c[4] = {0, 0, 0, 0};
  in.read(reinterpret_cast<char*>(c), 4);
  const std::uintmax_t count = c[0] | (std::uintmax_t(c[1]) << 8) | (std::uintmax_t(c[2]) << 16) |
                               (std::uintmax_t(c[3]) << 24);
  if(size == 84 + 50 * count)
    return std::string(); // a consistent binary file
  if(head == "solid")
    return "it starts like ASCII STL but its facets cannot be parsed";
  return "as binary STL it announces " + plural(count, "facet", "facets") + " (" +
         std::to_string(84 + 50 * count) + " bytes) but has " + std::to_string(size) + " bytes";
}

/*! \brief Reads `path` as a polygon soup, telling a missing file, an unknown
 *  format, an empty file, a non-finite coordinate and an unparsable file apart. */
template <class PointRange, class PolygonRange>
void read_polygon_soup_checked(const std::string& path, PointRange& points,
                               PolygonRange& polygons)
{
  namespace fs = std::filesystem;
  const std::string label = surface_label(path);
  std::error_code ec;
  if(!fs::exists(path, ec))
    throw Input_error(Input_error_kind::missing_file, label + ": file does not exist");
  if(fs::is_directory(path, ec))
    throw Input_error(Input_error_kind::unreadable_file, label + " is a directory, not a file");

  const std::string ext = lower_extension(path);
  if(ext != ".off" && ext != ".obj" && ext != ".stl" && ext != ".ply")
    throw Input_error(Input_error_kind::unknown_format,
                      label + ": unknown format '" + ext +
                        "' (expected .off, .obj, .stl or .ply)");

  {
    std::ifstream in(path, std::ios::binary);
    if(!in)
      throw Input_error(Input_error_kind::unreadable_file,
                        label + ": file cannot be opened for reading");
    char c;
    bool blank = true;
    while(blank && in.get(c))
      blank = std::isspace(static_cast<unsigned char>(c)) != 0;
    if(blank)
      throw Input_error(Input_error_kind::empty_input, label + " is empty: the file has no content");
  }

  bool ok = false;
  std::string reader_says;
  {
    Stream_capture capture;
    try
    {
      if(ext == ".off")
        ok = CGAL::IO::read_OFF(path, points, polygons);
      else if(ext == ".obj") // verbose: its reasons land in the message
        ok = CGAL::IO::read_OBJ(path, points, polygons, CGAL::parameters::verbose(true));
      else if(ext == ".stl")
        ok = CGAL::IO::read_STL(path, points, polygons);
      else
        ok = CGAL::IO::read_PLY(path, points, polygons);
    }
    catch(const std::exception& e) // e.g. a bad_alloc from an absurd count in a header
    {
      ok = false;
      reader_says = e.what();
    }
    const std::string text = capture.error_text();
    if(!text.empty())
      reader_says += (reader_says.empty() ? "" : "; ") + text;
  }
  std::string format = ext.substr(1);
  std::transform(format.begin(), format.end(), format.begin(),
                 [](unsigned char c) { return char(std::toupper(c)); });

  if(!ok)
  {
    const std::string token = find_non_finite_token(path);
    if(!token.empty())
      throw Input_error(Input_error_kind::non_finite_coordinates,
                        label + " has a non-finite coordinate: " + token);
    const std::string why = (ext == ".off")   ? diagnose_off(path)
                            : (ext == ".stl") ? diagnose_stl(path)
                                              : std::string();
    throw Input_error(Input_error_kind::unreadable_file,
                      label + " is unreadable: it could not be parsed as " + format +
                        (why.empty() ? std::string() : ", " + why) +
                        (reader_says.empty() ? std::string()
                                             : " (CGAL reader: " + reader_says + ")"));
  }
  if(polygons.empty())
  {
    const std::string why = (ext == ".stl") ? diagnose_stl(path) : std::string();
    if(!why.empty())
      throw Input_error(Input_error_kind::unreadable_file, label + " is unreadable: " + why);
    throw Input_error(Input_error_kind::empty_input,
                      label + " is empty: it has no faces (" +
                        plural(points.size(), "vertex", "vertices") + ")");
  }
  check_polygon_indices(polygons, points.size(), label);
}

/// Counts the polygons that orient_polygon_soup() reverses.
struct Reversal_counter : CGAL::Polygon_mesh_processing::Default_orientation_visitor
{
  std::size_t* reversed;
  explicit Reversal_counter(std::size_t* r) : reversed(r) {}
  void polygon_orientation_reversed(std::size_t) { ++*reversed; }
};

/*! \brief Fills every hole of `sm`; records what it did in `report`. */
template <class TriangleMesh>
void fill_holes(TriangleMesh& sm, const std::string& label, Surface_input_report& report)
{
  namespace PMP = CGAL::Polygon_mesh_processing;
  using halfedge_descriptor = typename boost::graph_traits<TriangleMesh>::halfedge_descriptor;
  std::vector<halfedge_descriptor> cycles;
  PMP::extract_boundary_cycles(sm, std::back_inserter(cycles));
  std::size_t hole_number = 0;
  for(halfedge_descriptor h : cycles)
  {
    ++hole_number;
    std::size_t length = 0;
    for(halfedge_descriptor b : CGAL::halfedges_around_face(h, sm))
    {
      (void)b;
      ++length;
    }
    const std::size_t start = std::size_t(target(h, sm));
    std::vector<typename boost::graph_traits<TriangleMesh>::face_descriptor> new_faces;
    std::vector<typename boost::graph_traits<TriangleMesh>::vertex_descriptor> new_vertices;
    const bool faired = std::get<0>(PMP::triangulate_refine_and_fair_hole(
      sm, h, std::back_inserter(new_faces), std::back_inserter(new_vertices)));
    std::string how = "triangulated, refined and faired";
    if(new_faces.empty())
    {
      // no triangulation was found: retry on the whole space of triangulations
      PMP::triangulate_hole(sm, h, std::back_inserter(new_faces),
                            CGAL::parameters::use_delaunay_triangulation(false));
      how = "triangulated only (the refined and faired filling failed)";
      if(new_faces.empty())
        throw Input_error(Input_error_kind::not_closed,
                          label + " is not closed and hole " + std::to_string(hole_number) +
                            " (" + plural(length, "border edge", "border edges") +
                            ", at vertex " + std::to_string(start) + ") could not be filled");
    }
    else if(!faired)
      how = "triangulated and refined but not faired (fairing failed)";
    ++report.holes_filled;
    report.faces_added += new_faces.size();
    report.vertices_added += new_vertices.size();
    report.notices.push_back(label + ": repair filled hole " + std::to_string(hole_number) + " (" +
                             plural(length, "border edge", "border edges") + ", at vertex " +
                             std::to_string(start) + "), " + how + ": " +
                             plural(new_faces.size(), "face", "faces") + " and " +
                             plural(new_vertices.size(), "vertex", "vertices") + " added");
  }
}

/*! \brief All checks and fixes, on a polygon soup whose indices are valid.
 *  The order matters: later checks rely on earlier ones (e.g. points are
 *  compared only once they are known to be finite). */
template <class PointRange, class PolygonRange>
Surface_mesh_3 prepare_from_soup(PointRange& points, PolygonRange& polygons,
                                 const std::string& label, const Surface_input_options& options,
                                 Surface_input_report& report)
{
  namespace PMP = CGAL::Polygon_mesh_processing;
  if(polygons.empty())
    throw Input_error(Input_error_kind::empty_input, label + " is empty: it has no faces");
  check_finite_points(points, label);
  check_point_range(points, label);

  // STL repeats every vertex per facet; coincident vertices elsewhere are the
  // same kind of crack, so they are merged in every format.
  const std::size_t merged = PMP::merge_duplicate_points_in_polygon_soup(points, polygons);
  if(merged != 0)
    report.notices.push_back(label + ": merged " +
                             plural(merged, "duplicate vertex", "duplicate vertices") +
                             " (vertex indices in later messages refer to the merged list)");

  check_degenerate_polygons(points, polygons, label);
  const bool consistent = check_soup_manifold(polygons, label);

  const std::size_t isolated = PMP::remove_isolated_points_in_polygon_soup(points, polygons);
  if(isolated != 0)
    report.notices.push_back(label + ": removed " +
                             plural(isolated, "vertex", "vertices") + " used by no face");

  if(!consistent)
  {
    std::size_t reversed = 0;
    const bool oriented = PMP::orient_polygon_soup(
      points, polygons, CGAL::parameters::visitor(Reversal_counter(&reversed)));
    if(!oriented)
      throw Input_error(Input_error_kind::non_manifold,
                        label + " is non-manifold: its faces cannot be oriented consistently "
                                "(the surface is not orientable)");
    report.notices.push_back(label + ": reversed " + plural(reversed, "face", "faces") +
                             " whose orientation disagreed with their neighbours");
  }
  if(!PMP::is_polygon_soup_a_polygon_mesh(polygons))
    throw Input_error(Input_error_kind::non_manifold,
                      label + " is non-manifold: it cannot be turned into a polygon mesh");

  Surface_mesh_3 sm;
  PMP::polygon_soup_to_polygon_mesh(points, polygons, sm);

  if(!CGAL::is_triangle_mesh(sm))
  {
    std::size_t polys = 0;
    for(auto f : faces(sm))
      polys += (degree(f, sm) != 3);
    if(!PMP::triangulate_faces(sm))
      throw Input_error(Input_error_kind::degenerate_faces,
                        label + ": some of its " + plural(polys, "polygon", "polygons") +
                          " cannot be triangulated");
    report.polygons_triangulated = polys;
    report.notices.push_back(label + ": triangulated " +
                             plural(polys, "polygon", "polygons") + " with more than 3 vertices");
  }
  // triangulating a polygon may still produce a flat triangle (collinear corners)
  for(auto f : faces(sm))
    if(PMP::is_degenerate_triangle_face(f, sm))
    {
      std::ostringstream os;
      os << label << " has a degenerate (zero-area) face " << std::size_t(f) << " (vertices";
      const char* sep = " ";
      for(auto v : CGAL::vertices_around_face(halfedge(f, sm), sm))
      {
        os << sep << std::size_t(v);
        sep = ", ";
      }
      os << ") after triangulating its polygons";
      throw Input_error(Input_error_kind::degenerate_faces, os.str());
    }

  if(!CGAL::is_closed(sm))
  {
    const Border_summary border = border_summary(sm);
    if(!options.repair)
      throw Input_error(Input_error_kind::not_closed,
                        label + " is not closed: " + describe_border(border) +
                          "; use repair to fill the holes");
    fill_holes(sm, label, report);
    if(!CGAL::is_closed(sm))
      throw Input_error(Input_error_kind::not_closed,
                        label + " is still not closed after repair: " +
                          describe_border(border_summary(sm)));
  }

  std::vector<std::size_t> component(num_faces(sm));
  const std::size_t nb_components = PMP::connected_components(
    sm, CGAL::make_property_map(component));
  check_self_intersections(sm, component, label + (report.holes_filled != 0 ? " (after repair)" : ""));

  // Orientation per component by its nesting depth: a shell at an even depth
  // bounds the solid from outside (normals out), one at an odd depth bounds
  // a cavity (normals into the cavity), so that the solid is on the inner
  // side of every facet: a hollow organ, a void in a bone, an island in it.
  std::vector<bool> outward, wanted;
  std::vector<std::size_t> levels(nb_components, 0);
  if(nb_components == 1)
    outward.push_back(PMP::is_outward_oriented(sm));
  else
  {
    std::vector<std::size_t> volume(num_faces(sm));
    PMP::volume_connected_components(
      sm, CGAL::make_property_map(volume),
      CGAL::parameters::face_connected_component_map(CGAL::make_property_map(component))
        .nesting_levels(std::ref(levels))
        .is_cc_outward_oriented(std::ref(outward)));
  }
  std::size_t nested = 0;
  for(std::size_t c = 0; c < nb_components; ++c)
  {
    wanted.push_back(levels[c] % 2 == 0);
    nested += levels[c] != 0;
  }
  report.nested_components = nested;
  std::vector<Surface_mesh_3::Face_index> to_reverse;
  std::size_t flipped_components = 0, flipped_inner = 0;
  for(std::size_t c = 0; c < nb_components; ++c)
    if(outward[c] != wanted[c])
    {
      ++flipped_components;
      flipped_inner += levels[c] != 0;
    }
  if(nested != 0)
    report.notices.push_back(label + ": " + plural(nested, "component lies", "components lie") +
                             " inside another (a cavity, or a solid in one): meshed as the solid between the shells");
  if(flipped_components != 0)
  {
    for(auto f : faces(sm))
      if(outward[component[std::size_t(f)]] != wanted[component[std::size_t(f)]])
        to_reverse.push_back(f);
    PMP::reverse_face_orientations(to_reverse, sm);
    report.orientation_flipped = true;
    std::string what;
    if(nb_components == 1)
      what = "the surface was oriented inward";
    else
    {
      what = plural(flipped_components, "component was", "components were") +
             (flipped_inner == 0 ? std::string(" oriented inward")
                                 : " oriented against its nesting (" +
                                     plural(flipped_inner, "inner shell faces", "inner shells face") +
                                     " into its cavity)");
    }
    report.notices.push_back(label + ": " + what + "; reversed " + plural(to_reverse.size(), "face", "faces"));
  }
  return sm;
}

} // namespace internal

/*! \brief Checks `sm` in place and makes it ready for meshing: merges
 *  duplicate vertices, drops isolated ones, triangulates polygons, fills holes
 *  if `options.repair`, and reverses the components oriented against their
 *  nesting (outward; a cavity's shell into it); each change is written
 *  to `report` (reset first) when it is not null.
 *  \throws Input_error naming the first problem found: empty, non-finite,
 *  degenerate faces, non-manifold, not closed, self-intersecting, overlapping
 *  components. */
template <class SurfaceMesh>
void check_and_prepare_surface(SurfaceMesh& sm, const Surface_input_options& options = {},
                               Surface_input_report* report = nullptr,
                               const std::string& name = "input")
{
  // A template only so that including this header instantiates nothing.
  static_assert(std::is_same<SurfaceMesh, Surface_mesh_3>::value, "check_and_prepare_surface() takes a Surface_mesh_3");
  Surface_input_report local;
  Surface_input_report& r = report ? *report : local;
  r = Surface_input_report{};
  sm.collect_garbage(); // so that vertex and face indices are 0..n-1
  std::vector<Surface_kernel::Point_3> points;
  std::vector<std::vector<std::size_t>> polygons;
  CGAL::Polygon_mesh_processing::polygon_mesh_to_polygon_soup(sm, points, polygons);
  sm = internal::prepare_from_soup(points, polygons, internal::surface_label(name), options, r);
}

/*! \brief Reads a surface from an OFF, OBJ, STL (ASCII or binary) or PLY
 *  (ASCII or binary) file, chosen by extension, and checks it as
 *  `check_and_prepare_surface()` does.
 *  \throws Input_error: `missing_file`, `unknown_format`, `empty_input`,
 *  `unreadable_file`, `non_finite_coordinates`, then the kinds of the checks. */
template <class SurfaceMesh = Surface_mesh_3>
SurfaceMesh read_surface(const std::string& path, const Surface_input_options& options = {},
                         Surface_input_report* report = nullptr)
{
  // A template only so that including this header instantiates nothing.
  static_assert(std::is_same<SurfaceMesh, Surface_mesh_3>::value, "read_surface() takes a Surface_mesh_3");
  Surface_input_report local;
  Surface_input_report& r = report ? *report : local;
  r = Surface_input_report{};
  std::vector<Surface_kernel::Point_3> points;
  std::vector<std::vector<std::size_t>> polygons;
  internal::read_polygon_soup_checked(path, points, polygons);
  return internal::prepare_from_soup(points, polygons, internal::surface_label(path), options, r);
}

/*! \brief Copies any CGAL `FaceGraph` (e.g. `CGAL::Polyhedron_3`, or a
 *  `Surface_mesh` of another kernel) into a `Surface_mesh_3` and checks it as
 *  `check_and_prepare_surface()` does.
 *  \throws Input_error as `check_and_prepare_surface()`. */
template <class FaceGraph>
Surface_mesh_3 prepare_surface(const FaceGraph& face_graph, const Surface_input_options& options = {},
                               Surface_input_report* report = nullptr)
{
  Surface_mesh_3 sm;
  CGAL::copy_face_graph(face_graph, sm);
  check_and_prepare_surface(sm, options, report);
  return sm;
}

} // namespace RevisedDelaunay

#endif // REVISED_DELAUNAY_READ_SURFACE_H
