// Printing quality reports for the command-line tools: an aligned table with
// one column per algorithm, and the same data as JSON. Header-only, for the
// examples; the library itself never prints.
#ifndef REVISED_DELAUNAY_EXAMPLES_CLI_REPORT_H
#define REVISED_DELAUNAY_EXAMPLES_CLI_REPORT_H

#include <RevisedDelaunay/compute_quality_3.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <ostream>
#include <string>
#include <utility>
#include <vector>

namespace RevisedDelaunay {
namespace cli {

/*!
 * One line of the report: where it goes in the JSON (`group`.`key`), its
 * label in the table, how to show it, and how to read it off a report (NaN
 * means unavailable). Table and JSON share this list, so they cannot drift.
 */
struct Quality_field
{
  enum Kind
  {
    count,    ///< an integer
    real,     ///< a double
    fraction, ///< a double in [0,1], shown as a percentage in the table
    flag      ///< a boolean (0 or 1)
  };
  const char* group;
  const char* key;
  const char* label;
  Kind kind;
  std::function<double(const Quality_report&)> get;
};

inline const std::vector<Quality_field>& quality_fields()
{
  using R = const Quality_report&;
  using F = Quality_field;
  // Input-dependent counts are unavailable, not 0, without an input.
  auto with_input = [](double x, R r) { return r.input_available ? x : Quality_report::unavailable; };
  static const std::vector<Quality_field> fields = {
      {"mesh", "output_points", "output points", F::count, [](R r) { return double(r.output_points); }},
      {"mesh", "output_tets", "output tets", F::count, [](R r) { return double(r.output_tets); }},
      {"mesh", "interior_tets", "interior tets", F::count, [](R r) { return double(r.interior_tets); }},
      {"mesh", "boundary_tets", "boundary tets (>=1 boundary facet)", F::count,
       [](R r) { return double(r.boundary_tets); }},
      {"mesh", "tets_all_vertices_on_boundary", "tets with 4 boundary vertices", F::count,
       [](R r) { return double(r.tets_all_vertices_on_boundary); }},

      {"dihedral", "min_deg", "min dihedral [deg]", F::real, [](R r) { return r.min_dihedral; }},
      {"dihedral", "max_deg", "max dihedral [deg]", F::real, [](R r) { return r.max_dihedral; }},
      {"dihedral", "angles", "dihedral angles", F::count, [](R r) { return double(r.dihedral_angles); }},
      {"dihedral", "below_5", "angles < 5 deg", F::count, [](R r) { return double(r.dihedral_below_5); }},
      {"dihedral", "below_10", "angles < 10 deg", F::count, [](R r) { return double(r.dihedral_below_10); }},
      {"dihedral", "below_20", "angles < 20 deg", F::count, [](R r) { return double(r.dihedral_below_20); }},
      {"dihedral", "above_160", "angles > 160 deg", F::count, [](R r) { return double(r.dihedral_above_160); }},
      {"dihedral", "above_170", "angles > 170 deg", F::count, [](R r) { return double(r.dihedral_above_170); }},

      {"slivers", "edge_sd_threshold", "sliver threshold A0 (edge SD/mean)", F::real,
       [](R r) { return r.sliver_edge_sd_threshold; }},
      {"slivers", "edge_sd", "slivers: edge SD/mean > A0", F::count, [](R r) { return double(r.slivers_edge_sd); }},
      {"slivers", "min_dihedral_below_5", "slivers: min dihedral < 5 deg", F::count,
       [](R r) { return double(r.slivers_min_dihedral_below_5); }},
      {"slivers", "min_dihedral_below_10", "slivers: min dihedral < 10 deg", F::count,
       [](R r) { return double(r.slivers_min_dihedral_below_10); }},
      {"slivers", "max_edge_sd_ratio", "max edge SD/mean", F::real, [](R r) { return r.max_edge_sd_ratio; }},
      {"slivers", "mean_edge_sd_ratio", "mean edge SD/mean", F::real, [](R r) { return r.mean_edge_sd_ratio; }},

      {"shape", "min_radius_ratio", "min radius ratio (3r/R)", F::real, [](R r) { return r.min_radius_ratio; }},
      {"shape", "mean_radius_ratio", "mean radius ratio", F::real, [](R r) { return r.mean_radius_ratio; }},
      {"shape", "max_radius_edge_ratio", "max radius-edge ratio", F::real,
       [](R r) { return r.max_radius_edge_ratio; }},

      {"validity", "valid", "valid mesh", F::flag, [](R r) { return double(r.validity.is_valid()); }},
      {"validity", "inverted_cells", "inverted tets (exact)", F::count,
       [](R r) { return double(r.validity.inverted_cells); }},
      {"validity", "flat_cells", "flat tets (exact)", F::count, [](R r) { return double(r.validity.flat_cells); }},
      {"validity", "bad_cells", "malformed tets (bad indices)", F::count,
       [](R r) { return double(r.validity.bad_cells); }},
      {"validity", "non_conforming_facets", "non-conforming facets", F::count,
       [](R r) { return double(r.validity.non_conforming_facets); }},
      {"validity", "folded_facets", "folded facets", F::count, [](R r) { return double(r.validity.folded_facets); }},
      {"validity", "boundary_closed_manifold", "boundary closed 2-manifold", F::flag,
       [](R r) { return double(r.validity.boundary_is_closed_manifold()); }},
      {"validity", "boundary_self_intersections", "boundary self-intersections (exact)", F::count,
       [](R r) { return double(r.validity.boundary_self_intersections); }},
      {"validity", "boundary_facets", "boundary facets", F::count,
       [](R r) { return double(r.validity.boundary_facets); }},
      {"validity", "boundary_vertices", "boundary vertices", F::count,
       [](R r) { return double(r.validity.boundary_vertices); }},
      {"validity", "non_manifold_edges", "non-manifold boundary edges", F::count,
       [](R r) { return double(r.validity.non_manifold_edges); }},
      {"validity", "inconsistent_edges", "inconsistently oriented edges", F::count,
       [](R r) { return double(r.validity.inconsistent_edges); }},
      {"validity", "non_manifold_vertices", "non-manifold boundary vertices", F::count,
       [](R r) { return double(r.validity.non_manifold_vertices); }},
      {"validity", "unused_vertices", "unused vertices", F::count,
       [](R r) { return double(r.validity.unused_vertices); }},
      {"validity", "stale_adjacency", "stale adjacency entries", F::count,
       [](R r) { return double(r.validity.stale_adjacency); }},

      {"boundary", "input_vertices", "input vertices", F::count,
       [with_input](R r) { return with_input(double(r.input_vertices), r); }},
      {"boundary", "input_vertices_preserved", "input vertices preserved", F::count,
       [with_input](R r) { return with_input(double(r.input_vertices_preserved), r); }},
      {"boundary", "vertex_preservation", "input vertices preserved [%]", F::fraction,
       [](R r) { return r.vertex_preservation; }},
      {"boundary", "input_facets", "input facets", F::count,
       [with_input](R r) { return with_input(double(r.input_facets), r); }},
      {"boundary", "input_facets_preserved", "input facets preserved", F::count,
       [with_input](R r) { return with_input(double(r.input_facets_preserved), r); }},
      {"boundary", "facet_preservation", "input facets preserved [%]", F::fraction,
       [](R r) { return r.facet_preservation; }},
      {"boundary", "hausdorff_distance", "Hausdorff distance", F::real, [](R r) { return r.hausdorff_distance; }},
      {"boundary", "hausdorff_over_diagonal", "Hausdorff / bbox diagonal", F::real,
       [](R r) { return r.hausdorff_over_diagonal; }},
      {"boundary", "hausdorff_sample_spacing", "Hausdorff sample spacing", F::real,
       [](R r) { return r.hausdorff_sample_spacing; }},
      {"boundary", "input_bbox_diagonal", "input bbox diagonal", F::real, [](R r) { return r.input_bbox_diagonal; }},

      {"volume", "mesh_volume", "mesh volume", F::real, [](R r) { return r.mesh_volume; }},
      {"volume", "input_volume", "input volume", F::real, [](R r) { return r.input_volume; }},
      {"volume", "volume_error", "volume error [%]", F::fraction, [](R r) { return r.volume_error; }},
  };
  return fields;
}

namespace detail {

inline std::string format(const char* fmt, double x)
{
  char buf[64];
  std::snprintf(buf, sizeof buf, fmt, x);
  return buf;
}

// Table text of one value.
inline std::string table_text(Quality_field::Kind kind, double x)
{
  if(std::isnan(x))
    return "n/a";
  if(std::isinf(x))
    return x > 0 ? "inf" : "-inf";
  switch(kind)
  {
  case Quality_field::count:
    return format("%.0f", x);
  case Quality_field::flag:
    return x != 0 ? "yes" : "no";
  case Quality_field::fraction:
    return format("%.4g", 100 * x);
  case Quality_field::real:
    break;
  }
  return format("%.4g", x);
}

// JSON text of one value: non-finite values (unavailable, or infinite like
// the radius-edge ratio of a flat tet) have no JSON number, so they are null.
inline std::string json_number(Quality_field::Kind kind, double x)
{
  if(!std::isfinite(x))
    return "null";
  if(kind == Quality_field::flag)
    return x != 0 ? "true" : "false";
  if(kind == Quality_field::count)
    return format("%.0f", x);
  return format("%.17g", x);
}

inline std::string json_string(const std::string& s)
{
  std::string out = "\"";
  for(unsigned char c : s)
  {
    if(c == '"' || c == '\\')
    {
      out += '\\';
      out += char(c);
    }
    else if(c == '\n')
      out += "\\n";
    else if(c == '\t')
      out += "\\t";
    else if(c == '\r')
      out += "\\r";
    else if(c < 0x20)
    {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\u%04x", c);
      out += buf;
    }
    else
      out += char(c);
  }
  return out + "\"";
}

// Sum of the stage times; unavailable when the caller recorded none.
inline double total_seconds(const Quality_report& r)
{
  if(r.stage_times.empty())
    return Quality_report::unavailable;
  double s = 0;
  for(const Stage_time& t : r.stage_times)
    s += t.seconds;
  return s;
}

} // namespace detail

using Quality_columns = std::vector<std::pair<std::string, Quality_report>>;

/*!
 * Prints an aligned table: one row per criterion, one column per named
 * report; then one row per stage (stages in order of first appearance across
 * the columns, "n/a" where a column lacks one), the total and the time of the
 * quality computation.
 */
inline void print_quality_table(std::ostream& os, const Quality_columns& columns)
{
  std::vector<std::vector<std::string>> rows; // label, then one cell per column
  std::vector<bool> section_start;
  const char* group = nullptr;
  for(const Quality_field& f : quality_fields())
  {
    std::vector<std::string> row{f.label};
    for(const auto& c : columns)
      row.push_back(detail::table_text(f.kind, f.get(c.second)));
    section_start.push_back(group == nullptr || std::string(group) != f.group);
    group = f.group;
    rows.push_back(std::move(row));
  }

  std::vector<std::string> stages;
  for(const auto& c : columns)
    for(const Stage_time& t : c.second.stage_times)
      if(std::find(stages.begin(), stages.end(), t.stage) == stages.end())
        stages.push_back(t.stage);
  bool first = true;
  for(const std::string& stage : stages)
  {
    std::vector<std::string> row{"time: " + stage + " [s]"};
    for(const auto& c : columns)
    {
      double s = Quality_report::unavailable;
      for(const Stage_time& t : c.second.stage_times)
        if(t.stage == stage)
          s = std::isnan(s) ? t.seconds : s + t.seconds;
      row.push_back(detail::table_text(Quality_field::real, s));
    }
    section_start.push_back(first);
    first = false;
    rows.push_back(std::move(row));
  }
  {
    std::vector<std::string> total{"time: total [s]"}, quality{"time: quality report [s]"};
    for(const auto& c : columns)
    {
      total.push_back(detail::table_text(Quality_field::real, detail::total_seconds(c.second)));
      quality.push_back(detail::table_text(Quality_field::real, c.second.quality_seconds));
    }
    section_start.push_back(first);
    rows.push_back(std::move(total));
    section_start.push_back(false);
    rows.push_back(std::move(quality));
  }

  // Column names on one line: control characters would break the layout.
  std::vector<std::string> names;
  for(const auto& col : columns)
  {
    std::string n = col.first;
    for(char& ch : n)
      if(static_cast<unsigned char>(ch) < 0x20)
        ch = ' ';
    names.push_back(n);
  }
  std::vector<std::size_t> width(columns.size() + 1, 0);
  width[0] = std::string("criterion").size();
  for(std::size_t j = 0; j < columns.size(); ++j)
    width[j + 1] = names[j].size();
  for(const auto& row : rows)
    for(std::size_t j = 0; j < row.size(); ++j)
      width[j] = std::max(width[j], row[j].size());

  auto line = [&](const std::vector<std::string>& row) {
    std::string s = row[0] + std::string(width[0] - row[0].size(), ' ');
    for(std::size_t j = 1; j < row.size(); ++j)
      s += "  " + std::string(width[j] - row[j].size(), ' ') + row[j];
    os << s << '\n';
  };
  std::size_t total_width = width[0];
  for(std::size_t j = 1; j < width.size(); ++j)
    total_width += 2 + width[j];

  std::vector<std::string> header{"criterion"};
  for(std::size_t j = 0; j < columns.size(); ++j)
    header.push_back(names[j]);
  line(header);
  for(std::size_t i = 0; i < rows.size(); ++i)
  {
    if(section_start[i])
      os << std::string(total_width, '-') << '\n';
    line(rows[i]);
  }
}

/*!
 * Prints the same data as JSON:
 * `{"reports": [{"name": ..., "<group>": {"<key>": value, ...}, ...,
 *   "time": {"stages": [{"stage": ..., "seconds": ...}], "total_seconds": ...,
 *   "quality_seconds": ...}}]}`. Fractions stay fractions (not %); NaN
 * (unavailable) and infinities are null.
 */
inline void print_quality_json(std::ostream& os, const Quality_columns& columns)
{
  os << "{\n  \"reports\": [";
  for(std::size_t j = 0; j < columns.size(); ++j)
  {
    const Quality_report& r = columns[j].second;
    os << (j ? ",\n" : "\n") << "    {\n      \"name\": " << detail::json_string(columns[j].first);
    const char* group = nullptr;
    for(const Quality_field& f : quality_fields())
    {
      if(group == nullptr || std::string(group) != f.group)
      {
        os << (group ? "\n      }" : "") << ",\n      " << detail::json_string(f.group) << ": {";
        group = f.group;
      }
      else
        os << ",";
      os << "\n        " << detail::json_string(f.key) << ": " << detail::json_number(f.kind, f.get(r));
    }
    if(group)
      os << "\n      }";
    os << ",\n      \"time\": {\n        \"stages\": [";
    for(std::size_t i = 0; i < r.stage_times.size(); ++i)
      os << (i ? ", " : "") << "{\"stage\": " << detail::json_string(r.stage_times[i].stage)
         << ", \"seconds\": " << detail::json_number(Quality_field::real, r.stage_times[i].seconds) << "}";
    os << "],\n        \"total_seconds\": " << detail::json_number(Quality_field::real, detail::total_seconds(r))
       << ",\n        \"quality_seconds\": " << detail::json_number(Quality_field::real, r.quality_seconds)
       << "\n      }\n    }";
  }
  os << (columns.empty() ? "]\n}\n" : "\n  ]\n}\n");
}

/// The defects of an invalid mesh, in words ("3 inverted tets, ...").
inline std::string describe_invalid(const Mesh_validity& v)
{
  std::string s;
  auto add = [&s](std::size_t n, const char* what) {
    if(n > 0)
      s += (s.empty() ? "" : ", ") + std::to_string(n) + " " + what;
  };
  add(v.bad_cells, "malformed tets");
  add(v.inverted_cells, "inverted tets");
  add(v.flat_cells, "flat tets");
  add(v.non_conforming_facets, "non-conforming facets");
  add(v.folded_facets, "folded facets");
  add(v.non_manifold_edges, "non-manifold boundary edges");
  add(v.inconsistent_edges, "inconsistent boundary edges");
  add(v.non_manifold_vertices, "non-manifold boundary vertices");
  add(v.boundary_self_intersections, "pairs of boundary facets crossing");
  add(v.stale_adjacency, "stale adjacency entries");
  return s;
}

} // namespace cli

using cli::print_quality_json;
using cli::print_quality_table;

} // namespace RevisedDelaunay

#endif // REVISED_DELAUNAY_EXAMPLES_CLI_REPORT_H
