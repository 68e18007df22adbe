// The coordinate range the meshers support (Errors.h), checked on a box.
#ifndef REVISED_DELAUNAY_INTERNAL_COORDINATE_RANGE_H
#define REVISED_DELAUNAY_INTERNAL_COORDINATE_RANGE_H

#include <RevisedDelaunay/Errors.h>

#include <CGAL/Bbox_3.h>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>

namespace RevisedDelaunay {
namespace internal {

/*!
 * \brief Throws `coordinates_out_of_range` unless the box is within the
 * supported range (`max_coordinate`, `min_extent` in Errors.h).
 */
inline void check_coordinate_range(const CGAL::Bbox_3& box, const std::string& label)
{
  const double extent = std::max({box.xmax() - box.xmin(), box.ymax() - box.ymin(), box.zmax() - box.zmin()});
  const double largest = std::max({std::abs(box.xmin()), std::abs(box.xmax()), std::abs(box.ymin()),
                                   std::abs(box.ymax()), std::abs(box.zmin()), std::abs(box.zmax())});
  if(largest <= max_coordinate && extent >= min_extent)
    return;
  std::ostringstream os;
  os << label << " is out of the supported coordinate range: ";
  if(largest > max_coordinate)
    os << "a coordinate of magnitude " << largest << " exceeds " << max_coordinate;
  else
    os << "its bounding box's longest side " << extent << " is below " << min_extent;
  os << " (supported: |coordinates| <= " << max_coordinate << ", longest side >= " << min_extent
     << "); scale the input into the range";
  throw Input_error(Input_error_kind::coordinates_out_of_range, os.str());
}

} // namespace internal
} // namespace RevisedDelaunay

#endif // REVISED_DELAUNAY_INTERNAL_COORDINATE_RANGE_H
