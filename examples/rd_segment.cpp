// rd_segment: the surface of one organ of a medical image, by balloon
// segmentation or by the marching iso-surface, and the paper's Fig. 4
// comparison of the two. See `rd_segment --help`.
#include "cli_common.h"
#include "cli_meshers.h"

#include <RevisedDelaunay/surface_from_image.h>

#include <CGAL/IO/OFF.h>

#include <algorithm>
#include <cstdio>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

namespace {

const char* usage =
    "usage: rd_segment IMAGE (--label L | --threshold T | --window LO,HI) [options]\n"
    "       rd_segment IMAGE --list-labels [--label L | --threshold T | --window LO,HI]\n"
    "  IMAGE              .inr, .inr.gz, .hdr/.img (Analyze), .nii, .nii.gz (NIfTI, if built with it)\n"
    "  --list-labels      each label (or the one selection given) with its voxels, components, shells\n"
    "                     and genus (a gray image:\n"
    "                     its intensity range, and these figures for --threshold T)\n"
    "  --method M         balloon | marching | auto   (default: balloon; auto: marching when the\n"
    "                     organ is not genus 0)\n"
    "  --seed-point X,Y,Z start of the balloon, world units (default: the deepest voxel)\n"
    "  --edge-length E    edge length before subdivision (default: 2 mean voxel spacings for the\n"
    "                     balloon, 1.25 for the marching surface's remeshing)\n"
    "  --remesh N         marching: rounds of isotropic remeshing (default: 3; 0: the raw surface)\n"
    "  --min-component V  marching: drop components enclosing fewer than V voxels (default: 8)\n"
    "  --butterfly N      rounds of butterfly subdivision (default: 1 for the balloon, 0 for marching)\n"
    "  --sigma S          Gaussian smoothing of the label for the balloon, voxels (default: 1)\n"
    "  --fit N            iterations of the balloon's final fit to the label (default: 60; 0: none)\n"
    "  --fine-ratio R     edge length near thin features of the label, fraction of the target (default: 0.5)\n"
    "  --fine-gap G       voxels by which the smoothed level misses the label to need fine triangles (default: 1)\n"
    "  --pull N           rounds of the last pull onto the label boundary (default: 5; 0: none)\n"
    "  --pull-distance D  voxels from the label boundary beyond which the pull acts (default: 1)\n"
    "  --samples N        Hausdorff samples per side, at least the vertices (default: 200000)\n"
    "  --output FILE.off  write the surface\n"
    "  --compare          run both methods and print the comparison table\n"
    "  --quiet            no progress on stderr\n";

std::vector<double> parse_list(const std::string& option, const std::string& value, std::size_t n)
{
  std::vector<double> out;
  std::stringstream ss(value);
  for(std::string item; std::getline(ss, item, ',');)
    out.push_back(rd_cli::parse_double(option, item));
  if(out.size() != n)
    throw RevisedDelaunay::Input_error(RevisedDelaunay::Input_error_kind::invalid_parameter,
                                       option + " expects " + std::to_string(n) + " comma-separated numbers, got '" + value + "'");
  return out;
}

void print_row(const char* name, const std::vector<RevisedDelaunay::Segmentation_measures>& m,
               double RevisedDelaunay::Segmentation_measures::*field, const char* fmt)
{
  std::printf("| %-34s |", name);
  for(const auto& x : m)
    std::printf(fmt, x.*field);
  std::printf("\n");
}

} // namespace

int main(int argc, char** argv)
{
  using namespace RevisedDelaunay;
  std::string input, output;
  Image_segmentation_options o;
  bool compare = false, quiet = false, list = false;
  std::size_t samples = 200000;
  try
  {
    rd_cli::for_each_argument(argc, argv, [&](const std::string& a, auto& value) {
      if(a == "--label")
        o.label = rd_cli::parse_int(a, value());
      else if(a == "--threshold")
        o.threshold = rd_cli::parse_double(a, value());
      else if(a == "--window")
      {
        const auto w = parse_list(a, value(), 2);
        o.window = std::array<double, 2>{{w[0], w[1]}};
      }
      else if(a == "--method")
        o.method = value();
      else if(a == "--list-labels")
        list = true;
      else if(a == "--remesh")
        o.remesh_iterations = int(rd_cli::parse_int(a, value()));
      else if(a == "--min-component")
        o.min_component_voxels = rd_cli::parse_double(a, value());
      else if(a == "--seed-point")
      {
        const auto s = parse_list(a, value(), 3);
        o.seed_point = std::array<double, 3>{{s[0], s[1], s[2]}};
      }
      else if(a == "--edge-length")
        o.target_edge_length = rd_cli::parse_double(a, value());
      else if(a == "--butterfly")
        o.butterfly_rounds = int(rd_cli::parse_int(a, value()));
      else if(a == "--sigma")
        o.balloon.sigma = rd_cli::parse_double(a, value());
      else if(a == "--fit")
        o.balloon.fit_iterations = int(rd_cli::parse_int(a, value()));
      else if(a == "--fine-ratio")
        o.balloon.fine_edge_ratio = rd_cli::parse_double(a, value());
      else if(a == "--fine-gap")
        o.balloon.fine_gap = rd_cli::parse_double(a, value());
      else if(a == "--pull")
        o.balloon.pull_rounds = int(rd_cli::parse_int(a, value()));
      else if(a == "--pull-distance")
        o.balloon.pull_distance = rd_cli::parse_double(a, value());
      else if(a == "--samples")
        samples = std::size_t(rd_cli::parse_int(a, value()));
      else if(a == "--output")
        output = value();
      else if(a == "--compare")
        compare = true;
      else if(a == "--quiet")
        quiet = true;
      else if(!a.empty() && a[0] == '-')
        throw rd_cli::Usage_error("unknown option " + a);
      else if(input.empty())
        input = a;
      else
        throw rd_cli::Usage_error("more than one input: " + input + " and " + a);
    });
    if(input.empty())
      throw rd_cli::Usage_error("no input image given");
  }
  catch(const rd_cli::Usage_error& e)
  {
    if(*e.what())
      std::cerr << "rd_segment: " << e.what() << "\n";
    std::cerr << usage;
    return *e.what() ? 2 : 0;
  }
  catch(const std::exception& e)
  {
    std::cerr << "rd_segment: error: " << e.what() << "\n";
    return 2;
  }

  try
  {
    rd_cli::Stderr_progress_visitor visitor;
    visitor.tool = "rd_segment";
    visitor.quiet = quiet;
    const Voxel_image_3 image = read_image(input);
    for(const std::string& n : image.notices)
      visitor.on_notice(n);
    if(!quiet)
      std::cerr << "[rd_segment] " << image.name << ": " << image.dims[0] << " x " << image.dims[1] << " x "
                << image.dims[2] << " " << image.voxel_type << " voxels of " << image.spacing[0] << " x "
                << image.spacing[1] << " x " << image.spacing[2] << ", origin (" << image.origin[0] << ", "
                << image.origin[1] << ", " << image.origin[2] << ")\n";
    if(list)
    {
      std::vector<Image_selection_summary> rows;
      if(image.integral && (o.label || o.threshold || o.window))
        rows.push_back(summarize_selection(image, o)); // the one selection asked for
      else if(image.integral)
        rows = list_labels(image);
      else
      {
        const auto mm = std::minmax_element(image.values.begin(), image.values.end());
        std::printf("%s: gray-level image (%s), intensities from %g to %g\n", image.name.c_str(),
                    image.voxel_type.c_str(), double(*mm.first), double(*mm.second));
        if(o.threshold || o.window || o.label)
          rows.push_back(summarize_selection(image, o)); // a label of a gray image: as segment_image() takes it
        else
          std::printf("give --threshold T for the voxels, components, shells and genus of a selection\n");
      }
      if(!rows.empty())
      {
        std::printf("| %-26s | %10s | %10s | %6s | %5s | %9s |\n", "selection", "voxels", "components", "shells",
                    "genus", "Euler ch.");
        std::printf("|%s|%s|%s|%s|%s|%s|\n", std::string(28, '-').c_str(), std::string(12, '-').c_str(),
                    std::string(12, '-').c_str(), std::string(8, '-').c_str(), std::string(7, '-').c_str(),
                    std::string(11, '-').c_str());
        for(const auto& r : rows)
          std::printf("| %-26s | %10zu | %10zu | %6zu | %5ld | %9ld |\n", r.selection.c_str(), r.voxels, r.components,
                      r.shells, r.genus, r.euler_characteristic);
      }
      return 0;
    }
    const std::vector<std::string> methods =
        compare ? std::vector<std::string>{"balloon", "marching"} : std::vector<std::string>{o.method};
    std::vector<Segmentation_measures> measures;
    std::vector<std::string> ignored;
    const std::string wanted = compare ? internal::resolve_method(image, o, ignored) : o.method; // what --output gets
    for(const std::string& method : methods)
    {
      Image_segmentation_options om = o;
      om.method = method;
      visitor.prefix = method + ": ";
      Image_segmentation_report report;
      Surface_mesh_3 surface = rd_cli::segment(image, om, &report, visitor);
      for(const std::string& n : report.notices)
        visitor.on_notice(n);
      if(method == "balloon" && !quiet)
        std::cerr << "[rd_segment] balloon: " << report.balloon.iterations << " iterations, "
                  << report.balloon.remeshes << " re-meshings, " << report.balloon.rejected_moves
                  << " vertex moves undone, seed (" << report.balloon.seed[0] << ", " << report.balloon.seed[1]
                  << ", " << report.balloon.seed[2] << "), radius " << report.balloon.initial_radius << ", "
                  << report.balloon.fit_iterations << " iterations of the fit to the label\n";
      if(method == "balloon" && !quiet && o.balloon.pull_rounds > 0)
      {
        const Boundary_pull_report& p = report.balloon.pull;
        std::cerr << "[rd_segment] balloon: pull to the label boundary: " << p.rounds << " rounds; label points over "
                  << o.balloon.pull_distance << " voxels from the surface " << p.far_label_before << " -> "
                  << p.far_label_after << " (farthest " << p.label_to_surface_before << " -> " << p.label_to_surface_after
                  << "), surface vertices over it from the label " << p.far_surface_before << " -> " << p.far_surface_after
                  << "; "
                  << p.refined_faces << " faces refined, " << p.moved_vertices << " vertex moves kept, "
                  << p.rejected_moves << " undone\n";
      }
      if(!output.empty() && (!compare || (method == report.method && method == wanted)))
      {
        if(!CGAL::IO::write_OFF(output, surface, CGAL::parameters::stream_precision(17)))
          throw Output_error("cannot write '" + output + "'");
      }
      Segmentation_measures m = measure_segmentation(surface, image, om, samples);
      m.seconds = report.seconds;
      measures.push_back(m);
    }
    std::printf("| %-34s |", "surface");
    for(const std::string& m : methods)
      std::printf(" %12s |", m.c_str());
    std::printf("\n|%s|", std::string(36, '-').c_str());
    for(std::size_t i = 0; i < methods.size(); ++i)
      std::printf("%s|", std::string(14, '-').c_str());
    std::printf("\n| %-34s |", "vertices / faces");
    for(const auto& x : measures)
      std::printf(" %5zu/%6zu |", x.vertices, x.faces);
    std::printf("\n| %-34s |", "closed, manifold, no self-inters.");
    for(const auto& x : measures)
      std::printf(" %12s |", (x.closed && x.manifold && !x.self_intersecting) ? "yes" : "NO");
    std::printf("\n");
    using M = Segmentation_measures;
    print_row("min triangle angle (deg)", measures, &M::min_angle, " %12.2f |");
    print_row("mean triangle min angle (deg)", measures, &M::mean_min_angle, " %12.2f |");
    print_row("triangles with an angle < 30 deg", measures, &M::below_30, " %12.4f |");
    print_row("normal angle, mean (deg)", measures, &M::mean_normal_angle, " %12.2f |");
    print_row("normal angle, 95th pct (deg)", measures, &M::p95_normal_angle, " %12.2f |");
    print_row("normal angle, max (deg)", measures, &M::max_normal_angle, " %12.2f |");
    print_row("volume (mm^3)", measures, &M::volume, " %12.0f |");
    print_row("label voxel volume (mm^3)", measures, &M::label_volume, " %12.0f |");
    print_row("reference volume (mm^3)", measures, &M::reference_volume, " %12.0f |");
    print_row("volume error", measures, &M::volume_error, " %+12.4f |");
    print_row("Hausdorff to label boundary (vox)", measures, &M::hausdorff_voxels, " %12.3f |");
    print_row("  surface -> label boundary (vox)", measures, &M::surface_to_label, " %12.3f |");
    print_row("  label boundary -> surface (vox)", measures, &M::label_to_surface, " %12.3f |");
    print_row("  sample spacing (vox)", measures, &M::hausdorff_spacing, " %12.3f |");
    print_row("time (s)", measures, &M::seconds, " %12.2f |");
    return 0;
  }
  catch(const std::exception& e)
  {
    std::cerr << "rd_segment: error: " << e.what() << "\n";
    return 1;
  }
}
