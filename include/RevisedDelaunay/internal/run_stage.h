// One step of a mesher: polled for cancellation, timed, told to the visitor.
#ifndef REVISED_DELAUNAY_INTERNAL_RUN_STAGE_H
#define REVISED_DELAUNAY_INTERNAL_RUN_STAGE_H

#include <RevisedDelaunay/Mesh_result_3.h>

#include <CGAL/Real_timer.h>

namespace RevisedDelaunay {
namespace internal {

/*!
 * Runs `f()` as the stage `name`: returns false without running it when the
 * visitor asks to stop, else brackets it with `on_stage_begin/end`, records
 * its wall time in `result.stage_times` and returns what `f()` returned.
 */
template <class GT, class Visitor, class F>
bool run_stage(Visitor& visitor, Mesh_result_3<GT>& result, const char* name, F&& f)
{
  if(visitor.should_stop())
    return false;
  visitor.on_stage_begin(name);
  CGAL::Real_timer timer;
  timer.start();
  const bool ok = f();
  timer.stop();
  visitor.on_stage_end(name, timer.time());
  result.stage_times.push_back({name, timer.time()});
  return ok;
}

} // namespace internal
} // namespace RevisedDelaunay

#endif // REVISED_DELAUNAY_INTERNAL_RUN_STAGE_H
