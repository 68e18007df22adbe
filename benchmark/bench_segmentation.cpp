// From the image to the mesh (paper §3.1, §4 Fig. 10):
// - the two segmentations of CGAL's liver.inr.gz (label 255): balloon (with
//   its butterfly round) and the marching iso-surface (remeshed), defaults;
// - CGAL's skull_2.9.inr at the iso-value 2.9 (issue 17): the revised mesher
//   on the iso-surface, from reading the image to the mesh, against
//   make_mesh_3 on a gray-image domain as CGAL's example mesh_3D_gray_image
//   runs it, its sizes scaled to the same tet count; and Space-Disassembling
//   straight from the image against Space-Disassembling on the iso-surface
//   (volume against the trilinear iso-surface's, Hausdorff distance to it).
#include "../examples/baselines.h"

#include <RevisedDelaunay/Image_inside_oracle_3.h>
#include <RevisedDelaunay/compute_quality_3.h>
#include <RevisedDelaunay/revised_delaunay_mesh_3.h>
#include <RevisedDelaunay/space_disassembling_mesh_3.h>
#include <RevisedDelaunay/surface_from_image.h>

#include <CGAL/Image_3.h>
#include <CGAL/Labeled_mesh_domain_3.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>

#include <benchmark/benchmark.h>

#include <chrono>
#include <filesystem>
#include <string>

namespace {

namespace RD = RevisedDelaunay;

const RD::Voxel_image_3* image(const std::string& name)
{
  static std::map<std::string, RD::Voxel_image_3> cache;
  auto it = cache.find(name);
  if(it == cache.end())
  {
    const std::string path = std::string(RD_DATA_DIR) + "/images/" + name;
    it = cache.emplace(name, std::filesystem::exists(path) ? RD::read_image(path) : RD::Voxel_image_3{}).first;
  }
  return it->second.size() ? &it->second : nullptr;
}

void run(benchmark::State& state, const char* method)
{
  const RD::Voxel_image_3* liver = image("liver.inr.gz");
  if(!liver)
  {
    state.SkipWithError("liver.inr.gz not found");
    return;
  }
  RD::Image_segmentation_options o;
  o.label = 255;
  o.method = method;
  std::size_t faces = 0;
  for(auto _ : state)
  {
    const RD::Surface_mesh_3 sm = RD::segment_image(*liver, o);
    faces = num_faces(sm);
    benchmark::DoNotOptimize(faces);
  }
  state.counters["faces"] = double(faces);
}

void BM_balloon_liver(benchmark::State& state) { run(state, "balloon"); }
void BM_marching_liver(benchmark::State& state) { run(state, "marching"); }

// ---------------------------------------------------------------------------
// The skull

/*!
 * Runs `CGAL::make_mesh_3` on a gray-level image domain of the image file
 * `path` at `iso_value`, as CGAL's example `mesh_3D_gray_image` does (the
 * domain is where the trilinear intensity exceeds the iso-value; facet angle
 * 30, facet size 6 s, facet distance 2 s, radius-edge ratio 3, cell size 8 s,
 * the default perturb and exude), s being 1 or, with a `target.tets`, rescaled
 * as in `run_mesh_3()` (examples/baselines.h) until the tet count matches. Its time is one run's,
 * from reading the image to the mesh. Exceptions become a failed result.
 */
RD::baselines::Baseline_result run_mesh_3_gray_image(const std::string& path, double iso_value,
                                                     const RD::baselines::Tet_count_target& target = {})
{
  using namespace RD::baselines;
  using Domain = CGAL::Labeled_mesh_domain_3<Kernel>;
  using Tr = CGAL::Mesh_triangulation_3<Domain, CGAL::Default, CGAL::Sequential_tag>::type;
  using C3t3 = CGAL::Mesh_complex_3_in_triangulation_3<Tr>;
  try
  {
    return detail::match_tet_count(target, [&](double scale) {
      Baseline_result r;
      const auto start = std::chrono::steady_clock::now();
      CGAL::Image_3 image;
      if(!image.read(path))
        throw std::runtime_error("CGAL::Image_3 cannot read '" + path + "'");
      Domain domain = Domain::create_gray_image_mesh_domain(image, float(iso_value), 0.f);
      CGAL::Mesh_criteria_3<Tr> criteria(CGAL::parameters::facet_angle = 30, CGAL::parameters::facet_size = 6 * scale,
                                         CGAL::parameters::facet_distance = 2 * scale,
                                         CGAL::parameters::cell_radius_edge_ratio = 3,
                                         CGAL::parameters::cell_size = 8 * scale);
      const C3t3 c3t3 = CGAL::make_mesh_3<C3t3>(domain, criteria);
      r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      r.mesh = mesh_from_c3t3(c3t3);
      if(r.mesh.cells.empty())
        throw std::runtime_error("Mesh_3 produced no cell in the complex");
      r.status = Run_status::ok;
      std::ostringstream cmd;
      cmd.imbue(std::locale::classic());
      cmd.precision(4);
      cmd << "make_mesh_3(gray image domain, iso " << iso_value << ", facet_angle=30, facet_size=" << 6 * scale
          << ", facet_distance=" << 2 * scale << ", cell_radius_edge_ratio=3, cell_size=" << 8 * scale << ")";
      r.command = cmd.str();
      return r;
    });
  }
  catch(const std::exception& e)
  {
    RD::baselines::Baseline_result r;
    r.status = RD::baselines::Run_status::failed;
    r.message = e.what();
    return r;
  }
}


const std::string skull_path = std::string(RD_DATA_DIR) + "/images/skull_2.9.inr";

RD::Image_segmentation_options skull_options()
{
  RD::Image_segmentation_options o;
  o.threshold = 2.9;
  o.method = "auto"; // the marching iso-surface: the skull is not genus 0
  return o;
}

struct Skull_run
{
  RD::Tetrahedral_mesh_3<> mesh;
  double seconds = 0;
};

/// The revised mesher at g = 20, from reading the image to the mesh.
Skull_run revised_skull()
{
  const auto start = std::chrono::steady_clock::now();
  const RD::Voxel_image_3 im = RD::read_image(skull_path);
  const RD::Surface_mesh_3 sm = RD::segment_image(im, skull_options());
  RD::Revised_delaunay_options o;
  o.granularity = 20;
  Skull_run r;
  r.mesh = RD::revised_delaunay_mesh_3(sm, o).mesh;
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return r;
}

const Skull_run& revised_skull_once()
{
  static const Skull_run r = revised_skull();
  return r;
}

void quality_counters(benchmark::State& state, const RD::Tetrahedral_mesh_3<>& mesh, double seconds)
{
  const RD::Quality_report q = RD::compute_quality_3(mesh, static_cast<const RD::Surface_mesh_3*>(nullptr));
  state.counters["tets"] = double(mesh.cells.size());
  state.counters["tets_per_s"] = double(mesh.cells.size()) / seconds;
  state.counters["min_dihedral"] = q.min_dihedral;
  state.counters["tets_below_5deg"] = double(q.slivers_min_dihedral_below_5);
  state.counters["valid"] = q.validity.is_valid() ? 1 : 0;
}

void BM_skull_revised_from_image(benchmark::State& state)
{
  if(!std::filesystem::exists(skull_path))
    return state.SkipWithError("skull_2.9.inr not found");
  Skull_run r;
  for(auto _ : state)
  {
    r = revised_skull();
    state.SetIterationTime(r.seconds);
  }
  quality_counters(state, r.mesh, r.seconds);
}

void BM_skull_mesh_3_gray_image(benchmark::State& state)
{
  if(!std::filesystem::exists(skull_path))
    return state.SkipWithError("skull_2.9.inr not found");
  const Skull_run& revised = revised_skull_once();
  RD::baselines::Tet_count_target target;
  target.tets = revised.mesh.cells.size();
  target.tolerance = 0.1;
  RD::baselines::Baseline_result r;
  for(auto _ : state)
  {
    r = run_mesh_3_gray_image(skull_path, 2.9, target);
    if(r.status != RD::baselines::Run_status::ok)
      return state.SkipWithError(("Mesh_3 failed: " + r.message).c_str());
    state.SetIterationTime(r.seconds);
  }
  quality_counters(state, r.mesh, r.seconds);
  state.counters["revised_tets"] = double(revised.mesh.cells.size());
  state.counters["revised_seconds"] = revised.seconds;
  state.counters["revised_speedup"] = r.seconds / revised.seconds; // Mesh_3's time over the revised mesher's
  state.SetLabel(r.command);
}

/// The closed boundary of a tet mesh as a surface.
RD::Surface_mesh_3 boundary_surface(const RD::Tetrahedral_mesh_3<>& mesh)
{
  std::vector<RD::Surface_kernel::Point_3> points(mesh.points.begin(), mesh.points.end());
  std::vector<std::array<std::size_t, 3>> faces;
  for(const auto& b : mesh.boundary)
    faces.push_back({{std::size_t(b.vertices[0]), std::size_t(b.vertices[1]), std::size_t(b.vertices[2])}});
  RD::Surface_mesh_3 sm;
  CGAL::Polygon_mesh_processing::polygon_soup_to_polygon_mesh(points, faces, sm);
  return sm;
}

void space_counters(benchmark::State& state, const RD::Tetrahedral_mesh_3<>& mesh, double seconds)
{
  const RD::Voxel_image_3* im = image("skull_2.9.inr");
  RD::Image_segmentation_options o = skull_options();
  o.method = "marching";
  const RD::Segmentation_measures m = RD::measure_segmentation(boundary_surface(mesh), *im, o);
  quality_counters(state, mesh, seconds);
  state.counters["volume_error"] = m.volume_error; // against the trilinear iso-surface's
  state.counters["hausdorff_voxels"] = m.hausdorff_voxels;
}

/// Space-Disassembling at g = state.range(0) on the skull, `mesh(image, options)`
/// timed from reading the image.
template <class Mesher>
void run_space(benchmark::State& state, const Mesher& mesh_of)
{
  if(!std::filesystem::exists(skull_path))
    return state.SkipWithError("skull_2.9.inr not found");
  RD::Space_disassembling_options so;
  so.granularity = int(state.range(0));
  RD::Tetrahedral_mesh_3<> mesh;
  double seconds = 0;
  for(auto _ : state)
  {
    const auto start = std::chrono::steady_clock::now();
    const RD::Voxel_image_3 im = RD::read_image(skull_path);
    mesh = mesh_of(im, so);
    seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    state.SetIterationTime(seconds);
  }
  space_counters(state, mesh, seconds);
}

void BM_skull_space_from_image(benchmark::State& state)
{
  run_space(state, [](const RD::Voxel_image_3& im, const RD::Space_disassembling_options& so) {
    const auto oracle = RD::make_image_inside_oracle_3(im, skull_options());
    return RD::space_disassembling_mesh_3_with_oracle(oracle, so).mesh;
  });
}

void BM_skull_space_on_iso_surface(benchmark::State& state)
{
  run_space(state, [](const RD::Voxel_image_3& im, const RD::Space_disassembling_options& so) {
    return RD::space_disassembling_mesh_3(RD::segment_image(im, skull_options()), so).mesh;
  });
}

} // namespace

BENCHMARK(BM_balloon_liver)->Unit(benchmark::kSecond)->Iterations(1);
BENCHMARK(BM_marching_liver)->Unit(benchmark::kSecond)->Iterations(1);
BENCHMARK(BM_skull_revised_from_image)->Unit(benchmark::kSecond)->UseManualTime()->Iterations(3);
BENCHMARK(BM_skull_mesh_3_gray_image)->Unit(benchmark::kSecond)->UseManualTime()->Iterations(1);
BENCHMARK(BM_skull_space_from_image)->Arg(20)->Arg(40)->Unit(benchmark::kSecond)->UseManualTime()->Iterations(3);
BENCHMARK(BM_skull_space_on_iso_surface)->Arg(20)->Arg(40)->Unit(benchmark::kSecond)->UseManualTime()->Iterations(3);
BENCHMARK_MAIN();
