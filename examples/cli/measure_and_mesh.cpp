// The rest of cli_meshers.h: Space-Disassembling, the traditional baseline,
// the quality report, the simulation figures and the image segmentation.
#include "../cli_meshers.h"

#include <RevisedDelaunay/internal/quality/validation.h>

namespace rd_cli {

namespace RD = RevisedDelaunay;

Mesh_result mesh_space(const RD::Surface_mesh_3& surface, const RD::Space_disassembling_options& options,
                       Stderr_progress_visitor& visitor)
{
  return RD::space_disassembling_mesh_3(surface, options, visitor);
}

Mesh_result mesh_space(const RD::Image_inside_oracle_3<>& oracle, const RD::Space_disassembling_options& options,
                       Stderr_progress_visitor& visitor)
{
  return RD::space_disassembling_mesh_3_with_oracle(oracle, options, visitor);
}

Mesh_result mesh_traditional(const RD::Surface_mesh_3& surface, const RD::Traditional_delaunay_options& options,
                             Stderr_progress_visitor& visitor)
{
  return RD::traditional_delaunay_mesh_3(surface, options, visitor);
}

RD::Quality_report quality(const Mesh& mesh, const RD::Surface_mesh_3* input, const RD::Quality_options& options)
{
  return RD::compute_quality_3(mesh, input, options);
}

RD::Mesh_validity validity(const Mesh& mesh) { return RD::check_validity(mesh); }

RD::Simulation_fitness fitness(const Mesh& mesh, const RD::Soft_tissue_material& material,
                               const RD::Simulation_fitness_options& options, Stderr_progress_visitor& visitor)
{
  return RD::compute_simulation_fitness_3(mesh, material, options, visitor);
}

RD::Surface_mesh_3 segment(const RD::Voxel_image_3& image, const RD::Image_segmentation_options& options,
                           RD::Image_segmentation_report* report, Stderr_progress_visitor& visitor)
{
  return RD::segment_image(image, options, report, visitor);
}

} // namespace rd_cli
