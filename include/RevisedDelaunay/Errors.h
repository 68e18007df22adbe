// Exceptions of the library: every bad input gets its own kind and a message
// that says what is wrong and where.
#ifndef REVISED_DELAUNAY_ERRORS_H
#define REVISED_DELAUNAY_ERRORS_H

#include <stdexcept>
#include <string>

namespace RevisedDelaunay {

/// What an `Input_error` is about, so callers can react without parsing text.
enum class Input_error_kind
{
  missing_file,
  unreadable_file,
  unknown_format,
  empty_input,
  non_finite_coordinates,
  degenerate_faces,
  not_closed,
  non_manifold,
  self_intersecting,
  overlapping_components,
  invalid_parameter,
  coordinates_out_of_range
};

/*!
 * The coordinates the meshers support: every coordinate at most
 * `max_coordinate` in magnitude and a bounding box whose longest side is at
 * least `min_extent`. Within them the squared lengths, volumes and lifted
 * in-sphere terms the meshers compute stay normal doubles; outside, they
 * would overflow or underflow. Scale such an input (by a power of two, to
 * keep it exact) into the range.
 */
constexpr double max_coordinate = 1e50;
constexpr double min_extent = 1e-50;

/// Thrown for input that the library cannot mesh. `what()` names the problem.
class Input_error : public std::runtime_error
{
public:
  Input_error(Input_error_kind kind, const std::string& message)
    : std::runtime_error(message), m_kind(kind)
  {}
  Input_error_kind kind() const { return m_kind; }

private:
  Input_error_kind m_kind;
};

/// Thrown when an output file cannot be written (the file is then absent).
class Output_error : public std::runtime_error
{
public:
  using std::runtime_error::runtime_error;
};

} // namespace RevisedDelaunay

#endif // REVISED_DELAUNAY_ERRORS_H
