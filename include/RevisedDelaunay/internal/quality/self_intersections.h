// Whether a triangle soup with shared vertices (the boundary of a
// tetrahedral mesh) crosses itself, with the traits' exact predicates.
#ifndef REVISED_DELAUNAY_INTERNAL_SELF_INTERSECTIONS_H
#define REVISED_DELAUNAY_INTERNAL_SELF_INTERSECTIONS_H

#include <RevisedDelaunay/Tetrahedral_mesh_3.h>

#include <CGAL/box_intersection_d.h>
#include <CGAL/tags.h>

#include <algorithm>
#include <array>
#include <mutex>
#include <utility>
#include <vector>

namespace RevisedDelaunay {
namespace internal {

/*!
 * The pairs of `triangles` (vertex triples into `points`) that meet other
 * than at what they share: candidate pairs by box intersection, then the
 * exact tests. Two triangles sharing an edge cross when they are coplanar
 * and folded onto each other; sharing one vertex, when an opposite edge
 * meets the other triangle; sharing nothing, when they touch at all.
 */
template <class GT, class Point>
std::vector<std::pair<std::size_t, std::size_t>> crossing_triangle_pairs(const std::vector<Point>& points,
                                                                         const std::vector<std::array<Index, 3>>& triangles)
{
  using Box = CGAL::Box_intersection_d::Box_with_handle_d<double, 3, std::size_t, CGAL::Box_intersection_d::ID_EXPLICIT>;
  using Triangle = typename GT::Triangle_3;
  using Segment = typename GT::Segment_3;
  std::vector<Box> boxes;
  boxes.reserve(triangles.size());
  for(std::size_t f = 0; f < triangles.size(); ++f)
  {
    const auto& t = triangles[f];
    boxes.emplace_back(points[t[0]].bbox() + points[t[1]].bbox() + points[t[2]].bbox(), f);
  }
  const GT gt;
  const auto do_intersect = gt.do_intersect_3_object();
  const auto coplanar = gt.coplanar_3_object();
  const auto coplanar_orientation = gt.coplanar_orientation_3_object();
  std::vector<std::pair<std::size_t, std::size_t>> out;
  std::mutex found;
  auto test = [&](const Box& bx, const Box& by) {
    const auto& a = triangles[bx.handle()];
    const auto& b = triangles[by.handle()];
    int shared = 0, ia = -1, ib = -1;
    for(int i = 0; i < 3; ++i)
      for(int j = 0; j < 3; ++j)
        if(a[i] == b[j])
        {
          ++shared;
          ia = i;
          ib = j;
        }
    const auto& P = points;
    bool hit = false;
    if(shared == 0)
      hit = do_intersect(Triangle(P[a[0]], P[a[1]], P[a[2]]), Triangle(P[b[0]], P[b[1]], P[b[2]]));
    else if(shared == 1)
    {
      const Index q = a[(ia + 1) % 3], r = a[(ia + 2) % 3], s = b[(ib + 1) % 3], t = b[(ib + 2) % 3];
      hit = do_intersect(Segment(P[q], P[r]), Triangle(P[b[0]], P[b[1]], P[b[2]])) ||
            do_intersect(Segment(P[s], P[t]), Triangle(P[a[0]], P[a[1]], P[a[2]]));
    }
    else if(shared == 2)
    {
      Index p = no_index, q = no_index, r = no_index, s = no_index;
      for(int i = 0; i < 3; ++i)
      {
        if(a[i] != b[0] && a[i] != b[1] && a[i] != b[2])
          r = a[i];
        else
          (p == no_index ? p : q) = a[i];
        if(b[i] != a[0] && b[i] != a[1] && b[i] != a[2])
          s = b[i];
      }
      hit = coplanar(P[p], P[q], P[r], P[s]) && coplanar_orientation(P[p], P[q], P[r], P[s]) == CGAL::POSITIVE;
    }
    if(hit)
    {
      const std::lock_guard<std::mutex> lock(found);
      out.emplace_back(std::min(bx.handle(), by.handle()), std::max(bx.handle(), by.handle()));
    }
  };
  // On every core with TBB; the pairs are sorted, so the answer is the same
  // whatever the number of threads (hits are rare: the lock costs nothing).
  CGAL::box_self_intersection_d<CGAL::Parallel_if_available_tag>(boxes.begin(), boxes.end(), test);
  std::sort(out.begin(), out.end());
  return out;
}

} // namespace internal
} // namespace RevisedDelaunay

#endif // REVISED_DELAUNAY_INTERNAL_SELF_INTERSECTIONS_H
