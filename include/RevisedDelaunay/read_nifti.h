// NIfTI-1 input (.nii, .nii.gz) through Debian's libnifti2-dev (niftiio).
// Optional: include it, or let read_image.h include it, only when the program
// links RevisedDelaunay::NIfTI (which defines REVISED_DELAUNAY_HAS_NIFTI).
#ifndef REVISED_DELAUNAY_READ_NIFTI_H
#define REVISED_DELAUNAY_READ_NIFTI_H

#include <RevisedDelaunay/Errors.h>
#include <RevisedDelaunay/read_image.h>

#include <nifti1_io.h>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace RevisedDelaunay {

/*!
 * \brief Reads a NIfTI-1 image (.nii or .nii.gz).
 *
 * The voxel-to-world transform is the sform when its code is set, else the
 * qform, else the voxel size. An axis-aligned transform (the usual case,
 * possibly with flipped axes such as RAS/LPS) is honoured exactly: flipped
 * axes are reversed in memory so that the spacing is positive and every voxel
 * keeps its world position. A rotated (oblique) transform cannot be
 * represented on an axis-aligned grid: the voxel size and the transform's
 * translation are kept, and a notice says so. `scl_slope`/`scl_inter` are
 * applied.
 * \throws Input_error: `missing_file`, `empty_input`, `unreadable_file`,
 * `unknown_format` (an unsupported data type, more than one volume).
 */
inline Voxel_image_3 read_nifti(const std::string& path)
{
  Voxel_image_3 out;
  out.name = internal::image_label(path);
  internal::check_image_file(path);
  nifti_set_debug_level(0); // the library stays silent; errors go to the exception
  std::unique_ptr<nifti_image, void (*)(nifti_image*)> nim(nifti_image_read(path.c_str(), 1), &nifti_image_free);
  if(!nim || !nim->data)
    throw Input_error(Input_error_kind::unreadable_file,
                      out.name + " is unreadable: niftiio could not parse it as NIfTI-1");
  if(nim->nt > 1 || nim->nu > 1 || nim->nv > 1 || nim->nw > 1)
    throw Input_error(Input_error_kind::unknown_format,
                      out.name + " holds " + std::to_string(std::size_t(nim->nvox) / std::size_t(std::max(1, nim->nx * nim->ny * nim->nz))) +
                        " volumes (a 4D or vector image); a single 3D scalar volume is needed");
  out.dims = {{std::size_t(std::max(nim->nx, 0)), std::size_t(std::max(nim->ny, 1)), std::size_t(std::max(nim->nz, 1))}};
  const std::size_t n = out.size();
  std::vector<float> raw;
  switch(nim->datatype)
  {
  case DT_UINT8: internal::convert_voxels<std::uint8_t>(nim->data, n, raw); out.voxel_type = "uint8"; break;
  case DT_INT8: internal::convert_voxels<std::int8_t>(nim->data, n, raw); out.voxel_type = "int8"; break;
  case DT_UINT16: internal::convert_voxels<std::uint16_t>(nim->data, n, raw); out.voxel_type = "uint16"; break;
  case DT_INT16: internal::convert_voxels<std::int16_t>(nim->data, n, raw); out.voxel_type = "int16"; break;
  case DT_UINT32: internal::convert_voxels<std::uint32_t>(nim->data, n, raw); out.voxel_type = "uint32"; break;
  case DT_INT32: internal::convert_voxels<std::int32_t>(nim->data, n, raw); out.voxel_type = "int32"; break;
  case DT_FLOAT32: internal::convert_voxels<float>(nim->data, n, raw); out.voxel_type = "float32"; out.integral = false; break;
  case DT_FLOAT64: internal::convert_voxels<double>(nim->data, n, raw); out.voxel_type = "float64"; out.integral = false; break;
  default:
    throw Input_error(Input_error_kind::unknown_format,
                      out.name + " has an unsupported voxel type (NIfTI datatype " + std::to_string(nim->datatype) + ", " +
                        nifti_datatype_string(nim->datatype) +
                        "); supported: 8, 16, 32-bit integers, 32 and 64-bit floats");
  }
  const double slope = nim->scl_slope, inter = nim->scl_inter;
  if(std::isfinite(slope) && slope != 0 && (slope != 1 || inter != 0))
  {
    for(float& v : raw)
      v = float(slope * v + inter);
    out.integral = out.integral && std::floor(slope) == slope && std::floor(inter) == inter;
  }

  // Voxel-to-world transform.
  double A[3][3] = {{nim->dx, 0, 0}, {0, nim->dy, 0}, {0, 0, nim->dz}};
  double t[3] = {0, 0, 0};
  const mat44* m = nim->sform_code > 0 ? &nim->sto_xyz : nim->qform_code > 0 ? &nim->qto_xyz : nullptr;
  if(m)
    for(int r = 0; r < 3; ++r)
    {
      for(int c = 0; c < 3; ++c)
        A[r][c] = m->m[r][c];
      t[r] = m->m[r][3];
    }
  double largest = 0;
  for(int r = 0; r < 3; ++r)
    for(int c = 0; c < 3; ++c)
      largest = std::max(largest, std::abs(A[r][c]));
  bool axis_aligned = true;
  for(int r = 0; r < 3; ++r)
    for(int c = 0; c < 3; ++c)
      if(r != c && std::abs(A[r][c]) > 1e-6 * largest)
        axis_aligned = false;
  bool flip[3] = {false, false, false};
  if(axis_aligned)
  {
    for(int a = 0; a < 3; ++a)
    {
      flip[a] = A[a][a] < 0;
      out.spacing[a] = std::abs(A[a][a]);
      // a flipped axis starts at its last voxel
      out.origin[a] = flip[a] ? t[a] + A[a][a] * double(out.dims[a] - 1) : t[a];
      if(flip[a])
        out.notices.push_back(out.name + ": axis " + std::string(1, char('x' + a)) +
                              " runs backwards in the file; it is reversed so that world positions are kept");
    }
  }
  else
  {
    out.spacing = {{std::abs(nim->dx), std::abs(nim->dy), std::abs(nim->dz)}};
    out.origin = {{t[0], t[1], t[2]}};
    out.notices.push_back(out.name + " has a rotated (oblique) orientation: the mesh is in the image's axes, "
                                     "with its voxel size and origin, not in scanner coordinates");
  }
  out.values.resize(n);
  const std::size_t nx = out.dims[0], ny = out.dims[1], nz = out.dims[2];
  for(std::size_t k = 0; k < nz; ++k)
    for(std::size_t j = 0; j < ny; ++j)
      for(std::size_t i = 0; i < nx; ++i)
      {
        const std::size_t si = flip[0] ? nx - 1 - i : i, sj = flip[1] ? ny - 1 - j : j, sk = flip[2] ? nz - 1 - k : k;
        out.values[out.index(i, j, k)] = raw[si + nx * (sj + ny * sk)];
      }
  internal::check_image_geometry(out);
  return out;
}

} // namespace RevisedDelaunay

#endif // REVISED_DELAUNAY_READ_NIFTI_H
