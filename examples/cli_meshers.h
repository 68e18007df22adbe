// The command-line tools' meshers, quality check, simulation figures and
// image segmentation, each compiled once for every tool (examples/cli/).
// A tool that called the library's templates itself would instantiate the
// whole mesher again: rd_mesh, rd_compare and rd_corpus took 149, 205 and
// 126 s to compile that way, 51, 78 and 43 s now (scripts/compile-times,
// session 20). These
// are the library's calls with the tools' types (EPICK, Surface_mesh_3, the
// stderr visitor), nothing more; the design snippets (rd_exact_kernel,
// rd_counting_policy, rd_implicit_oracle) call the templates directly.
#ifndef REVISED_DELAUNAY_EXAMPLES_CLI_MESHERS_H
#define REVISED_DELAUNAY_EXAMPLES_CLI_MESHERS_H

#include "cli_common.h"
#include "cli_policies.h"
#include "cli_read_surface.h"

#include <RevisedDelaunay/Image_inside_oracle_3.h>
#include <RevisedDelaunay/Mesh_result_3.h>
#include <RevisedDelaunay/Surface_mesh_3.h>
#include <RevisedDelaunay/compute_quality_3.h>
#include <RevisedDelaunay/compute_simulation_fitness_3.h>
#include <RevisedDelaunay/read_image.h>
#include <RevisedDelaunay/revised_delaunay_mesh_3.h>
#include <RevisedDelaunay/space_disassembling_mesh_3.h>
#include <RevisedDelaunay/surface_from_image.h>
#include <RevisedDelaunay/traditional_delaunay_mesh_3.h>

namespace rd_cli {

using Mesh_result = RevisedDelaunay::Mesh_result_3<>;
using Mesh = RevisedDelaunay::Tetrahedral_mesh_3<>;

/// `revised_delaunay_mesh_3` with the core's policies the command line names
/// (cli_policies.h). \throws std::invalid_argument for an unknown name.
Mesh_result mesh_revised(const RevisedDelaunay::Surface_mesh_3& surface,
                         const RevisedDelaunay::Revised_delaunay_options& options,
                         const RevisedDelaunay::cli::Policy_choice& policies, Stderr_progress_visitor& visitor);

Mesh_result mesh_space(const RevisedDelaunay::Surface_mesh_3& surface,
                       const RevisedDelaunay::Space_disassembling_options& options, Stderr_progress_visitor& visitor);

/// Space-Disassembling straight from an image, through its inside oracle.
Mesh_result mesh_space(const RevisedDelaunay::Image_inside_oracle_3<>& oracle,
                       const RevisedDelaunay::Space_disassembling_options& options, Stderr_progress_visitor& visitor);

Mesh_result mesh_traditional(const RevisedDelaunay::Surface_mesh_3& surface,
                             const RevisedDelaunay::Traditional_delaunay_options& options,
                             Stderr_progress_visitor& visitor);

RevisedDelaunay::Quality_report quality(const Mesh& mesh, const RevisedDelaunay::Surface_mesh_3* input,
                                        const RevisedDelaunay::Quality_options& options = {});

RevisedDelaunay::Mesh_validity validity(const Mesh& mesh);

RevisedDelaunay::Simulation_fitness fitness(const Mesh& mesh, const RevisedDelaunay::Soft_tissue_material& material,
                                            const RevisedDelaunay::Simulation_fitness_options& options,
                                            Stderr_progress_visitor& visitor);

RevisedDelaunay::Surface_mesh_3 segment(const RevisedDelaunay::Voxel_image_3& image,
                                        const RevisedDelaunay::Image_segmentation_options& options,
                                        RevisedDelaunay::Image_segmentation_report* report,
                                        Stderr_progress_visitor& visitor);

} // namespace rd_cli

#endif // REVISED_DELAUNAY_EXAMPLES_CLI_MESHERS_H
