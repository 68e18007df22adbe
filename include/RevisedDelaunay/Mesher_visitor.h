// Progress and cancellation hooks of the meshers.
#ifndef REVISED_DELAUNAY_MESHER_VISITOR_H
#define REVISED_DELAUNAY_MESHER_VISITOR_H

#include <cstddef>
#include <string>

namespace RevisedDelaunay {

/*!
 * \brief The visitor concept, with hooks that do nothing.
 *
 * Derive from it (or write a class with the same members) and pass it to a
 * mesher by reference; the mesher calls the hooks as it goes. The library
 * itself never prints: a CLI's visitor does.
 * - `on_stage_begin(stage)` / `on_stage_end(stage, seconds)` bracket each step;
 * - `on_progress(stage, done, total)` is called now and then inside long steps;
 * - `on_notice(text)` reports something the caller should know (an input
 *   facet flipped, holes filled);
 * - `should_stop()` is polled; returning true cancels the run, which then
 *   ends with `Mesh_status::cancelled`.
 */
struct Default_mesher_visitor
{
  void on_stage_begin(const char* /*stage*/) {}
  void on_stage_end(const char* /*stage*/, double /*seconds*/) {}
  void on_progress(const char* /*stage*/, std::size_t /*done*/, std::size_t /*total*/) {}
  void on_notice(const std::string& /*text*/) {}
  bool should_stop() const { return false; }
};

/// How a mesher run ended.
enum class Mesh_status
{
  success,
  cancelled,
  failed
};

inline const char* to_string(Mesh_status s)
{
  switch(s)
  {
  case Mesh_status::success: return "success";
  case Mesh_status::cancelled: return "cancelled";
  default: return "failed";
  }
}

} // namespace RevisedDelaunay

#endif // REVISED_DELAUNAY_MESHER_VISITOR_H
