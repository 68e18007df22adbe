// From a medical image to a closed triangle surface of one organ (paper
// §3.1): balloon segmentation (genus 0) smoothed by butterfly subdivision, or
// the marching iso-surface (any topology: a skull) remeshed onto its level,
// and the measures that compare them (the paper's Fig. 4).
#ifndef REVISED_DELAUNAY_SURFACE_FROM_IMAGE_H
#define REVISED_DELAUNAY_SURFACE_FROM_IMAGE_H

#include <RevisedDelaunay/Errors.h>
#include <RevisedDelaunay/Mesher_visitor.h>
#include <RevisedDelaunay/Surface_mesh_3.h>
#include <RevisedDelaunay/butterfly_subdivision.h>
#include <RevisedDelaunay/internal/image/balloon.h>
#include <RevisedDelaunay/internal/image/iso_surface.h>
#include <RevisedDelaunay/internal/quality/hausdorff.h>
#include <RevisedDelaunay/internal/image/label_volume.h>
#include <RevisedDelaunay/read_image.h>
#include <RevisedDelaunay/read_surface.h>

#include <CGAL/Polygon_mesh_processing/connected_components.h>
#include <CGAL/Polygon_mesh_processing/measure.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <CGAL/Real_timer.h>
#include <CGAL/boost/graph/helpers.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <optional>
#include <string>
#include <type_traits>
#include <vector>

namespace RevisedDelaunay {

/// How to get the organ's surface from an image.
struct Image_segmentation_options
{
  /// Labelled image: the organ is the voxels of this value.
  std::optional<long> label;
  /// Gray-level image: the organ is the voxels at or above this intensity ...
  std::optional<double> threshold;
  /// ... or within this window [lo, hi].
  std::optional<std::array<double, 2>> window;
  /// "balloon" (paper §3.1; genus 0), "marching" (the iso-surface, any
  /// topology: for a threshold, of the trilinear interpolant of the
  /// intensities; for a label or a window, of the label's mask), or "auto":
  /// the balloon if the organ (its largest component) is genus 0, else
  /// marching, with a notice.
  std::string method = "balloon";
  /// Where the balloon starts, in world units; default: the deepest voxel of
  /// the organ (largest distance to the outside).
  std::optional<std::array<double, 3>> seed_point;
  /// Edge length of the balloon, or of the remeshed iso-surface, before
  /// subdivision (world units); 0: twice the mean voxel spacing for the
  /// balloon, 1.25 times for the iso-surface (a longer edge cuts off the thin
  /// parts of a bone: more than a voxel from the iso-surface on the skull).
  double target_edge_length = 0;
  /// marching: components of the iso-surface enclosing fewer voxel volumes
  /// than this are dropped (noise; a cavity that small is filled).
  double min_component_voxels = 8;
  /// marching: rounds of isotropic remeshing to the edge length, each vertex
  /// then projected back onto the level (0: the raw marching surface).
  int remesh_iterations = 3;
  /// Rounds of butterfly subdivision applied to either surface (the smoothing of paper §3.1);
  /// -1: the method's own, 1 for the balloon (paper §3.1) and 0 for the
  /// iso-surface (remeshed at the voxels' resolution already: a round halves
  /// its edges below a voxel and makes four times the triangles).
  int butterfly_rounds = -1;
  /// balloon: refuse an organ that is not genus 0 (the balloon cannot
  /// represent it). The marching surface takes any topology.
  bool check_topology = true;
  /// The balloon's forces and schedule (its target_edge_length is ignored).
  Balloon_parameters balloon;
};

/// What the segmentation found and did.
struct Image_segmentation_report
{
  std::vector<std::string> notices;
  std::string selection;         ///< e.g. "label 255"
  std::string method;            ///< the method used ("auto" resolved)
  std::size_t voxels = 0;        ///< voxels of the organ (the component kept)
  std::size_t components = 0;    ///< 26-connected components of the selection
  long euler_characteristic = 0; ///< of the organ's voxels (1 for genus 0)
  double label_volume = 0;       ///< voxels x voxel volume
  Balloon_report balloon;
  internal::Iso_surface_report iso; ///< marching: components, remeshing, distance to the level
  double seconds = 0;
};

namespace internal {

inline std::string describe_selection(const Image_segmentation_options& o)
{
  if(o.label)
    return "label " + std::to_string(*o.label);
  if(o.threshold)
    return "intensity >= " + std::to_string(*o.threshold);
  return "intensity in [" + std::to_string((*o.window)[0]) + ", " + std::to_string((*o.window)[1]) + "]";
}

/// What `method = "marching"` is called where a user asks for it.
inline const char* marching_hint()
{
  return "the marching method (method = \"marching\"; rd_mesh --segmentation marching, rd_segment --method marching)";
}

/// The organ's voxels, checked, and the voxel the balloon starts from.
struct Organ
{
  Label_volume volume;
  long seed = -1; // crop id
  double depth = 0; // distance from the seed's centre to the outside
};

template <class Image>
Organ prepare_organ(const Image& image, const Image_segmentation_options& o,
                    Image_segmentation_report& r)
{
  const bool balloon = o.method != "marching";
  const int modes = int(bool(o.label)) + int(bool(o.threshold)) + int(bool(o.window));
  if(modes != 1)
    throw Input_error(Input_error_kind::invalid_parameter,
                      modes == 0 ? "no organ selected: give a label (labelled image) or a threshold or window (gray-level image)"
                                 : "give only one of label, threshold and window");
  if(o.window && !((*o.window)[0] <= (*o.window)[1]))
    throw Input_error(Input_error_kind::invalid_parameter, "the intensity window is empty (lo > hi)");
  if(o.label && !image.integral)
    r.notices.push_back(image.name + " stores " + image.voxel_type + " values: label " + std::to_string(*o.label) +
                        " selects the voxels equal to it");
  r.selection = describe_selection(o);
  const auto selected = [&](float v) {
    if(o.label)
      return double(v) == double(*o.label);
    if(o.threshold)
      return double(v) >= *o.threshold;
    return double(v) >= (*o.window)[0] && double(v) <= (*o.window)[1];
  };
  const long margin = 2 + long(std::ceil(3 * std::max(o.balloon.sigma, 0.0)));
  Organ organ;
  organ.volume = extract_region(image, selected, margin, r.selection);
  Label_volume& v = organ.volume;
  if(!balloon && o.threshold)
    attach_intensity(v, image, *o.threshold); // the trilinear iso-surface, not the voxels'

  long seed = -1;
  if(o.seed_point)
  {
    const auto& s = *o.seed_point;
    long idx[3];
    for(int a = 0; a < 3; ++a)
    {
      const double u = (s[a] - image.origin[a]) / image.spacing[a];
      if(!(u > -0.5 && u < double(image.dims[a]) - 0.5))
        throw Input_error(Input_error_kind::invalid_parameter,
                          "seed point (" + std::to_string(s[0]) + ", " + std::to_string(s[1]) + ", " +
                            std::to_string(s[2]) + ") is outside " + image.name);
      idx[a] = long(std::floor(u + 0.5)) - v.offset[a];
    }
    if(!v.inside(idx[0], idx[1], idx[2]))
    {
      const long gi = idx[0] + v.offset[0], gj = idx[1] + v.offset[1], gk = idx[2] + v.offset[2];
      throw Input_error(Input_error_kind::invalid_parameter,
                        "seed point (" + std::to_string(s[0]) + ", " + std::to_string(s[1]) + ", " + std::to_string(s[2]) +
                          ") is outside the organ (" + r.selection + "): its voxel (" + std::to_string(gi) + ", " +
                          std::to_string(gj) + ", " + std::to_string(gk) + ") has value " +
                          std::to_string(image.value(std::size_t(gi), std::size_t(gj), std::size_t(gk))));
    }
    seed = v.id(idx[0], idx[1], idx[2]);
  }
  const std::size_t total = v.count;
  std::size_t kept = 0;
  if(balloon)
  {
    r.components = keep_component(v, seed, kept);
    if(r.components > 1)
      r.notices.push_back(r.selection + " has " + std::to_string(r.components) +
                          " connected components; the one " + (seed >= 0 ? "holding the seed" : "largest") +
                          " is kept (" + std::to_string(kept) + " of " + std::to_string(total) + " voxels)");
  }
  else
  {
    Label_volume copy = v; // count only: the marching surface keeps every component
    r.components = keep_component(copy, -1, kept);
    kept = total;
  }
  r.voxels = kept;
  r.label_volume = double(kept) * v.voxel_volume();
  r.euler_characteristic = euler_characteristic(v);
  if(balloon && o.check_topology && r.euler_characteristic != 1)
    throw Input_error(Input_error_kind::invalid_parameter,
                      r.selection + " is not genus 0: the Euler characteristic of its voxels is " +
                        std::to_string(r.euler_characteristic) +
                        " (1 - handles + cavities; a ball has 1), and a balloon is a sphere by construction; " +
                        marching_hint() + " takes any topology");

  const std::vector<double> d2 = squared_distance_to_outside(v);
  if(seed < 0)
    seed = long(std::max_element(d2.begin(), d2.end()) - d2.begin()); // the first deepest voxel
  organ.seed = seed;
  organ.depth = std::sqrt(d2[std::size_t(seed)]);
  return organ;
}

inline double default_edge_length(const Voxel_image_3& image, const std::string& method)
{
  return (method == "marching" ? 1.25 : 2.0) * (image.spacing[0] + image.spacing[1] + image.spacing[2]) / 3.0;
}

/// The smoothed mask the balloon stops in, and why it cannot (empty: it can):
/// the balloon stops at its 0.5 level, which an organ thinner than the
/// smoothing everywhere does not have (the balloon would shrink to nothing).
inline std::string balloon_cannot(const Organ& organ, const Image_segmentation_options& o,
                                  const Image_segmentation_report& r, std::vector<float>& smooth)
{
  smooth = smoothed_mask(organ.volume, o.balloon.sigma);
  const float peak = smooth.empty() ? 0.f : *std::max_element(smooth.begin(), smooth.end());
  if(peak > 0.5f)
    return {};
  return r.selection + " (" + std::to_string(r.voxels) + " voxels) is thinner than the balloon's smoothing of " +
         std::to_string(o.balloon.sigma) + " voxels everywhere (its smoothed mask peaks at " + std::to_string(peak) +
         ", under 0.5)";
}

/*!
 * The method "auto" stands for: the balloon if the organ is genus 0 and
 * thick enough for the balloon's smoothing, else marching (with a notice).
 */
template <class Image>
std::string resolve_method(const Image& image, const Image_segmentation_options& o,
                           std::vector<std::string>& notices)
{
  if(o.method != "auto")
    return o.method;
  Image_segmentation_options probe = o;
  probe.method = "balloon";
  probe.check_topology = false;
  Image_segmentation_report r;
  const Organ organ = prepare_organ(image, probe, r);
  if(r.euler_characteristic != 1)
  {
    notices.push_back(r.selection + " is not genus 0 (the Euler characteristic of its voxels is " +
                      std::to_string(r.euler_characteristic) +
                      "): the marching iso-surface is used instead of the balloon");
    return "marching";
  }
  std::vector<float> smooth;
  const std::string why = balloon_cannot(organ, probe, r, smooth);
  if(why.empty())
    return "balloon";
  notices.push_back(why + ": the marching iso-surface is used instead of the balloon");
  return "marching";
}

/*!
 * One round of butterfly subdivision that cannot create a self-intersection:
 * a new vertex of an intersecting face moves toward the midpoint of its edge
 * (linear subdivision of a surface free of self-intersections is free of
 * them), halfway first, then fully. Returns the number of vertices moved.
 */
template <class TriangleMesh>
std::size_t butterfly_without_self_intersection(TriangleMesh& sm)
{
  namespace PMP = CGAL::Polygon_mesh_processing;
  using vertex_descriptor = Surface_mesh_3::Vertex_index;
  using face_descriptor = Surface_mesh_3::Face_index;
  sm.collect_garbage();
  const std::size_t n_old = num_vertices(sm);
  butterfly_subdivision(sm, CGAL::parameters::number_of_iterations(1));
  sm.collect_garbage();
  std::size_t moved = 0;
  for(int round = 0; round < 8; ++round)
  {
    std::vector<std::pair<face_descriptor, face_descriptor>> pairs;
    PMP::self_intersections(sm, std::back_inserter(pairs));
    if(pairs.empty())
      break;
    std::vector<char> flag(num_vertices(sm), 0);
    for(const auto& fp : pairs)
      for(face_descriptor f : {fp.first, fp.second})
        for(vertex_descriptor v : vertices_around_face(halfedge(f, sm), sm))
          flag[std::size_t(v)] = 1;
    const double blend = round < 3 ? 0.5 : 1.0;
    for(vertex_descriptor v : vertices(sm))
    {
      if(std::size_t(v) < n_old || !flag[std::size_t(v)])
        continue;
      // a new vertex has exactly two old neighbours: the ends of its edge
      std::vector<Surface_kernel::Point_3> ends;
      for(vertex_descriptor w : vertices_around_target(halfedge(v, sm), sm))
        if(std::size_t(w) < n_old)
          ends.push_back(sm.point(w));
      if(ends.size() != 2)
        continue;
      const auto mid = CGAL::midpoint(ends[0], ends[1]);
      sm.point(v) = sm.point(v) + blend * (mid - sm.point(v));
      ++moved;
    }
  }
  return moved;
}

} // namespace internal

/*!
 * \brief The closed surface of one organ of `image`.
 *
 * `balloon` inflates an icosphere from the seed (paper §3.1); it is genus 0
 * by construction, so an organ that is not is refused. `marching` is the
 * iso-surface of any topology (`internal/image/iso_surface.h`): of the
 * trilinear interpolant of the intensities at a threshold, or at 0.5 of the
 * mask of a label or window; every component enclosing at least
 * `min_component_voxels` is kept, nested ones included (a cavity's shell is
 * oriented inward), and it is remeshed to the edge length with its vertices
 * projected back onto the level. Both are then refined by `butterfly_rounds`
 * of butterfly subdivision (the marching surface's vertices projected onto
 * the level again); the balloon is then pulled onto the label boundary where
 * it is still more than `balloon.pull_distance` voxels from it
 * (`internal::pull_to_label_boundary()`). Both are checked by
 * `check_and_prepare_surface()`: the result is closed, manifold, oriented by
 * nesting and free of self-intersections. Progress goes to `visitor` (stages
 * "organ", "balloon" or "marching" and "remesh iso-surface", "butterfly",
 * "pull to label", "check surface").
 * \throws Input_error: `empty_input` (nothing selected), `invalid_parameter`
 * (no or several selections, seed outside the organ or the image, organ not
 * genus 0, unknown method), or the kinds of `check_and_prepare_surface()`.
 */
template <class Visitor>
Surface_mesh_3 segment_image(const Voxel_image_3& image, const Image_segmentation_options& options,
                             Image_segmentation_report* report, Visitor& visitor)
{
  Image_segmentation_report local;
  Image_segmentation_report& r = report ? *report : local;
  r = Image_segmentation_report{};
  if(options.method != "balloon" && options.method != "marching" && options.method != "auto")
    throw Input_error(Input_error_kind::invalid_parameter,
                      "unknown segmentation method '" + options.method + "' (expected balloon, marching or auto)");
  if(options.butterfly_rounds < -1 || options.butterfly_rounds > 4)
    throw Input_error(Input_error_kind::invalid_parameter,
                      "butterfly rounds " + std::to_string(options.butterfly_rounds) +
                        " is out of range [0, 4] (-1: the method's own)");
  if(!(options.min_component_voxels >= 0) || !std::isfinite(options.min_component_voxels))
    throw Input_error(Input_error_kind::invalid_parameter,
                      "the smallest component kept, " + std::to_string(options.min_component_voxels) +
                        " voxels, must be finite and non-negative");
  if(options.remesh_iterations < 0)
    throw Input_error(Input_error_kind::invalid_parameter,
                      "remesh iterations " + std::to_string(options.remesh_iterations) + " must be non-negative");
  if(!(options.target_edge_length >= 0) || !std::isfinite(options.target_edge_length))
    throw Input_error(Input_error_kind::invalid_parameter,
                      "the target edge length " + std::to_string(options.target_edge_length) +
                        " must be finite and non-negative (0: the default)");
  CGAL::Real_timer total;
  total.start();
  CGAL::Real_timer timer;
  timer.start();
  visitor.on_stage_begin("organ");
  Image_segmentation_options resolved = options;
  resolved.method = internal::resolve_method(image, options, r.notices);
  const std::string method = resolved.method;
  r.method = method;
  if(method == "balloon" && options.balloon.pull_rounds > 0 &&
     !(options.balloon.pull_distance > 0 && options.balloon.pull_edge_ratio > 0))
    throw Input_error(Input_error_kind::invalid_parameter,
                      "the pull to the label boundary needs a positive distance and edge ratio (got " +
                        std::to_string(options.balloon.pull_distance) + " and " +
                        std::to_string(options.balloon.pull_edge_ratio) + ")");
  internal::Organ organ = internal::prepare_organ(image, resolved, r);
  std::vector<float> smooth;
  if(method == "balloon")
  {
    const std::string why = internal::balloon_cannot(organ, resolved, r, smooth);
    if(!why.empty())
      throw Input_error(Input_error_kind::invalid_parameter,
                        why + "; " + internal::marching_hint() + " or a smaller sigma can take it");
  }
  visitor.on_stage_end("organ", timer.time());

  const double edge_length =
    options.target_edge_length > 0 ? options.target_edge_length : internal::default_edge_length(image, method);
  Surface_mesh_3 sm;
  // marching: back onto the level, unless that would make the surface cross itself
  std::optional<internal::Field_sampler> iso_field;
  if(method == "marching")
    iso_field.emplace(organ.volume, internal::level_field(organ.volume));
  // (a vertex whose move makes a crossing stays, with its face's other vertices)
  const auto project_on_level = [&](Surface_mesh_3& s) {
    Surface_mesh_3 projected = s;
    internal::project_to_level(projected, *iso_field, organ.volume.level);
    for(int round = 0; round < 8; ++round)
    {
      std::vector<std::pair<Surface_mesh_3::Face_index, Surface_mesh_3::Face_index>> crossing;
      CGAL::Polygon_mesh_processing::self_intersections(projected, std::back_inserter(crossing));
      if(crossing.empty())
      {
        s = std::move(projected);
        return;
      }
      for(const auto& fp : crossing)
        for(auto fd : {fp.first, fp.second})
          for(auto vd : vertices_around_face(halfedge(fd, projected), projected))
            projected.point(vd) = s.point(vd);
    }
  };
  if(method == "balloon")
  {
    timer.reset();
    visitor.on_stage_begin("balloon");
    Balloon_parameters prm = options.balloon;
    prm.target_edge_length = edge_length;
    const internal::Label_volume& v = organ.volume;
    std::optional<internal::Field_sampler> sharp;
    std::vector<std::uint8_t> fine;
    if(prm.fit_iterations > 0)
    {
      sharp.emplace(v, internal::sharp_indicator(v, prm.fit_width * (v.spacing[0] + v.spacing[1] + v.spacing[2]) / 3));
      fine = internal::thin_feature_region(v, smooth, prm.fine_gap, prm.fine_radius);
    }
    internal::Field_sampler field(v, std::move(smooth));
    const auto s = v.ijk(organ.seed);
    const auto center = v.point(s[0], s[1], s[2]);
    const double radius = std::max(0.5 * organ.depth, 0.25 * std::min({v.spacing[0], v.spacing[1], v.spacing[2]}));
    sm = internal::inflate_balloon(field, sharp ? &*sharp : nullptr, sharp ? &fine : nullptr, center, radius, prm, r.balloon, visitor);
    r.balloon.seed[0] = center.x(), r.balloon.seed[1] = center.y(), r.balloon.seed[2] = center.z();
    r.balloon.initial_radius = radius;
    visitor.on_stage_end("balloon", timer.time());
    if(!r.balloon.converged && !r.balloon.cancelled)
      r.notices.push_back("balloon: not converged after " + std::to_string(r.balloon.iterations) + " iterations");
  }
  else
  {
    timer.reset();
    visitor.on_stage_begin("marching");
    sm = internal::iso_surface(organ.volume, options.min_component_voxels, r.iso);
    if(r.iso.dropped_components > 0)
      r.notices.push_back("marching: " + std::to_string(r.iso.dropped_components) + " of " +
                          std::to_string(r.iso.components) + " iso-surface components enclose fewer than " +
                          std::to_string(options.min_component_voxels) + " voxels and were dropped (" +
                          std::to_string(r.iso.dropped_volume) + " voxels in all)");
    if(r.iso.filled_cavities > 0)
      r.notices.push_back("marching: " + std::to_string(r.iso.filled_cavities) + " of " +
                          std::to_string(r.iso.components) + " iso-surface components are cavities of fewer than " +
                          std::to_string(options.min_component_voxels) + " voxels and were filled (" +
                          std::to_string(r.iso.filled_volume) + " voxels in all)");
    if(is_empty(sm))
      throw Input_error(Input_error_kind::empty_input,
                        r.selection + ": its iso-surface is empty");
    visitor.on_stage_end("marching", timer.time());
    if(options.remesh_iterations > 0)
    {
      timer.reset();
      visitor.on_stage_begin("remesh iso-surface");
      if(!internal::remesh_iso_surface(sm, organ.volume, edge_length, options.remesh_iterations, 4, r.iso))
        r.notices.push_back("marching: every remeshing crossed itself, even with the input kept within " +
                            std::to_string(8 * edge_length) + " of the crossings; the marching surface is kept");
      else if(r.iso.kept_faces > 0)
        r.notices.push_back("marching: " + std::to_string(r.iso.kept_faces) +
                            " marching triangles near thin parts are kept as they are (remeshing them made the "
                            "surface cross itself)");
      // the projection onto the level leaves a few needles and caps
      internal::improve_triangle_shapes(sm, 20.0, 0.5 * edge_length);
      project_on_level(sm);
      visitor.on_stage_end("remesh iso-surface", timer.time());
    }
  }
  const int butterfly_rounds = options.butterfly_rounds >= 0 ? options.butterfly_rounds : method == "balloon" ? 1 : 0;
  if(butterfly_rounds > 0)
  {
    timer.reset();
    visitor.on_stage_begin("butterfly");
    for(int round = 0; round < butterfly_rounds; ++round)
    {
      const std::size_t moved = internal::butterfly_without_self_intersection(sm);
      if(moved > 0)
        r.notices.push_back("butterfly: " + std::to_string(moved) +
                            " new vertices pulled toward their edge midpoints to prevent a self-intersection");
    }
    // butterfly's new vertices can make a few poor triangles of fine ones
    if(method == "balloon")
      internal::improve_triangle_shapes(sm, 24.0, 0.5 * edge_length);
    else
      project_on_level(sm);
    visitor.on_stage_end("butterfly", timer.time());
  }
  if(method == "balloon" && options.balloon.pull_rounds > 0)
  {
    // what the fields' forces left: pull the surface onto the label boundary
    timer.reset();
    visitor.on_stage_begin("pull to label");
    const auto& sp = organ.volume.spacing;
    r.balloon.pull = internal::pull_to_label_boundary(sm, organ.volume, options.balloon.pull_distance,
                                                      options.balloon.pull_rounds,
                                                      options.balloon.pull_edge_ratio * (sp[0] + sp[1] + sp[2]) / 3, 24.0);
    visitor.on_stage_end("pull to label", timer.time());
  }
  if(method == "marching")
    r.iso.max_vertex_distance = internal::level_distance(sm, *iso_field, organ.volume.level);
  timer.reset();
  visitor.on_stage_begin("check surface");
  Surface_input_report in;
  check_and_prepare_surface(sm, Surface_input_options{}, &in, method + " surface");
  for(const std::string& n : in.notices)
    r.notices.push_back(n);
  visitor.on_stage_end("check surface", timer.time());
  r.seconds = total.time();
  return sm;
}

/// `segment_image()` without a visitor.
template <class Image>
Surface_mesh_3 segment_image(const Image& image, const Image_segmentation_options& options,
                             Image_segmentation_report* report = nullptr)
{
  // A template only so that including this header instantiates nothing.
  static_assert(std::is_same<Image, Voxel_image_3>::value, "segment_image() takes a Voxel_image_3");
  Default_mesher_visitor visitor;
  return segment_image(image, options, report, visitor);
}

/// One selection of an image described, so that a user knows what to ask for.
struct Image_selection_summary
{
  std::string selection;         ///< e.g. "label 84", "intensity >= 2.900000"
  double value = 0;              ///< the label (labelled image) or the threshold
  std::size_t voxels = 0;
  std::size_t components = 0;    ///< 26-connected components of its voxels
  std::size_t shells = 0;        ///< closed surfaces of its boundary (the iso-surface's components)
  long genus = 0;                ///< of its boundary, summed over the shells
  long euler_characteristic = 0; ///< of its voxels (components - handles + cavities)
};

/*!
 * \brief Describes the selection of `options` (a label, threshold or window):
 * voxels, components, and the shells and genus of its iso-surface (the
 * one `method = "marching"` starts from, before any component is dropped).
 * \throws Input_error as `segment_image()` does for the selection.
 */
template <class Image>
Image_selection_summary summarize_selection(const Image& image, const Image_segmentation_options& options)
{
  // A template only so that including this header instantiates nothing.
  static_assert(std::is_same<Image, Voxel_image_3>::value, "summarize_selection() takes a Voxel_image_3");
  Image_segmentation_options o = options;
  o.method = "marching";
  Image_segmentation_report r;
  const internal::Organ organ = internal::prepare_organ(image, o, r);
  Image_selection_summary s;
  s.selection = r.selection;
  s.value = o.label ? double(*o.label) : o.threshold ? *o.threshold : (*o.window)[0];
  s.voxels = r.voxels;
  s.components = r.components;
  s.euler_characteristic = r.euler_characteristic;
  internal::Iso_surface_report ir;
  const Surface_mesh_3 sm = internal::iso_surface(organ.volume, 0.0, ir);
  s.shells = ir.components;
  // each shell is a closed orientable surface: V - E + F = 2 - 2 g
  const long chi = long(num_vertices(sm)) - long(num_edges(sm)) + long(num_faces(sm));
  s.genus = (2 * long(s.shells) - chi) / 2;
  return s;
}

/*!
 * \brief Every label of a labelled image but 0 (the background), in
 * increasing order, described by `summarize_selection()`.
 * \throws Input_error(`invalid_parameter`) for a gray-level image (give it a
 * threshold instead) or one with more than `max_labels` distinct values.
 */
template <class Image>
std::vector<Image_selection_summary> list_labels(const Image& image, std::size_t max_labels = 256)
{
  // A template only so that including this header instantiates nothing.
  static_assert(std::is_same<Image, Voxel_image_3>::value, "list_labels() takes a Voxel_image_3");
  if(!image.integral)
    throw Input_error(Input_error_kind::invalid_parameter,
                      image.name + " stores " + image.voxel_type +
                        " intensities, not labels: describe a threshold of it instead");
  std::vector<float> values;
  for(float v : image.values)
    if(v != 0 && std::find(values.begin(), values.end(), v) == values.end())
    {
      values.push_back(v);
      if(values.size() > max_labels)
        throw Input_error(Input_error_kind::invalid_parameter,
                          image.name + " has more than " + std::to_string(max_labels) +
                            " distinct values: it does not look like a labelled image");
    }
  std::sort(values.begin(), values.end());
  std::vector<Image_selection_summary> out;
  for(float v : values)
  {
    Image_segmentation_options o;
    o.label = long(v);
    out.push_back(summarize_selection(image, o));
  }
  return out;
}

/// Measures of a segmented surface against its organ (the Fig. 4 comparison).
struct Segmentation_measures
{
  std::size_t vertices = 0, faces = 0;
  bool closed = false, manifold = false, self_intersecting = true;
  double min_angle = 0;               ///< smallest triangle angle, degrees
  double mean_min_angle = 0;          ///< mean over triangles of their smallest angle
  double below_30 = 0;                ///< fraction of triangles with an angle under 30 degrees
  double mean_normal_angle = 0;       ///< smoothness: mean angle between normals of neighbouring faces, degrees
  double p95_normal_angle = 0;        ///< its 95th percentile
  double max_normal_angle = 0;
  double volume = 0;                  ///< enclosed volume
  double label_volume = 0;            ///< voxels of the organ x voxel volume
  /// What `volume` is compared with: `label_volume` for a label or a window; for
  /// a threshold, the volume inside the trilinear iso-surface, sampled from
  /// the intensities (`internal::trilinear_inside_volume()`).
  double reference_volume = 0;
  double volume_error = 0;            ///< (volume - reference_volume) / reference_volume
  double hausdorff_voxels = 0;        ///< to the label boundary (or iso-surface), in voxels (each axis divided by its spacing)
  double surface_to_label = 0;        ///< its two one-sided parts: from the surface's samples ...
  double label_to_surface = 0;        ///< ... and from the label boundary's samples
  double hausdorff_spacing = 0;       ///< largest sample spacing of either side, voxels (bound on what sampling misses)
  double seconds = 0;                 ///< segmentation time
};

/*!
 * \brief Measures `surface` against the organ of `image` chosen by `options`.
 *
 * The label boundary is the marching-tetrahedra iso-surface at 0.5 of the
 * organ's binary mask (through the midpoints of the edges between inside and
 * outside voxel centres). For the marching method on a threshold, the
 * reference is instead the trilinear iso-surface: its volume sampled from
 * the intensities, and for the distance, marching tetrahedra on the
 * interpolant sampled `reference_subdivisions` times finer
 * (`internal::fine_iso_surface()`). The Hausdorff distance is sampled
 * (internal/quality/hausdorff.h) with each axis divided by its voxel spacing, with
 * at most `hausdorff_samples` samples per side (and never fewer than the
 * vertices: a sampled value misses at most `hausdorff_spacing`); 0 skips it (and the volume
 * comparison) and leaves `hausdorff_voxels` and `label_volume` at 0.
 */
template <class TriangleMesh>
Segmentation_measures measure_segmentation(const TriangleMesh& surface, const Voxel_image_3& image,
                                           const Image_segmentation_options& options,
                                           std::size_t hausdorff_samples = 200000,
                                           int reference_subdivisions = 3)
{
  // A template only so that including this header instantiates nothing.
  static_assert(std::is_same<TriangleMesh, Surface_mesh_3>::value, "measure_segmentation() takes a Surface_mesh_3");
  namespace PMP = CGAL::Polygon_mesh_processing;
  using K = Surface_kernel;
  Segmentation_measures m;
  m.vertices = num_vertices(surface);
  m.faces = num_faces(surface);
  m.closed = CGAL::is_closed(surface);
  m.manifold = true;
  for(auto v : vertices(surface))
    if(surface.is_border(v, false) || !surface.is_valid(v))
      m.manifold = false;
  m.manifold = m.manifold && CGAL::is_triangle_mesh(surface) && CGAL::is_valid_polygon_mesh(surface);
  m.self_intersecting = PMP::does_self_intersect(surface);
  const double to_deg = 180.0 / CGAL_PI;
  m.min_angle = 180;
  std::size_t below = 0;
  std::vector<K::Triangle_3> soup;
  soup.reserve(m.faces);
  for(auto f : faces(surface))
  {
    const auto h = halfedge(f, surface);
    const K::Point_3 p[3] = {surface.point(source(h, surface)), surface.point(target(h, surface)),
                             surface.point(target(next(h, surface), surface))};
    soup.emplace_back(p[0], p[1], p[2]);
    double tmin = 180;
    for(int i = 0; i < 3; ++i)
    {
      const K::Vector_3 a = p[(i + 1) % 3] - p[i], b = p[(i + 2) % 3] - p[i];
      const double c = (a * b) / std::sqrt(a.squared_length() * b.squared_length());
      tmin = std::min(tmin, std::acos(std::max(-1.0, std::min(1.0, c))) * to_deg);
    }
    m.min_angle = std::min(m.min_angle, tmin);
    m.mean_min_angle += tmin;
    below += tmin < 30;
  }
  m.mean_min_angle /= double(std::max<std::size_t>(m.faces, 1));
  m.below_30 = double(below) / double(std::max<std::size_t>(m.faces, 1));
  std::vector<double> normal_angles;
  for(auto e : edges(surface))
  {
    const auto h = halfedge(e, surface);
    if(surface.is_border(e))
      continue;
    const K::Vector_3 n1 = PMP::compute_face_normal(face(h, surface), surface);
    const K::Vector_3 n2 = PMP::compute_face_normal(face(opposite(h, surface), surface), surface);
    normal_angles.push_back(std::acos(std::max(-1.0, std::min(1.0, n1 * n2))) * to_deg);
  }
  if(!normal_angles.empty())
  {
    double sum = 0;
    for(double a : normal_angles)
      sum += a;
    m.mean_normal_angle = sum / double(normal_angles.size());
    std::sort(normal_angles.begin(), normal_angles.end());
    m.p95_normal_angle = normal_angles[std::size_t(0.95 * double(normal_angles.size() - 1))];
    m.max_normal_angle = normal_angles.back();
  }
  m.volume = m.closed ? CGAL::to_double(PMP::volume(surface)) : 0;
  if(hausdorff_samples == 0)
    return m;

  Image_segmentation_report r;
  Image_segmentation_options o = options;
  std::vector<std::string> ignored;
  o.method = internal::resolve_method(image, options, ignored);
  o.check_topology = false;
  internal::Organ organ = internal::prepare_organ(image, o, r);
  m.label_volume = r.label_volume;
  const bool trilinear = !organ.volume.intensity.empty();
  m.reference_volume = trilinear ? internal::trilinear_inside_volume(organ.volume) : m.label_volume;
  m.volume_error = (m.volume - m.reference_volume) / m.reference_volume;
  std::vector<internal::Volume_kernel::Point_3> points;
  std::vector<std::array<std::size_t, 3>> triangles;
  if(trilinear)
    internal::fine_iso_surface(organ.volume, reference_subdivisions, points, triangles);
  else
    internal::marching_tetrahedra(organ.volume, points, triangles);
  std::vector<K::Triangle_3> boundary;
  boundary.reserve(triangles.size());
  for(const auto& t : triangles)
    boundary.emplace_back(points[t[0]], points[t[1]], points[t[2]]);
  internal::Hausdorff_options ho;
  ho.max_samples = hausdorff_samples;
  const auto scaled = [&](std::vector<K::Triangle_3>& s) {
    for(auto& t : s)
    {
      K::Point_3 q[3];
      for(int i = 0; i < 3; ++i)
        q[i] = K::Point_3(t[i].x() / image.spacing[0], t[i].y() / image.spacing[1], t[i].z() / image.spacing[2]);
      t = K::Triangle_3(q[0], q[1], q[2]);
    }
  };
  scaled(soup);
  scaled(boundary);
  const internal::Hausdorff_result h = internal::approximate_hausdorff_distance(soup, boundary, ho);
  m.hausdorff_voxels = h.distance;
  m.surface_to_label = h.a_to_b;
  m.label_to_surface = h.b_to_a;
  m.hausdorff_spacing = std::max(h.spacing_a, h.spacing_b);
  return m;
}

} // namespace RevisedDelaunay

#endif // REVISED_DELAUNAY_SURFACE_FROM_IMAGE_H
