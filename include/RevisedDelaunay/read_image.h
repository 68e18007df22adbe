// Medical image input: a 3D scalar image with its voxel spacing and origin,
// read from INR (.inr, .inr.gz) and Analyze (.hdr/.img) through
// CGAL::Image_3, and from NIfTI-1 (.nii, .nii.gz) when the program links
// RevisedDelaunay::NIfTI (see read_nifti.h).
#ifndef REVISED_DELAUNAY_READ_IMAGE_H
#define REVISED_DELAUNAY_READ_IMAGE_H

#include <RevisedDelaunay/Errors.h>

#include <CGAL/Image_3.h>
#include <CGAL/ImageIO.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace RevisedDelaunay {

/*!
 * \brief A 3D scalar image on an axis-aligned grid.
 *
 * Voxel `(i,j,k)` is stored at `i + nx*(j + ny*k)` and its centre is at
 * `origin + (i*sx, j*sy, k*sz)` in world units (millimetres for clinical
 * images): meshes built from the image are in those units.
 */
struct Voxel_image_3
{
  std::array<std::size_t, 3> dims{{0, 0, 0}};
  std::array<double, 3> spacing{{1, 1, 1}};
  std::array<double, 3> origin{{0, 0, 0}};
  /// Voxel values converted to float (exact for the integer labels of segmented images).
  std::vector<float> values;
  /// Voxel type of the file, e.g. "uint8", "int16", "float32".
  std::string voxel_type;
  /// True when the file stores integers (a labelled image, or integer gray levels).
  bool integral = true;
  /// File name, for messages.
  std::string name;
  /// What the reader adapted, e.g. an axis flipped to make the spacing positive.
  std::vector<std::string> notices;

  std::size_t size() const { return dims[0] * dims[1] * dims[2]; }
  std::size_t index(std::size_t i, std::size_t j, std::size_t k) const { return i + dims[0] * (j + dims[1] * k); }
  float value(std::size_t i, std::size_t j, std::size_t k) const { return values[index(i, j, k)]; }
  /// World coordinate of voxel centres along `axis`.
  double coordinate(int axis, double index) const { return origin[axis] + index * spacing[axis]; }
};

namespace internal {

inline std::string lower_case(std::string s)
{
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  return s;
}

inline bool ends_with(const std::string& s, const std::string& suffix)
{
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

inline bool is_nifti_path(const std::string& path)
{
  const std::string l = lower_case(path);
  return ends_with(l, ".nii") || ends_with(l, ".nii.gz");
}

inline std::string image_label(const std::string& path)
{
  return "'" + std::filesystem::path(path).filename().string() + "'";
}

/// Throws unless `path` names an existing, readable, non-empty regular file.
inline void check_image_file(const std::string& path)
{
  namespace fs = std::filesystem;
  const std::string label = image_label(path);
  std::error_code ec;
  if(!fs::exists(path, ec))
    throw Input_error(Input_error_kind::missing_file, label + ": file does not exist");
  if(fs::is_directory(path, ec))
    throw Input_error(Input_error_kind::unreadable_file, label + " is a directory, not an image");
  std::ifstream in(path, std::ios::binary);
  if(!in)
    throw Input_error(Input_error_kind::unreadable_file, label + ": file cannot be opened for reading");
  if(fs::file_size(path, ec) == 0)
    throw Input_error(Input_error_kind::empty_input, label + " is empty: the file has no content");
}

/// Throws unless the image has voxels and positive, finite spacing.
inline void check_image_geometry(const Voxel_image_3& image)
{
  if(image.size() == 0)
    throw Input_error(Input_error_kind::empty_input,
                      image.name + " has no voxels (" + std::to_string(image.dims[0]) + " x " +
                        std::to_string(image.dims[1]) + " x " + std::to_string(image.dims[2]) + ")");
  for(int a = 0; a < 3; ++a)
  {
    if(!(image.spacing[a] > 0) || !std::isfinite(image.spacing[a]))
      throw Input_error(Input_error_kind::unreadable_file,
                        image.name + " has an invalid voxel spacing " + std::to_string(image.spacing[a]) +
                          " along axis " + std::to_string(a));
    if(!std::isfinite(image.origin[a]))
      throw Input_error(Input_error_kind::non_finite_coordinates, image.name + " has a non-finite origin");
  }
}

template <class T>
void convert_voxels(const void* data, std::size_t n, std::vector<float>& out)
{
  const T* p = static_cast<const T*>(data);
  out.resize(n);
  for(std::size_t i = 0; i < n; ++i)
    out[i] = static_cast<float>(p[i]);
}

/// Reads an image that CGAL::Image_3 (ImageIO) understands.
inline Voxel_image_3 read_image_with_imageio(const std::string& path)
{
  Voxel_image_3 out;
  out.name = image_label(path);
  CGAL::Image_3 image;
  if(!image.read(path.c_str()))
    throw Input_error(Input_error_kind::unreadable_file,
                      out.name + " is unreadable: CGAL::Image_3 could not parse it as INR or Analyze");
  const _image* im = image.image();
  if(im->vdim != 1)
    throw Input_error(Input_error_kind::unknown_format,
                      out.name + " has an unsupported voxel type: " + std::to_string(im->vdim) +
                        " values per voxel (vector image); a scalar image is needed");
  out.dims = {{image.xdim(), image.ydim(), image.zdim()}};
  out.spacing = {{image.vx(), image.vy(), image.vz()}};
  out.origin = {{double(image.tx()), double(image.ty()), double(image.tz())}};
  const std::size_t n = image.size();
  const bool is_signed = im->sign == SGN_SIGNED;
  const unsigned w = im->wdim;
  if(im->wordKind == WK_FLOAT)
  {
    out.integral = false;
    if(w == 4)
      convert_voxels<float>(im->data, n, out.values), out.voxel_type = "float32";
    else if(w == 8)
      convert_voxels<double>(im->data, n, out.values), out.voxel_type = "float64";
  }
  else if(im->wordKind == WK_FIXED)
  {
    if(w == 1)
      is_signed ? convert_voxels<std::int8_t>(im->data, n, out.values) : convert_voxels<std::uint8_t>(im->data, n, out.values);
    else if(w == 2)
      is_signed ? convert_voxels<std::int16_t>(im->data, n, out.values) : convert_voxels<std::uint16_t>(im->data, n, out.values);
    else if(w == 4)
      is_signed ? convert_voxels<std::int32_t>(im->data, n, out.values) : convert_voxels<std::uint32_t>(im->data, n, out.values);
    if(w == 1 || w == 2 || w == 4)
      out.voxel_type = std::string(is_signed ? "int" : "uint") + std::to_string(8 * w);
  }
  if(out.voxel_type.empty())
    throw Input_error(Input_error_kind::unknown_format,
                      out.name + " has an unsupported voxel type (" +
                        std::string(im->wordKind == WK_FLOAT ? "float" : im->wordKind == WK_FIXED ? "integer" : "unknown kind") +
                        " of " + std::to_string(w) + " bytes); supported: 8, 16, 32-bit integers, 32 and 64-bit floats");
  check_image_geometry(out);
  return out;
}

} // namespace internal

/// True when `path` has an image extension: .inr, .inr.gz, .hdr, .img, .nii, .nii.gz.
inline bool is_image_path(const std::string& path)
{
  const std::string l = internal::lower_case(path);
  for(const char* e : {".inr", ".inr.gz", ".hdr", ".img", ".img.gz", ".nii", ".nii.gz"})
    if(internal::ends_with(l, e))
      return true;
  return false;
}

#if defined(REVISED_DELAUNAY_HAS_NIFTI) && REVISED_DELAUNAY_HAS_NIFTI
inline Voxel_image_3 read_nifti(const std::string& path);
#endif

/*!
 * \brief Reads a 3D scalar image: INR and Analyze through CGAL::Image_3,
 * NIfTI-1 through niftiio when the program links RevisedDelaunay::NIfTI.
 * \throws Input_error: `missing_file`, `empty_input`, `unreadable_file`,
 * `unknown_format` (unknown extension, unsupported voxel type, NIfTI without
 * the NIfTI target).
 */
inline Voxel_image_3 read_image(const std::string& path)
{
  const std::string label = internal::image_label(path);
  if(!is_image_path(path))
    throw Input_error(Input_error_kind::unknown_format,
                      label + ": not an image extension (expected .inr, .inr.gz, .hdr/.img, .nii, .nii.gz)");
  internal::check_image_file(path);
  if(internal::is_nifti_path(path))
  {
#if defined(REVISED_DELAUNAY_HAS_NIFTI) && REVISED_DELAUNAY_HAS_NIFTI
    return read_nifti(path);
#else
    throw Input_error(Input_error_kind::unknown_format,
                      label + " is NIfTI, but this program was built without NIfTI support "
                              "(link RevisedDelaunay::NIfTI, which needs libnifti2-dev)");
#endif
  }
  return internal::read_image_with_imageio(path);
}

} // namespace RevisedDelaunay

#if defined(REVISED_DELAUNAY_HAS_NIFTI) && REVISED_DELAUNAY_HAS_NIFTI
#include <RevisedDelaunay/read_nifti.h>
#endif

#endif // REVISED_DELAUNAY_READ_IMAGE_H
