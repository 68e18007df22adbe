// Times the two segmentations of CGAL's liver.inr.gz (label 255): balloon
// (paper §3.1) and the marching iso-surface, both with one butterfly round.
#include <RevisedDelaunay/surface_from_image.h>

#include <benchmark/benchmark.h>

#include <filesystem>
#include <string>

namespace {

const RevisedDelaunay::Voxel_image_3* liver()
{
  static const std::string path = RD_DATA_DIR "/images/liver.inr.gz";
  static const RevisedDelaunay::Voxel_image_3 image =
      std::filesystem::exists(path) ? RevisedDelaunay::read_image(path) : RevisedDelaunay::Voxel_image_3{};
  return image.size() ? &image : nullptr;
}

void run(benchmark::State& state, const char* method)
{
  const RevisedDelaunay::Voxel_image_3* image = liver();
  if(!image)
  {
    state.SkipWithError("liver.inr.gz not found");
    return;
  }
  RevisedDelaunay::Image_segmentation_options o;
  o.label = 255;
  o.method = method;
  std::size_t faces = 0;
  for(auto _ : state)
  {
    const RevisedDelaunay::Surface_mesh_3 sm = RevisedDelaunay::segment_image(*image, o);
    faces = num_faces(sm);
    benchmark::DoNotOptimize(faces);
  }
  state.counters["faces"] = double(faces);
}

void BM_balloon_liver(benchmark::State& state) { run(state, "balloon"); }
void BM_marching_liver(benchmark::State& state) { run(state, "marching"); }

} // namespace

BENCHMARK(BM_balloon_liver)->Unit(benchmark::kSecond)->Iterations(1);
BENCHMARK(BM_marching_liver)->Unit(benchmark::kSecond)->Iterations(1);
BENCHMARK_MAIN();
