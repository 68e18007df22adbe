// Which geometric traits a mesher runs with when the caller leaves them to
// `CGAL::Default`: the kernel of the surface's points, or the oracle's own.
#ifndef REVISED_DELAUNAY_INTERNAL_TRAITS_OF_H
#define REVISED_DELAUNAY_INTERNAL_TRAITS_OF_H

#include <CGAL/Default.h>
#include <CGAL/Kernel_traits.h>
#include <CGAL/boost/graph/properties.h>

namespace RevisedDelaunay {
namespace internal {

/// The point type of a triangle mesh (its vertex point map's values).
template <class TriangleMesh>
using Point_of_mesh = typename boost::property_traits<
    typename boost::property_map<TriangleMesh, CGAL::vertex_point_t>::const_type>::value_type;

/// The kernel of a triangle mesh's points.
template <class TriangleMesh>
using Kernel_of_mesh = typename CGAL::Kernel_traits<Point_of_mesh<TriangleMesh>>::Kernel;

/// `GT`, or for `CGAL::Default` the kernel of the surface's points.
template <class GT, class TriangleMesh>
using Traits_of_mesh = typename CGAL::Default::Get<GT, Kernel_of_mesh<TriangleMesh>>::type;

/// `GT`, or for `CGAL::Default` the oracle's `Geom_traits`.
template <class GT, class InsideOracle>
using Traits_of_oracle = typename CGAL::Default::Get<GT, typename InsideOracle::Geom_traits>::type;

} // namespace internal
} // namespace RevisedDelaunay

#endif // REVISED_DELAUNAY_INTERNAL_TRAITS_OF_H
