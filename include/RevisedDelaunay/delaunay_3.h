// Delaunay_3: the Bowyer-Watson insertion core of the revised Delaunay mesher
// (paper §3.3, §3.5, §3.7), on flat arrays, with policies for predicates,
// location and the cavity (Delaunay core) check.
#ifndef REVISED_DELAUNAY_DELAUNAY_3_H
#define REVISED_DELAUNAY_DELAUNAY_3_H

#include <RevisedDelaunay/Delaunay_policies.h>
#include <RevisedDelaunay/Errors.h>
#include <RevisedDelaunay/Tetrahedral_mesh_3.h>
#include <RevisedDelaunay/internal/delaunay/Tet_store.h>
#include <RevisedDelaunay/internal/space_disassembling/cube_split.h>
#include <RevisedDelaunay/internal/delaunay/delaunay_predicates.h>
#include <RevisedDelaunay/internal/delaunay/disarrangement.h>

#include <CGAL/Bbox_3.h>
#include <CGAL/Default.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Real_timer.h>
#include <CGAL/Spatial_sort_traits_adapter_3.h>
#include <CGAL/property_map.h>
#include <CGAL/spatial_sort.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

namespace RevisedDelaunay {

/// Outcome of inserting one point.
enum class Insert_status
{
  inserted,       ///< the point is a vertex of the triangulation now
  duplicate,      ///< equal to an existing vertex: not inserted again
  outside,        ///< not strictly inside the bounding cube
  not_located,    ///< no tet containing it was found (inexact predicates)
  invalid_cavity, ///< the core is not a topological ball (inexact predicates)
  empty_cavity    ///< the visibility check removed the whole core
};

inline const char* to_string(Insert_status s)
{
  switch(s)
  {
  case Insert_status::inserted: return "inserted";
  case Insert_status::duplicate: return "duplicate";
  case Insert_status::outside: return "outside";
  case Insert_status::not_located: return "not_located";
  case Insert_status::invalid_cavity: return "invalid_cavity";
  case Insert_status::empty_cavity: return "empty_cavity";
  }
  return "unknown";
}

/// Result of `Delaunay_3::insert_point()`.
struct Insert_result
{
  Insert_status status;
  /// the new vertex, the existing one for a duplicate, else `no_index`
  Index vertex;
};

/*!
 * \brief Counters and timings accumulated over the life of a `Delaunay_3`.
 */
struct Delaunay_statistics
{
  std::size_t points_inserted = 0;
  std::size_t points_skipped = 0; ///< outside + failed (duplicates are counted apart)
  std::size_t points_outside = 0;
  std::size_t points_duplicate = 0;
  std::size_t points_failed = 0; ///< not_located + invalid_cavity + empty_cavity
  std::size_t points_reinserted = 0;
  std::size_t location_failures = 0;
  std::size_t invalid_cavities = 0;
  std::size_t empty_cavities = 0;
  std::size_t vertices_lost = 0; ///< vertices swallowed by a core (events)
  std::size_t cavities = 0;
  std::size_t cavity_cells = 0; ///< sum over cavities of their cells
  std::size_t max_cavity_cells = 0;
  std::size_t visibility_repairs = 0; ///< cells removed from cores by the check
  std::size_t repaired_cavities = 0;  ///< cores that lost at least one cell
  std::size_t walks = 0;
  std::size_t walk_steps = 0;
  std::size_t walk_fallbacks = 0; ///< walks that gave up and scanned all tets
  std::size_t location_tests = 0; ///< cells a location policy tested directly (the grid's buckets)
  std::size_t flat_or_inverted_created = 0; ///< new tets not positive (exact check)
  Predicate_counters predicates;
  double time_disarrange = 0, time_sort = 0, time_insert = 0, time_reinsert = 0;

  double mean_cavity_cells() const
  {
    return cavities ? static_cast<double>(cavity_cells) / static_cast<double>(cavities) : 0.0;
  }
};

/*!
 * \brief What one call of `Delaunay_3::insert()` did, point by point.
 * Indices are positions in the range given to `insert()`.
 */
struct Insert_report
{
  std::size_t inserted = 0, outside = 0, duplicates = 0, failed = 0, reinserted = 0;
  std::vector<std::pair<Index, Index>> duplicate_of; ///< (input index, vertex it equals)
  std::vector<Index> outside_points;
  std::vector<Index> failed_points;
  /// input indices of vertices lost by a core and still not re-inserted (§3.8)
  std::vector<Index> lost_points;
};

/*!
 * \ingroup PkgRevisedDelaunay
 * \brief Incremental Delaunay tetrahedralization inside a bounding cube.
 *
 * The initial mesh (§3.3) is the bounding cube of the circumsphere of the
 * domain's box, split into 5 tets; its 8 corners are vertices 0..7
 * (`is_corner()`). Points are then inserted by Bowyer-Watson (§3.7): locate,
 * grow the core across faces while the circumsphere strictly contains P,
 * check it, join P to its boundary.
 *
 * \tparam GT kernel with `Point_3` (coordinates convertible to double);
 *         EPICK by default.
 * \tparam PredicatePolicy `Exact_predicates` (default) or `Inexact_predicates`.
 * \tparam LocationPolicy `Walk_location` (default) or `Grid_location`.
 * \tparam CavityPolicy `Visibility_check` or `No_visibility_check`; the
 *         default is the check with inexact predicates and none with exact
 *         ones (where the core is provably star-shaped).
 *
 * Cells are positively oriented (`CGAL::orientation == POSITIVE`); facet `i`
 * of a cell is opposite its vertex `i`, as in `Tetrahedral_mesh_3`.
 */
template <class GT = CGAL::Exact_predicates_inexact_constructions_kernel,
          class PredicatePolicy = CGAL::Default, class LocationPolicy = CGAL::Default,
          class CavityPolicy = CGAL::Default>
class Delaunay_3
{
public:
  using Geom_traits = GT;
  using Point_3 = typename GT::Point_3;
  using Predicate_policy = typename CGAL::Default::Get<PredicatePolicy, Exact_predicates>::type;
  using Location_policy = typename CGAL::Default::Get<LocationPolicy, Walk_location>::type;
  using Cavity_policy = typename CGAL::Default::Get<
      CavityPolicy,
      std::conditional_t<Predicate_policy::is_exact, No_visibility_check, Visibility_check>>::type;
  using Location_locator = typename Location_policy::template Locator<Delaunay_3>;

  static constexpr Index number_of_corners = 8;

  /*!
   * Builds the initial mesh for points in `domain`. The cube is the bounding
   * cube of the circumsphere of `domain`, its half side enlarged by the
   * relative `margin` so that points on the box are strictly inside.
   * \throws Input_error if `domain` is empty or not finite.
   */
  explicit Delaunay_3(const CGAL::Bbox_3& domain, double margin = 1e-3,
                      const Predicate_policy& predicates = Predicate_policy(), const GT& traits = GT())
    : m_traits(traits), m_pred(predicates)
  {
    init(domain, margin);
  }

  /// Same, with the bounding box of `points` as domain.
  explicit Delaunay_3(const std::vector<Point_3>& points, double margin = 1e-3,
                      const Predicate_policy& predicates = Predicate_policy(), const GT& traits = GT())
    : m_traits(traits), m_pred(predicates)
  {
    init(bbox_of(points), margin);
  }

  static CGAL::Bbox_3 bbox_of(const std::vector<Point_3>& points)
  {
    CGAL::Bbox_3 b; // empty box
    for(const Point_3& p : points)
      b += p.bbox();
    return b;
  }

  /// Insert in BRIO/Hilbert order (default) or in the given order.
  void set_spatial_sort(bool on) { m_spatial_sort = on; }
  /// Re-insert vertices lost by a core at the end of `insert()` (default on).
  void set_reinsert_lost(bool on) { m_reinsert_lost = on; }

  /*!
   * Inserts `points`. If `jitter.magnitude > 0`, the points marked in
   * `movable` (all of them when `movable` is null) are first moved by the
   * seeded disarrangement (§3.5); the others are never moved. Points not
   * strictly inside the cube are skipped and reported; duplicates are
   * reported with the vertex they equal.
   * \throws Input_error for non-finite coordinates or a `movable` of the
   *         wrong size.
   */
  Insert_report insert(const std::vector<Point_3>& points, const std::vector<bool>* movable = nullptr,
                       const Disarrangement_options& jitter = Disarrangement_options())
  {
    Insert_report report;
    if(movable != nullptr && movable->size() != points.size())
      throw Input_error(Input_error_kind::invalid_parameter,
                        "Delaunay_3::insert: movable has " + std::to_string(movable->size()) +
                            " flags for " + std::to_string(points.size()) + " points");
    if(!(jitter.magnitude >= 0.0) || !std::isfinite(jitter.magnitude))
      throw Input_error(Input_error_kind::invalid_parameter,
                        "Delaunay_3::insert: jitter magnitude must be finite and >= 0");
    for(std::size_t i = 0; i < points.size(); ++i)
      if(!is_finite(points[i]))
        throw Input_error(Input_error_kind::non_finite_coordinates,
                          "Delaunay_3::insert: point " + std::to_string(i) + " is not finite");

    CGAL::Real_timer timer;
    timer.start();
    std::vector<Point_3> moved;
    const std::vector<Point_3>* pts = &points;
    if(jitter.magnitude > 0.0 && !points.empty())
    {
      moved = disarrange(points, movable, jitter);
      pts = &moved;
    }
    m_stats.time_disarrange += timer.time();

    timer.reset();
    // The points travel with their indices: sorting and then inserting them
    // in place reads them sequentially, instead of one cache miss per
    // comparison through an index (the permutation is the same).
    using Point_and_index = std::pair<Point_3, std::size_t>;
    std::vector<Point_and_index> order;
    order.reserve(pts->size());
    for(std::size_t i = 0; i < pts->size(); ++i)
    {
      if(inside_cube((*pts)[i]))
        order.emplace_back((*pts)[i], i);
      else
      {
        ++report.outside;
        report.outside_points.push_back(static_cast<Index>(i));
        ++m_stats.points_outside;
        ++m_stats.points_skipped;
      }
    }
    if(m_spatial_sort && order.size() > 1)
    {
      using Pmap = CGAL::First_of_pair_property_map<Point_and_index>;
      using Traits = CGAL::Spatial_sort_traits_adapter_3<GT, Pmap>;
      CGAL::spatial_sort(order.begin(), order.end(), Traits(Pmap()));
    }
    m_stats.time_sort += timer.time();

    timer.reset();
    reserve(m_points.size() + order.size());
    m_locator.expect(*this, m_points.size() + order.size());
    for(const Point_and_index& pi : order)
    {
      const std::size_t i = pi.second;
      const Insert_result r = insert_inside(pi.first, static_cast<Index>(i));
      switch(r.status)
      {
      case Insert_status::inserted: ++report.inserted; break;
      case Insert_status::duplicate:
        ++report.duplicates;
        report.duplicate_of.emplace_back(static_cast<Index>(i), r.vertex);
        break;
      default:
        ++report.failed;
        report.failed_points.push_back(static_cast<Index>(i));
        break;
      }
    }
    m_stats.time_insert += timer.time();

    if(m_reinsert_lost && !m_lost.empty())
      report.reinserted = reinsert_lost_vertices();
    for(Index v : m_lost)
      report.lost_points.push_back(m_input[v]);
    return report;
  }

  /*!
   * Inserts one point (for later insertions, e.g. re-inserting boundary
   * points, §3.8). `input_index` is stored as the vertex's input index.
   */
  Insert_result insert_point(const Point_3& p, Index input_index = no_index)
  {
    if(!is_finite(p))
      throw Input_error(Input_error_kind::non_finite_coordinates,
                        "Delaunay_3::insert_point: point is not finite");
    if(!inside_cube(p))
    {
      ++m_stats.points_outside;
      ++m_stats.points_skipped;
      return {Insert_status::outside, no_index};
    }
    return insert_inside(p, input_index);
  }

  /*!
   * Tries to insert again every vertex lost by a core (same vertex index).
   * Returns how many came back; the others stay in `lost_vertices()`.
   */
  std::size_t reinsert_lost_vertices()
  {
    CGAL::Real_timer timer;
    timer.start();
    std::size_t back = 0;
    for(int round = 0; round < 3 && !m_lost.empty(); ++round)
    {
      std::vector<Index> todo;
      todo.swap(m_lost);
      for(Index v : todo)
      {
        Index existing = no_index;
        if(insert_vertex(v, existing) == Insert_status::inserted)
          ++back;
        else
          m_lost.push_back(v);
      }
    }
    m_stats.points_reinserted += back;
    m_stats.time_reinsert += timer.time();
    return back;
  }

  // --- access -----------------------------------------------------------------

  /// Vertices, the 8 corners and any lost vertex included.
  std::size_t number_of_vertices() const { return m_points.size(); }
  /// Living cells.
  std::size_t number_of_cells() const { return m_tets.alive; }
  /// Cell indices range over [0, cell_capacity()); some may be free.
  std::size_t cell_capacity() const { return m_tets.capacity(); }
  bool is_cell(Index c) const { return m_tets.is_alive(c); }
  Index vertex(Index c, int i) const { return m_tets.vert(c, i); }
  Index neighbor(Index c, int i) const { return m_tets.nbr(c, i); }
  const Point_3& point(Index v) const { return m_points[v]; }
  /// The index in the inserted range of vertex `v`, `no_index` for corners.
  Index input_index(Index v) const { return m_input[v]; }
  bool is_corner(Index v) const { return v < number_of_corners; }
  /// Vertices swallowed by a core and not re-inserted (§3.8).
  const std::vector<Index>& lost_vertices() const { return m_lost; }
  const Delaunay_statistics& statistics() const { return m_stats; }
  /// The bounding cube of the initial mesh.
  CGAL::Bbox_3 cube() const
  {
    return CGAL::Bbox_3(m_cube_min[0], m_cube_min[1], m_cube_min[2], m_cube_min[0] + m_cube_size,
                        m_cube_min[1] + m_cube_size, m_cube_min[2] + m_cube_size);
  }
  const Predicate_policy& predicates() const { return m_pred; }
  /// The traits object every predicate goes through.
  const GT& geom_traits() const { return m_traits; }

  /// Bytes held by the core's arrays (capacities), scratch buffers included.
  std::size_t memory_bytes() const
  {
    return m_tets.memory_bytes() + m_points.capacity() * sizeof(Point_3) +
           m_input.capacity() * sizeof(Index) + m_vstamp.capacity() * sizeof(std::uint32_t) +
           m_locator.memory_bytes() + m_hash.capacity() * sizeof(Hash_entry) +
           (m_stack.capacity() + m_cavity.capacity() + m_new_v.capacity() + m_new_n.capacity() +
            m_outer_j.capacity() + m_id_of.capacity()) * sizeof(Index) +
           m_boundary.capacity() * sizeof(Facet);
  }

  /*!
   * The triangulation as a `Tetrahedral_mesh_3`: unreferenced vertices are
   * dropped (their order is kept), `input_vertex` holds the input index, and
   * adjacency is rebuilt. With `drop_corner_tets`, the cells touching a
   * corner are left out.
   */
  Tetrahedral_mesh_3<GT> to_mesh(bool drop_corner_tets) const
  {
    Tetrahedral_mesh_3<GT> mesh;
    std::vector<Index> new_id(m_points.size(), no_index);
    auto keep = [&](Index c) {
      if(!m_tets.is_alive(c))
        return false;
      if(drop_corner_tets)
        for(int i = 0; i < 4; ++i)
          if(is_corner(vertex(c, i)))
            return false;
      return true;
    };
    for(Index c = 0; c < m_tets.capacity(); ++c)
      if(keep(c))
        for(int i = 0; i < 4; ++i)
          new_id[vertex(c, i)] = 0;
    for(Index v = 0; v < m_points.size(); ++v)
      if(new_id[v] == 0)
      {
        new_id[v] = static_cast<Index>(mesh.points.size());
        mesh.points.push_back(m_points[v]);
        mesh.input_vertex.push_back(m_input[v]);
      }
    for(Index c = 0; c < m_tets.capacity(); ++c)
      if(keep(c))
        mesh.cells.push_back({new_id[vertex(c, 0)], new_id[vertex(c, 1)], new_id[vertex(c, 2)],
                              new_id[vertex(c, 3)]});
    mesh.update_adjacency();
    return mesh;
  }

private:
  struct Facet
  {
    Index cell;
    int index;
  };
  struct Hash_entry
  {
    std::uint64_t key;
    Index value; // (local new tet << 2) | local facet, or matched
    std::uint32_t stamp;
  };
  static constexpr Index matched = 0xFFFFFFFFu;

  static bool is_finite(const Point_3& p)
  {
    return std::isfinite(CGAL::to_double(p.x())) && std::isfinite(CGAL::to_double(p.y())) &&
           std::isfinite(CGAL::to_double(p.z()));
  }

  bool inside_cube(const Point_3& p) const
  {
    const double c[3] = {CGAL::to_double(p.x()), CGAL::to_double(p.y()), CGAL::to_double(p.z())};
    for(int a = 0; a < 3; ++a)
      if(!(c[a] > m_cube_min[a] && c[a] < m_cube_max[a]))
        return false;
    return true;
  }

  void init(const CGAL::Bbox_3& box, double margin)
  {
    if(!(box.xmin() <= box.xmax() && box.ymin() <= box.ymax() && box.zmin() <= box.zmax()))
      throw Input_error(Input_error_kind::empty_input, "Delaunay_3: the domain box is empty");
    for(int a = 0; a < 3; ++a)
      if(!std::isfinite(box.min(a)) || !std::isfinite(box.max(a)))
        throw Input_error(Input_error_kind::non_finite_coordinates,
                          "Delaunay_3: the domain box is not finite");
    for(int a = 0; a < 3; ++a)
      if(std::abs(box.min(a)) > max_coordinate || std::abs(box.max(a)) > max_coordinate)
        throw Input_error(Input_error_kind::coordinates_out_of_range,
                          "Delaunay_3: a coordinate exceeds the supported magnitude " + std::to_string(max_coordinate) +
                              "; scale the points into the range");
    if(!(margin >= 0.0) || !std::isfinite(margin))
      throw Input_error(Input_error_kind::invalid_parameter, "Delaunay_3: margin must be >= 0");
    // §3.3: circumsphere of the box, then its bounding cube.
    double center[3], r2 = 0;
    for(int a = 0; a < 3; ++a)
    {
      center[a] = 0.5 * (box.min(a) + box.max(a));
      const double h = 0.5 * (box.max(a) - box.min(a));
      r2 += h * h;
    }
    double r = std::sqrt(r2);
    double scale = std::max({std::fabs(center[0]), std::fabs(center[1]), std::fabs(center[2])});
    if(!(r > 1e-12 * scale) || r == 0.0) // one point (or nearly): any cube around it will do
      r = std::max(1.0, scale * 1e-6);
    r *= 1.0 + std::max(margin, 1e-9);
    m_cube_size = 2 * r;
    for(int a = 0; a < 3; ++a)
    {
      m_cube_min[a] = center[a] - r;
      m_cube_max[a] = center[a] + r;
    }
    // Every vertex lies in the closed cube: coordinate differences are at most
    // its side, which lets an exact policy use a static filter.
    set_extent(m_pred, std::max({m_cube_max[0] - m_cube_min[0], m_cube_max[1] - m_cube_min[1],
                                 m_cube_max[2] - m_cube_min[2]}),
               0);
    for(int c = 0; c < 8; ++c)
    {
      m_points.emplace_back(internal::cube_corner_offset(c, 0) ? m_cube_max[0] : m_cube_min[0],
                            internal::cube_corner_offset(c, 1) ? m_cube_max[1] : m_cube_min[1],
                            internal::cube_corner_offset(c, 2) ? m_cube_max[2] : m_cube_min[2]);
      m_input.push_back(no_index);
      m_vstamp.push_back(0);
    }
    const auto tets = internal::cube_five_tets(false);
    for(const auto& t : tets)
    {
      const Index c = m_tets.create();
      for(int i = 0; i < 4; ++i)
      {
        m_tets.vert(c, i) = static_cast<Index>(t[i]);
        m_tets.nbr(c, i) = no_index;
      }
    }
    // Adjacency of the 5 tets by brute force on sorted facet triples.
    for(Index a = 0; a < 5; ++a)
      for(int i = 0; i < 4; ++i)
        for(Index b = 0; b < 5; ++b)
          for(int j = 0; j < 4; ++j)
            if(a != b && facet_key(a, i) == facet_key(b, j))
              m_tets.nbr(a, i) = b;
    m_hint = 0;
    m_locator.reset(*this);
  }

  // Policies with a static filter get the coordinate extent; others nothing.
  template <class Pr>
  static auto set_extent(Pr& pred, double extent, int) -> decltype(pred.set_coordinate_extent(extent))
  {
    return pred.set_coordinate_extent(extent);
  }
  template <class Pr>
  static void set_extent(Pr&, double, long)
  {
  }

  std::array<Index, 3> facet_key(Index c, int i) const
  {
    std::array<Index, 3> k{vertex(c, (i + 1) & 3), vertex(c, (i + 2) & 3), vertex(c, (i + 3) & 3)};
    std::sort(k.begin(), k.end());
    return k;
  }

  void reserve(std::size_t vertices)
  {
    m_points.reserve(vertices);
    m_input.reserve(vertices);
    m_vstamp.reserve(vertices);
    // about 6.5 tets per vertex for random points
    m_tets.reserve(7 * vertices);
  }

  std::vector<Point_3> disarrange(const std::vector<Point_3>& points, const std::vector<bool>* movable,
                                  const Disarrangement_options& jitter) const
  {
    return Uniform_disarrangement(jitter.magnitude, jitter.seed)(points, movable);
  }

  // --- location --------------------------------------------------------------

  std::uint32_t small_random()
  {
    // xorshift32: cheap, deterministic face order for the walk
    m_rng ^= m_rng << 13;
    m_rng ^= m_rng >> 17;
    m_rng ^= m_rng << 5;
    return m_rng;
  }

  const Point_3& pt(Index c, int i) const { return m_points[m_tets.vert(c, i)]; }

  /// Orientation of cell `c` with its vertex `i` replaced by `p`.
  CGAL::Orientation orientation_with(Index c, int i, const Point_3& p)
  {
    const Point_3* q[4] = {&pt(c, 0), &pt(c, 1), &pt(c, 2), &pt(c, 3)};
    q[i] = &p;
    return m_pred.orientation(m_traits, *q[0], *q[1], *q[2], *q[3], m_stats.predicates);
  }

  // The paper's containment test (§3.7): the four tets joining P to the faces
  // of c have volumes summing to c's volume iff P is in c. Returns the relative
  // excess of the sum, and the face to leave through in `exit` (-1 if none).
  double volume_excess(Index c, const Point_3& p, int& exit)
  {
    const double vol = internal::orientation_det(pt(c, 0), pt(c, 1), pt(c, 2), pt(c, 3));
    double sum = 0;
    exit = -1;
    const int r = static_cast<int>(small_random() & 3);
    for(int k = 0; k < 4; ++k)
    {
      const int i = (r + k) & 3;
      const Point_3* q[4] = {&pt(c, 0), &pt(c, 1), &pt(c, 2), &pt(c, 3)};
      q[i] = &p;
      const double d = internal::orientation_det(*q[0], *q[1], *q[2], *q[3]);
      sum += std::fabs(d);
      if(d < 0 && exit < 0)
        exit = i;
    }
    m_stats.predicates.orientation_calls += 5;
    const double av = std::fabs(vol);
    return av > 0 ? (sum - av) / av : (sum > 0 ? 1e300 : 0.0);
  }

  static constexpr double containment_tolerance = 1e-10;

  Index locate(const Point_3& p)
  {
    ++m_stats.walks;
    return m_locator.locate(*this, p);
  }

public:
  // --- the tools of a location policy (Delaunay_policies.h) -------------------

  /// The last cell created: where a walk starts by default.
  Index hint() const { return m_hint; }
  double cube_min(int axis) const { return m_cube_min[axis]; }
  double cube_size() const { return m_cube_size; }
  const Location_locator& locator() const { return m_locator; }

  /*!
   * What a cavity policy sees of the core being inserted (Delaunay_policies.h,
   * `Visibility_check`): the boundary faces of the cavity, whether the point
   * strictly sees one from inside, and removing the cell behind a face.
   */
  class Cavity_view
  {
  public:
    Cavity_view(Delaunay_3& core, std::uint32_t in, std::uint32_t out) : m_core(core), m_in(in), m_out(out) {}
    std::size_t number_of_faces() const { return m_core.m_boundary.size(); }
    /// Whether the cell of boundary face `k` is still in the cavity.
    bool holds(std::size_t k) const { return m_core.m_tets.stamp[m_core.m_boundary[k].cell] == m_in; }
    /// Whether `p` is strictly on the inner side of boundary face `k`.
    bool sees(std::size_t k, const Point_3& p)
    {
      const Facet& f = m_core.m_boundary[k];
      return m_core.orientation_with(f.cell, f.index, p) == CGAL::POSITIVE;
    }
    /// Takes the cell of boundary face `k` out of the cavity (counted as a repair).
    void remove(std::size_t k)
    {
      m_core.m_tets.stamp[m_core.m_boundary[k].cell] = m_out;
      ++m_core.m_stats.visibility_repairs;
    }
    /// After removals: the cavity without the removed cells and its new
    /// boundary; false if nothing is left.
    bool update(bool first_repair)
    {
      auto& cavity = m_core.m_cavity;
      const std::uint32_t in = m_in;
      cavity.erase(std::remove_if(cavity.begin(), cavity.end(), [&](Index c) { return m_core.m_tets.stamp[c] != in; }),
                   cavity.end());
      m_core.m_stats.repaired_cavities += first_repair;
      if(cavity.empty())
        return false;
      m_core.collect_boundary();
      return true;
    }

  private:
    Delaunay_3& m_core;
    std::uint32_t m_in, m_out;
  };

  /*!
   * Whether living cell `c` holds `p`: the exact test (no face sees `p` on
   * its outer side) with exact predicates, the paper's volume-sum test
   * otherwise. Counted as a location test.
   */
  bool cell_contains(Index c, const Point_3& p)
  {
    ++m_stats.location_tests;
    if(!m_tets.is_alive(c))
      return false;
    if(Predicate_policy::is_exact)
    {
      for(int i = 0; i < 4; ++i)
        if(orientation_with(c, i, p) == CGAL::NEGATIVE)
          return false;
      return true;
    }
    int exit;
    return volume_excess(c, p, exit) <= containment_tolerance;
  }

  /*!
   * The cell holding `p`, by a walk from `start` (any living cell if it is
   * not one); a walk that does not end tests every cell (`scan`).
   */
  Index walk(Index start, const Point_3& p)
  {
    if(!m_tets.is_alive(start))
      start = no_index;
    if(start == no_index)
      for(Index c = 0; c < m_tets.capacity() && start == no_index; ++c)
        if(m_tets.is_alive(c))
          start = c;
    // The cap is 256 + 32 * cbrt(tets); the cube root is only computed for the
    // rare walks that get that far (it showed in profiles).
    std::size_t max_steps = 256;
    Index c = start, prev = no_index;
    for(std::size_t step = 0; step < max_steps; ++step)
    {
      if(step == 255)
        max_steps = 256 + static_cast<std::size_t>(32.0 * std::cbrt(static_cast<double>(m_tets.alive)));
      ++m_stats.walk_steps;
      int exit = -1;
      if(Predicate_policy::is_exact)
      {
        const int r = static_cast<int>(small_random() & 3);
        for(int k = 0; k < 4 && exit < 0; ++k)
        {
          const int i = (r + k) & 3;
          // The face we came through is known to be seen from the right side.
          if(m_tets.nbr(c, i) == prev && prev != no_index)
            continue;
          if(orientation_with(c, i, p) == CGAL::NEGATIVE)
            exit = i;
        }
        if(exit < 0)
          return c;
      }
      else
      {
        if(volume_excess(c, p, exit) <= containment_tolerance)
          return c;
        if(exit < 0)
          break; // a flat or inverted tet: the walk cannot decide
      }
      const Index next = m_tets.nbr(c, exit);
      if(next == no_index)
        break; // P outside the hull: only with inexact arithmetic
      prev = c;
      c = next;
    }
    return scan(p);
  }

private:
  // Fallback of a walk that did not end: test every tet.
  Index scan(const Point_3& p)
  {
    ++m_stats.walk_fallbacks;
    Index best = no_index;
    double best_excess = 1e-8;
    for(Index c = 0; c < m_tets.capacity(); ++c)
    {
      if(!m_tets.is_alive(c))
        continue;
      if(Predicate_policy::is_exact)
      {
        bool inside = true;
        for(int i = 0; i < 4 && inside; ++i)
          inside = orientation_with(c, i, p) != CGAL::NEGATIVE;
        if(inside)
          return c;
      }
      else
      {
        int exit;
        const double e = volume_excess(c, p, exit);
        if(e <= containment_tolerance)
          return c;
        if(e < best_excess)
        {
          best_excess = e;
          best = c;
        }
      }
    }
    return best;
  }

  // --- insertion -------------------------------------------------------------

  void next_stamp()
  {
    if(m_stamp >= 0xFFFFFFF0u)
    {
      for(std::uint32_t& s : m_tets.stamp)
        if(s != internal::Tet_store::dead)
          s = 0;
      std::fill(m_vstamp.begin(), m_vstamp.end(), 0u);
      m_stamp = 0;
    }
    m_stamp += 2;
  }

  bool in_conflict(Index c, const Point_3& p)
  {
    return m_pred.side_of_oriented_sphere(m_traits, pt(c, 0), pt(c, 1), pt(c, 2), pt(c, 3), p,
                                          m_stats.predicates) == CGAL::ON_POSITIVE_SIDE;
  }

  Insert_result insert_inside(const Point_3& p, Index input_index)
  {
    const Index v = static_cast<Index>(m_points.size());
    m_points.push_back(p);
    m_input.push_back(input_index);
    m_vstamp.push_back(0);
    Index existing = no_index;
    const Insert_status s = insert_vertex(v, existing);
    if(s == Insert_status::inserted)
    {
      ++m_stats.points_inserted;
      return {s, v};
    }
    m_points.pop_back();
    m_input.pop_back();
    m_vstamp.pop_back();
    if(s == Insert_status::duplicate)
    {
      ++m_stats.points_duplicate;
      return {s, existing};
    }
    ++m_stats.points_failed;
    ++m_stats.points_skipped;
    return {s, no_index};
  }

  void collect_boundary()
  {
    const std::uint32_t in = m_stamp;
    m_boundary.clear();
    for(Index c : m_cavity)
      for(int i = 0; i < 4; ++i)
      {
        const Index nb = m_tets.nbr(c, i);
        if(nb == no_index || m_tets.stamp[nb] != in)
          m_boundary.push_back({c, i});
      }
  }

  // Inserts vertex v (already stored) into the triangulation.
  Insert_status insert_vertex(Index v, Index& existing)
  {
    const Point_3 p = m_points[v];
    const Index start = locate(p);
    if(start == no_index)
    {
      ++m_stats.location_failures;
      return Insert_status::not_located;
    }
    for(int i = 0; i < 4; ++i)
      if(pt(start, i) == p)
      {
        existing = vertex(start, i);
        return Insert_status::duplicate;
      }

    // Grow the core: the located tet, then across faces while the
    // circumsphere strictly contains P. Iterative DFS with stamps.
    next_stamp();
    const std::uint32_t in = m_stamp, out = m_stamp + 1;
    m_cavity.clear();
    m_boundary.clear();
    m_stack.clear();
    m_tets.stamp[start] = in;
    m_stack.push_back(start);
    while(!m_stack.empty())
    {
      const Index c = m_stack.back();
      m_stack.pop_back();
      m_cavity.push_back(c);
      for(int i = 0; i < 4; ++i)
      {
        const Index nb = m_tets.nbr(c, i);
        if(nb == no_index)
        {
          m_boundary.push_back({c, i});
          continue;
        }
        const std::uint32_t s = m_tets.stamp[nb];
        if(s == in)
          continue;
        if(s != out && in_conflict(nb, p))
        {
          m_tets.stamp[nb] = in;
          m_stack.push_back(nb);
        }
        else
        {
          m_tets.stamp[nb] = out;
          m_boundary.push_back({c, i});
        }
      }
    }

    // The cavity policy's check (the paper's visibility check, §3.7).
    if(!Cavity_policy::check(Cavity_view(*this, in, out), p))
    {
      ++m_stats.empty_cavities;
      return Insert_status::empty_cavity;
    }

    if(!build_star(v))
    {
      ++m_stats.invalid_cavities;
      return Insert_status::invalid_cavity;
    }

    // Vertices of the core that are not on its boundary disappear with it
    // (§3.8, Fig. 6.c). Impossible with exact predicates and no check.
    if(!Predicate_policy::is_exact || Cavity_policy::enabled)
    {
      for(const Facet& f : m_boundary)
        for(int k = 1; k < 4; ++k)
          m_vstamp[vertex(f.cell, (f.index + k) & 3)] = in;
      for(Index c : m_cavity)
        for(int i = 0; i < 4; ++i)
        {
          const Index u = vertex(c, i);
          if(m_vstamp[u] != in)
          {
            m_vstamp[u] = in;
            m_lost.push_back(u);
            ++m_stats.vertices_lost;
          }
        }
    }

    commit_star();
    ++m_stats.cavities;
    m_stats.cavity_cells += m_cavity.size();
    m_stats.max_cavity_cells = std::max(m_stats.max_cavity_cells, m_cavity.size());
    return Insert_status::inserted;
  }

  // Phase 1: the new tets (P joined to each boundary facet) in scratch arrays,
  // linked to each other through a hash on the boundary edges. Returns false,
  // with the mesh untouched, if the core's boundary is not a closed manifold.
  bool build_star(Index v)
  {
    const std::size_t nf = m_boundary.size();
    m_new_v.resize(4 * nf);
    m_new_n.resize(4 * nf);
    m_outer_j.resize(nf);
    std::size_t cap = 64;
    while(cap < 8 * nf)
      cap *= 2;
    if(m_hash.size() < cap)
      m_hash.assign(cap, Hash_entry{0, 0, 0});
    else
      cap = m_hash.size();
    if(++m_hash_stamp == 0) // wrapped: forget every entry
    {
      for(Hash_entry& e : m_hash)
        e.stamp = 0;
      m_hash_stamp = 1;
    }
    const std::size_t mask = cap - 1;
    int bits = 0;
    while((std::size_t(1) << bits) < cap)
      ++bits;
    const int shift = 64 - bits;
    // edge_of[i][j]: the two indices other than i (P's) and j (the facet's)
    static constexpr unsigned char edge_of[4][4][2] = {{{0, 0}, {2, 3}, {1, 3}, {1, 2}},
                                                       {{2, 3}, {0, 0}, {0, 3}, {0, 2}},
                                                       {{1, 3}, {0, 3}, {0, 0}, {0, 1}},
                                                       {{1, 2}, {0, 2}, {0, 1}, {0, 0}}};
    std::size_t pairs = 0;
    for(std::size_t k = 0; k < nf; ++k)
    {
      const Index c = m_boundary[k].cell;
      const int i = m_boundary[k].index;
      Index* nv = &m_new_v[4 * k];
      for(int j = 0; j < 4; ++j)
        nv[j] = m_tets.vert(c, j);
      nv[i] = v;
      const Index nb = m_tets.nbr(c, i);
      m_new_n[4 * k + i] = nb;
      m_outer_j[k] = 4;
      if(nb != no_index)
      {
        for(int j = 0; j < 4; ++j)
          if(m_tets.nbr(nb, j) == c)
            m_outer_j[k] = static_cast<Index>(j);
        if(m_outer_j[k] == 4)
          return false;
      }
      // Facet j != i of the new tet holds P and the boundary edge (a, b); the
      // other new tet on that edge is its neighbour across j. Unrolled by hand.
      if(!link_edge(k, i, (i + 1) & 3, nv, edge_of, shift, mask, pairs) ||
         !link_edge(k, i, (i + 2) & 3, nv, edge_of, shift, mask, pairs) ||
         !link_edge(k, i, (i + 3) & 3, nv, edge_of, shift, mask, pairs))
        return false;
    }
    return 2 * pairs == 3 * nf; // every boundary edge on exactly two facets
  }

  // Enters facet j of new tet k in the edge hash, or links it with the facet
  // already there. False if the edge is on a third facet (not a manifold).
  bool link_edge(std::size_t k, int i, int j, const Index* nv, const unsigned char (*edge_of)[4][2],
                 int shift, std::size_t mask, std::size_t& pairs)
  {
    const Index a = nv[edge_of[i][j][0]], b = nv[edge_of[i][j][1]];
    const std::uint64_t key = a < b ? (std::uint64_t(a) << 32 | b) : (std::uint64_t(b) << 32 | a);
    // Fibonacci hashing: the product's top bits
    std::size_t h = static_cast<std::size_t>((key * 0x9E3779B97F4A7C15ull) >> shift);
    for(;;)
    {
      Hash_entry& en = m_hash[h];
      if(en.stamp != m_hash_stamp)
      {
        en = Hash_entry{key, static_cast<Index>(k << 2 | static_cast<std::size_t>(j)), m_hash_stamp};
        return true;
      }
      if(en.key == key)
      {
        if(en.value == matched)
          return false;
        const Index ok = en.value >> 2, oj = en.value & 3;
        m_new_n[4 * k + static_cast<std::size_t>(j)] = ok;
        m_new_n[4 * ok + oj] = static_cast<Index>(k);
        en.value = matched;
        ++pairs;
        return true;
      }
      h = (h + 1) & mask;
    }
  }

  // Phase 2: write the new tets, reusing the core's slots first.
  void commit_star()
  {
    const std::size_t nf = m_boundary.size();
    m_locator.cells_removed(*this, m_cavity.data(), m_cavity.size());
    m_id_of.resize(nf);
    for(std::size_t k = 0; k < nf; ++k)
      m_id_of[k] = k < m_cavity.size() ? m_cavity[k] : m_tets.create();
    for(std::size_t k = nf; k < m_cavity.size(); ++k)
      m_tets.kill(m_cavity[k]);
    for(std::size_t k = 0; k < nf; ++k)
    {
      const Index t = m_id_of[k];
      const int i = m_boundary[k].index;
      for(int j = 0; j < 4; ++j)
      {
        m_tets.vert(t, j) = m_new_v[4 * k + j];
        m_tets.nbr(t, j) = (j == i) ? m_new_n[4 * k + j] : m_id_of[m_new_n[4 * k + j]];
      }
      m_tets.stamp[t] = 0;
      const Index nb = m_new_n[4 * k + i];
      if(nb != no_index)
        m_tets.nbr(nb, static_cast<int>(m_outer_j[k])) = t;
    }
    m_hint = m_id_of[0];
    m_locator.cells_created(*this, m_id_of.data(), nf);
    if(!Predicate_policy::is_exact)
      for(std::size_t k = 0; k < nf; ++k)
      {
        const Index t = m_id_of[k];
        if(m_traits.orientation_3_object()(pt(t, 0), pt(t, 1), pt(t, 2), pt(t, 3)) != CGAL::POSITIVE)
          ++m_stats.flat_or_inverted_created;
      }
  }

  GT m_traits;
  Predicate_policy m_pred;
  std::vector<Point_3> m_points;
  std::vector<Index> m_input;
  std::vector<std::uint32_t> m_vstamp;
  internal::Tet_store m_tets;
  std::vector<Index> m_lost;
  double m_cube_min[3] = {0, 0, 0}, m_cube_max[3] = {0, 0, 0}, m_cube_size = 0;
  Index m_hint = 0;
  std::uint32_t m_stamp = 0;
  std::uint32_t m_hash_stamp = 0;
  std::uint32_t m_rng = 2463534242u;
  bool m_spatial_sort = true;
  bool m_reinsert_lost = true;
  Location_locator m_locator;
  Delaunay_statistics m_stats;
  // scratch, kept between insertions to avoid reallocations
  std::vector<Index> m_stack, m_cavity, m_new_v, m_new_n, m_outer_j, m_id_of;
  std::vector<Facet> m_boundary;
  std::vector<Hash_entry> m_hash;
};

} // namespace RevisedDelaunay

#endif // REVISED_DELAUNAY_DELAUNAY_3_H
