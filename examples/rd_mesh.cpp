// rd_mesh: meshes a closed surface with the library's algorithms and reports
// the quality. See `rd_mesh --help`.
#include "cli_common.h"
#include "cli_meshers.h"
#include "cli_policies.h"
#include "cli_report.h"

#include <RevisedDelaunay/Image_inside_oracle_3.h>
#include <RevisedDelaunay/compute_quality_3.h>
#include <RevisedDelaunay/read_surface.h>
#include <RevisedDelaunay/revised_delaunay_mesh_3.h>
#include <RevisedDelaunay/space_disassembling_mesh_3.h>
#include <RevisedDelaunay/surface_from_image.h>
#include <RevisedDelaunay/traditional_delaunay_mesh_3.h>
#include <RevisedDelaunay/internal/io/atomic_file.h>

#include <CGAL/IO/OFF.h>

#ifdef CGAL_LINKED_WITH_TBB
#include <tbb/global_control.h>
#endif

#include <array>
#include <optional>
#include <sstream>
#include <RevisedDelaunay/write_mesh.h>

#include <iostream>
#include <string>
#include <vector>

using namespace RevisedDelaunay;
using RevisedDelaunay::cli::Quality_columns;

namespace {

const char* usage =
    "usage: rd_mesh INPUT [options]\n"
    "  INPUT                  closed triangle surface (.off, .obj, .stl, .ply), or an image\n"
    "                         (.inr, .inr.gz, .hdr, .nii, .nii.gz) with --label or --threshold\n"
    "  --algorithm A          space | revised | traditional | all   (default: space)\n"
    "  --granularity N        cubes along the longest side of the bounding box (default: 10)\n"
    "  --output FILE          .mesh (Medit), .vtu (VTK), .msh (Gmsh 4.1), .node (TetGen)\n"
    "  --report R             table | json | none   (default: table, on stdout); none skips the\n"
    "                         quality report but not the validity check (as fast as the mesher)\n"
    "  --seed N               random seed of the randomized steps (default: 0)\n"
    "  --repair               fill the holes of an open surface\n"
    "  --allow-missing-facets write the mesh even when a surface facet or vertex the mesher\n"
    "                         promises to keep is missing (a warning, not an error); the\n"
    "                         revised mesher then runs its sliver step on such a mesh too\n"
    "  --surface-steiner-points  revised: experimental; points put on the surface, then taken\n"
    "                         off, in every pass of the recovery, not only in its last (slow)\n"
    "images (paper §3.1):\n"
    "  --label L              organ label of a labelled image\n"
    "  --threshold T          organ = voxels >= T of a gray-level image\n"
    "  --segmentation S       auto | balloon | marching | none (default: auto: the balloon for a\n"
    "                         genus-0 organ, else the iso-surface, of any topology; none:\n"
    "                         Space-Disassembling straight from the image, no surface)\n"
    "  --seed-point X,Y,Z     start of the balloon (default: the deepest voxel)\n"
    "  --save-surface F.off   keep the surface extracted from the image\n"
    "revised Delaunay (paper §3):\n"
    "  --surface M            none | refine | simplify | auto | remesh: surface optimization to h (default: none)\n"
    "  --lattice L            cubic | bcc: preset interior points (default: bcc)\n"
    "  --remesh-ratio R       with --surface remesh: surface edges of R * h (default: 0.35)\n"
    "  --remesh-iterations N  with --surface remesh: rounds of isotropic remeshing (default: 5)\n"
    "  --graded-layers        interior points in layers under the surface, spacing growing to h / 2\n"
    "  --jitter X             random disarrangement of the interior points, X relative to the bbox (paper: 1e-4; default: 0)\n"
    "  --predicates P         exact | inexact (default: exact)\n"
    "  --location L           walk | grid (default: walk)\n"
    "  --visibility V         auto | on | off: the visibility check of the Delaunay core (default: auto)\n"
    "  --slivers S            on | off: sliver elimination (default: on)\n"
    "  --push-check S         on | off: the sliver step's last step, a new star for each boundary vertex that\n"
    "                         a mass-spring push leaves folded (default: on)\n"
    "  --recovery R           on | off | conforming: boundary recovery (default: on); off leaves\n"
    "                         the paper's centroid cut alone, which does not keep every facet;\n"
    "                         conforming: only the last pass (points on the facets, then off)\n"
    "traditional Delaunay:\n"
    "  --drop-outside         drop the tets whose centroid is outside (default: keep the convex hull)\n"
    "  --threads N            threads for the parallel parts (default: every core; the\n"
    "                         results do not depend on it)\n"
    "  --quiet                no progress on stderr\n"
    "  --help                 this text\n";

struct Options
{
  std::string input;
  std::string algorithm = "space";
  int granularity = 10;
  std::string output;
  std::string report = "table";
  long seed = 0;
  bool repair = false;
  bool quiet = false;
  bool allow_missing_facets = false;
  long threads = 0; // 0: every core
  Revised_delaunay_options revised;
  RevisedDelaunay::cli::Policy_choice policies;
  bool drop_outside = false;
  std::optional<long> label;
  std::optional<double> threshold;
  std::string segmentation = "auto";
  bool segmentation_given = false; // a surface input refuses it rather than ignore it
  std::optional<std::array<double, 3>> seed_point;
  std::string save_surface;
};

Options parse(int argc, char** argv)
{
  Options o;
  rd_cli::for_each_argument(argc, argv, [&](const std::string& a, auto& value) {
    if(a == "--algorithm")
      o.algorithm = value();
    else if(a == "--granularity")
      o.granularity = int(rd_cli::parse_int(a, value()));
    else if(a == "--output")
      o.output = value();
    else if(a == "--report")
      o.report = value();
    else if(a == "--seed")
      o.seed = rd_cli::parse_int(a, value());
    else if(a == "--repair")
      o.repair = true;
    else if(a == "--quiet")
      o.quiet = true;
    else if(a == "--threads")
    {
      o.threads = rd_cli::parse_int(a, value());
      if(o.threads < 1 || o.threads > 1024)
        throw Input_error(Input_error_kind::invalid_parameter, "--threads must be in [1, 1024]");
    }
    else if(a == "--allow-missing-facets")
    {
      o.allow_missing_facets = true;
      o.revised.eliminate_slivers_after_failed_recovery = true; // the mesh written is optimized as usual
    }
    else if(a == "--surface-steiner-points")
      o.revised.surface_steiner_points = true;
    else if(a == "--surface")
      o.revised.surface_mode = surface_mode_from_string(value());
    else if(a == "--remesh-ratio")
    {
      const double x = rd_cli::parse_double(a, value());
      if(!(x > 0))
        throw Input_error(Input_error_kind::invalid_parameter, "--remesh-ratio must be > 0");
      o.revised.remesh_ratio = x;
    }
    else if(a == "--remesh-iterations")
    {
      const long n = rd_cli::parse_int(a, value());
      if(n < 1 || n > 100)
        throw Input_error(Input_error_kind::invalid_parameter, "--remesh-iterations must be in [1, 100]");
      o.revised.remesh_iterations = int(n);
    }
    else if(a == "--graded-layers")
      o.revised.graded_layers = true;
    else if(a == "--lattice")
    {
      const std::string v = value();
      if(v != "cubic" && v != "bcc")
        throw rd_cli::Usage_error("unknown lattice '" + v + "' (expected cubic or bcc)");
      o.revised.lattice = (v == "cubic") ? Lattice::cubic : Lattice::bcc;
    }
    else if(a == "--jitter")
    {
      const double x = rd_cli::parse_double(a, value());
      if(!(x >= 0))
        throw Input_error(Input_error_kind::invalid_parameter, "--jitter must be >= 0");
      o.revised.jitter = x > 0;
      if(x > 0)
        o.revised.jitter_magnitude = x;
    }
    else if(a == "--predicates")
    {
      const std::string v = value();
      if(v != "exact" && v != "inexact")
        throw rd_cli::Usage_error("unknown predicates '" + v + "' (expected exact or inexact)");
      o.policies.predicates = v;
    }
    else if(a == "--location")
    {
      const std::string v = value();
      if(v != "walk" && v != "grid")
        throw rd_cli::Usage_error("unknown location '" + v + "' (expected walk or grid)");
      o.policies.location = v;
    }
    else if(a == "--visibility")
    {
      const std::string v = value();
      if(v != "auto" && v != "on" && v != "off")
        throw rd_cli::Usage_error("unknown visibility '" + v + "' (expected auto, on or off)");
      o.policies.visibility = v;
    }
    else if(a == "--slivers")
    {
      const std::string v = value();
      if(v != "on" && v != "off")
        throw rd_cli::Usage_error("unknown slivers '" + v + "' (expected on or off)");
      o.revised.eliminate_slivers = (v == "on");
    }
    else if(a == "--push-check")
    {
      const std::string v = value();
      if(v != "on" && v != "off")
        throw rd_cli::Usage_error("unknown push-check '" + v + "' (expected on or off)");
      o.revised.secure_boundary_pushes = (v == "on");
    }
    else if(a == "--recovery")
    {
      const std::string v = value();
      if(v != "on" && v != "off" && v != "conforming")
        throw rd_cli::Usage_error("unknown recovery '" + v + "' (expected on, off or conforming)");
      o.revised.recover_boundary = (v != "off");
      o.revised.conforming_recovery = (v == "conforming");
    }
    else if(a == "--drop-outside")
      o.drop_outside = true;
    else if(a == "--label")
      o.label = rd_cli::parse_int(a, value());
    else if(a == "--threshold")
      o.threshold = rd_cli::parse_double(a, value());
    else if(a == "--segmentation")
    {
      o.segmentation = value();
      o.segmentation_given = true;
    }
    else if(a == "--save-surface")
      o.save_surface = value();
    else if(a == "--seed-point")
    {
      std::stringstream ss(value());
      std::array<double, 3> p{};
      std::string item;
      int n = 0;
      while(std::getline(ss, item, ','))
      {
        if(n < 3)
          p[n] = rd_cli::parse_double(a, item);
        ++n;
      }
      if(n != 3)
        throw rd_cli::Usage_error("--seed-point expects X,Y,Z");
      o.seed_point = p;
    }
    else if(!a.empty() && a[0] == '-')
      throw rd_cli::Usage_error("unknown option " + a);
    else if(o.input.empty())
      o.input = a;
    else
      throw rd_cli::Usage_error("more than one input: " + o.input + " and " + a);
  });
  if(o.input.empty())
    throw rd_cli::Usage_error("no input surface given");
  if(o.algorithm != "space" && o.algorithm != "revised" && o.algorithm != "traditional" && o.algorithm != "all")
    throw rd_cli::Usage_error("unknown algorithm '" + o.algorithm + "'");
  if(o.report != "table" && o.report != "json" && o.report != "none")
    throw rd_cli::Usage_error("unknown report '" + o.report + "'");
  return o;
}


Mesh_result_3<> run_algorithm(const std::string& algorithm, const Surface_mesh_3& surface,
                              const Image_inside_oracle_3<>* image_oracle, const Options& o,
                              rd_cli::Stderr_progress_visitor& visitor)
{
  if(algorithm == "space")
  {
    Space_disassembling_options so;
    so.granularity = o.granularity;
    if(image_oracle)
      return rd_cli::mesh_space(*image_oracle, so, visitor);
    return rd_cli::mesh_space(surface, so, visitor);
  }
  if(algorithm == "revised")
  {
    Revised_delaunay_options ro = o.revised;
    ro.granularity = o.granularity;
    ro.seed = unsigned(o.seed);
    return rd_cli::mesh_revised(surface, ro, o.policies, visitor);
  }
  Traditional_delaunay_options to;
  to.drop_outside_tets = o.drop_outside;
  return rd_cli::mesh_traditional(surface, to, visitor);
}

} // namespace

int main(int argc, char** argv)
{
  Options o;
  try
  {
    o = parse(argc, argv);
  }
  catch(const rd_cli::Usage_error& e)
  {
    if(*e.what())
      std::cerr << "rd_mesh: " << e.what() << "\n";
    std::cerr << usage;
    return (*e.what()) ? 2 : 0;
  }
  catch(const std::exception& e)
  {
    std::cerr << "rd_mesh: error: " << e.what() << "\n";
    return 2;
  }

  try
  {
    internal::check_granularity(o.granularity);
    if(!o.output.empty())
      output_format_from_path(o.output); // refuse an unknown format before the work
    if(o.algorithm == "all" && !o.output.empty())
      throw Input_error(Input_error_kind::invalid_parameter, "--output needs a single --algorithm, not 'all'");

#ifdef CGAL_LINKED_WITH_TBB
    std::optional<tbb::global_control> thread_limit;
    if(o.threads > 0)
      thread_limit.emplace(tbb::global_control::max_allowed_parallelism, std::size_t(o.threads));
#endif
    rd_cli::Stderr_progress_visitor visitor;
    visitor.tool = "rd_mesh";
    visitor.quiet = o.quiet;

    Surface_input_options in_options;
    in_options.repair = o.repair;
    Surface_input_report in_report;
    visitor.on_stage_begin("read surface");
    CGAL::Real_timer timer;
    timer.start();
    Surface_mesh_3 surface;
    std::optional<Image_inside_oracle_3<>> image_oracle;
    if(is_image_path(o.input))
    {
      const Voxel_image_3 image = read_image(o.input);
      visitor.on_stage_end("read surface", timer.time());
      for(const std::string& n : image.notices)
        visitor.on_notice(n);
      Image_segmentation_options so;
      so.label = o.label;
      so.threshold = o.threshold;
      so.method = o.segmentation;
      so.seed_point = o.seed_point;
      if(o.segmentation == "none")
      {
        if(o.algorithm != "space")
          throw Input_error(Input_error_kind::invalid_parameter,
                            "--segmentation none (Space-Disassembling straight from the image) needs --algorithm space");
        if(!o.save_surface.empty())
          throw Input_error(Input_error_kind::invalid_parameter, "--segmentation none makes no surface to save");
        image_oracle.emplace(make_image_inside_oracle_3(image, so));
        for(const std::string& n : image_oracle->inside().notices())
          visitor.on_notice(n);
      }
      else
      {
        Image_segmentation_report sr;
        surface = rd_cli::segment(image, so, &sr, visitor);
        for(const std::string& n : sr.notices)
          visitor.on_notice(n);
      }
    }
    else
    {
      if(o.label || o.threshold || o.segmentation_given || o.seed_point)
        throw Input_error(Input_error_kind::invalid_parameter,
                          "--label, --threshold, --segmentation and --seed-point apply to images only, and " +
                            o.input + " is a surface");
      surface = rd_cli::read_surface(o.input, in_options, &in_report);
      visitor.on_stage_end("read surface", timer.time());
      for(const std::string& n : in_report.notices)
        visitor.on_notice(n);
    }

    const std::vector<std::string> algorithms =
        (o.algorithm == "all") ? std::vector<std::string>{"space", "traditional", "revised"}
                               : std::vector<std::string>{o.algorithm};
    Quality_columns columns;
    std::vector<std::string> invalid;
    for(const std::string& algorithm : algorithms)
    {
      visitor.prefix = (algorithms.size() > 1) ? algorithm + ": " : "";
      Mesh_result_3<> result = run_algorithm(algorithm, surface, image_oracle ? &*image_oracle : nullptr, o, visitor);
      if(result.status == Mesh_status::cancelled)
        throw std::runtime_error(algorithm + " mesher cancelled");
      for(const std::string& n : result.notices)
        visitor.on_notice(n);
      Quality_report q;
      if(o.report == "none")
        q.validity = rd_cli::validity(result.mesh); // what decides whether the mesh is written
      else
        q = rd_cli::quality(result.mesh, image_oracle ? nullptr : &surface);
      q.stage_times = result.stage_times;
      std::string label = algorithm;
      bool refused = false;
      if(result.status == Mesh_status::failed)
      {
        const std::string why = algorithm + " mesher failed: " + result.failure;
        if(o.allow_missing_facets && algorithms.size() == 1)
          std::cerr << "rd_mesh: warning: " << why << " (written anyway: --allow-missing-facets)\n";
        else
        {
          invalid.push_back(why);
          label += " (FAILED)";
          refused = true;
        }
      }
      if(!q.validity.is_valid())
      {
        invalid.push_back(algorithm + " mesher produced an invalid mesh (" + cli::describe_invalid(q.validity) + ")");
        if(!refused)
          label += " (INVALID)";
        refused = true;
      }
      if(!refused && !o.output.empty())
        write_mesh(o.output, result.mesh);
      columns.emplace_back(label, std::move(q));
    }
    // Written once the meshing succeeded, like the mesh itself.
    if(!o.save_surface.empty() && !(algorithms.size() == 1 && !invalid.empty()))
      internal::write_file_atomically(o.save_surface, [&](std::ostream& os) {
        if(!CGAL::IO::write_OFF(os, surface, CGAL::parameters::stream_precision(17)))
          throw Output_error("cannot write the surface to '" + o.save_surface + "'");
      });
    if(o.report == "json")
      cli::print_quality_json(std::cout, columns);
    else if(o.report == "table")
      cli::print_quality_table(std::cout, columns);
    // A failed or invalid mesh is never written and the run exits non-zero;
    // the side by side table of --algorithm all still shows it, marked.
    for(const std::string& why : invalid)
      std::cerr << "rd_mesh: error: " << why << "\n";
    return invalid.empty() ? 0 : 1;
  }
  catch(const std::exception& e)
  {
    std::cerr << "rd_mesh: error: " << e.what() << "\n";
    return 1;
  }
}
