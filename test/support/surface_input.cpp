// The image segmentation, which ends with the input check, compiled once for
// the tests (test_support.h).
#include "../test_support.h"

namespace rd_test {

RevisedDelaunay::Surface_mesh_3 segment_image(const RevisedDelaunay::Voxel_image_3& image,
                                              const RevisedDelaunay::Image_segmentation_options& options,
                                              RevisedDelaunay::Image_segmentation_report* report)
{
  return RevisedDelaunay::segment_image(image, options, report);
}

} // namespace rd_test
