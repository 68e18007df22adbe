// The surface type the meshers take: one definition for the whole library.
#ifndef REVISED_DELAUNAY_SURFACE_MESH_3_H
#define REVISED_DELAUNAY_SURFACE_MESH_3_H

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>

namespace RevisedDelaunay {

/// Kernel of the surfaces handed to the meshers.
using Surface_kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
/// A checked input surface: closed, manifold, triangulated, each shell
/// oriented by its nesting (outward; a cavity's into the cavity)
/// (see `read_surface()` and `prepare_surface()`).
using Surface_mesh_3 = CGAL::Surface_mesh<Surface_kernel::Point_3>;

} // namespace RevisedDelaunay

#endif // REVISED_DELAUNAY_SURFACE_MESH_3_H
