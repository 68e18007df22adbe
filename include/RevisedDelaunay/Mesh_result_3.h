// What every mesher returns: the mesh, how the run ended, and what each step cost.
#ifndef REVISED_DELAUNAY_MESH_RESULT_3_H
#define REVISED_DELAUNAY_MESH_RESULT_3_H

#include <RevisedDelaunay/Mesher_visitor.h>
#include <RevisedDelaunay/Tetrahedral_mesh_3.h>

#include <RevisedDelaunay/internal/traits_of.h>

#include <string>
#include <utility>
#include <vector>

namespace RevisedDelaunay {

/// Wall time of one named step of a run, in seconds.
struct Stage_time
{
  std::string stage;
  double seconds;
};

template <class GT = CGAL::Exact_predicates_inexact_constructions_kernel>
struct Mesh_result_3
{
  using Geom_traits = GT;
  using Point_3 = typename GT::Point_3;
  Tetrahedral_mesh_3<GT> mesh;
  Mesh_status status = Mesh_status::success;
  std::vector<Stage_time> stage_times;
  /// Things the caller should know, such as a partial boundary snap.
  std::vector<std::string> notices;
  /*!
   * The facets and vertices of the surface the mesher was given that the
   * mesh does not keep (matched by exact coordinates), by index, sorted.
   * For the revised mesher with an optimized surface (`Surface_mode` other
   * than `none`) the indices are into that surface, the one it promises to
   * keep. Space-Disassembling and the traditional baseline promise no facet,
   * so for them these lists are information, not a failure.
   */
  std::vector<Index> missing_facets;
  std::vector<Index> missing_vertices;
  /// Why `status` is `failed`, in words (empty otherwise).
  std::string failure;

  double total_seconds() const
  {
    double s = 0;
    for(const Stage_time& t : stage_times)
      s += t.seconds;
    return s;
  }
};

} // namespace RevisedDelaunay

#endif // REVISED_DELAUNAY_MESH_RESULT_3_H
