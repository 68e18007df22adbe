// An inside oracle straight from a medical image, with no triangle surface:
// Space-Disassembling from the image, as the paper meshes its craniofacial
// case (§4, Fig. 10).
#ifndef REVISED_DELAUNAY_IMAGE_INSIDE_ORACLE_3_H
#define REVISED_DELAUNAY_IMAGE_INSIDE_ORACLE_3_H

#include <RevisedDelaunay/Implicit_inside_oracle_3.h>
#include <RevisedDelaunay/read_image.h>
#include <RevisedDelaunay/surface_from_image.h>

#include <CGAL/Bbox_3.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <memory>
#include <string>
#include <vector>

namespace RevisedDelaunay {

/*!
 * \brief The organ of an image as a level set: inside where the trilinear
 * interpolant of the intensities is at or above the threshold or, for a
 * label or a window, where that of the selection's mask is at least 0.5 (the
 * label boundary halfway between inside and outside voxel centres, the one
 * of the marching surface). Every component is inside; nothing is dropped.
 *
 * Copies share the cropped volume, so the functor is cheap to pass by value.
 */
template <class GT>
class Image_level_set
{
public:
  Image_level_set(const Voxel_image_3& image, const Image_segmentation_options& selection)
  {
    Image_segmentation_options o = selection;
    o.method = "marching"; // every component, and the intensities of a threshold
    o.check_topology = false;
    o.seed_point.reset(); // only the selection matters
    Image_segmentation_report r;
    auto organ = internal::prepare_organ(image, o, r);
    m_volume = std::make_shared<const internal::Label_volume>(std::move(organ.volume));
    m_field = std::make_shared<const std::vector<float>>(internal::level_field(*m_volume));
    m_selection = r.selection;
    m_notices = r.notices;
  }

  bool operator()(const typename GT::Point_3& p) const { return value(p) >= m_volume->level; }

  /// The interpolant at `p` (below the level outside the crop).
  double value(const typename GT::Point_3& p) const
  {
    const internal::Label_volume& v = *m_volume;
    double u[3] = {(CGAL::to_double(p.x()) - v.origin[0]) / v.spacing[0],
                   (CGAL::to_double(p.y()) - v.origin[1]) / v.spacing[1],
                   (CGAL::to_double(p.z()) - v.origin[2]) / v.spacing[2]};
    for(int a = 0; a < 3; ++a)
      if(!(u[a] >= 0 && u[a] <= double(v.n[a] - 1)))
        return v.level - 1; // outside the crop: outside the organ
    return internal::trilinear_at(v, *m_field, u);
  }

  /// The crop's box of voxel centres: the organ with a margin of empty voxels.
  CGAL::Bbox_3 bbox() const
  {
    const internal::Label_volume& v = *m_volume;
    return CGAL::Bbox_3(v.origin[0], v.origin[1], v.origin[2], v.origin[0] + double(v.n[0] - 1) * v.spacing[0],
                        v.origin[1] + double(v.n[1] - 1) * v.spacing[1], v.origin[2] + double(v.n[2] - 1) * v.spacing[2]);
  }

  const std::string& selection() const { return m_selection; }
  /// What the selection's preparation noticed (e.g. a label asked of a float image).
  const std::vector<std::string>& notices() const { return m_notices; }
  const internal::Label_volume& volume() const { return *m_volume; }

private:
  std::shared_ptr<const internal::Label_volume> m_volume;
  std::shared_ptr<const std::vector<float>> m_field;
  std::string m_selection;
  std::vector<std::string> m_notices;
};

/// The oracle Space-Disassembling takes: functor-only (doc/space_disassembling.md, "Functor-only oracles").
template <class GT = CGAL::Exact_predicates_inexact_constructions_kernel>
using Image_inside_oracle_3 = Implicit_inside_oracle_3<GT, Image_level_set<GT>>;

/*!
 * \brief The inside oracle of the organ `selection` picks in `image` (its
 * label, threshold or window; the other options are ignored): cube corners
 * are classified by the interpolant, and boundary vertices snap to its level
 * by `bisection_steps` halvings along the grid edges.
 * \throws Input_error as `segment_image()` does for the selection.
 */
template <class GT = CGAL::Exact_predicates_inexact_constructions_kernel>
Image_inside_oracle_3<GT> make_image_inside_oracle_3(const Voxel_image_3& image,
                                                     const Image_segmentation_options& selection,
                                                     int bisection_steps = 40)
{
  Image_level_set<GT> f(image, selection);
  const CGAL::Bbox_3 box = f.bbox();
  return Image_inside_oracle_3<GT>(std::move(f), box, bisection_steps);
}

} // namespace RevisedDelaunay

#endif // REVISED_DELAUNAY_IMAGE_INSIDE_ORACLE_3_H
