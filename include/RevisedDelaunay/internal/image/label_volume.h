// The organ as a binary volume cropped from an image, and what the
// segmentation needs from it: connected components, Euler characteristic,
// distance transform, Gaussian smoothing, trilinear sampling and the
// intensities of a gray-level organ (its iso-surface: iso_surface.h).
#ifndef REVISED_DELAUNAY_INTERNAL_LABEL_VOLUME_H
#define REVISED_DELAUNAY_INTERNAL_LABEL_VOLUME_H

#include <RevisedDelaunay/Errors.h>
#include <RevisedDelaunay/read_image.h>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

namespace RevisedDelaunay {
namespace internal {

using Volume_kernel = CGAL::Exact_predicates_inexact_constructions_kernel;

/*!
 * A binary volume: the voxels of one organ, cropped to their bounding box
 * plus `margin` empty voxels on every side (so that smoothing and the
 * iso-surface never touch the crop's border).
 */
struct Label_volume
{
  std::array<long, 3> n{{0, 0, 0}};      // crop size
  std::array<long, 3> offset{{0, 0, 0}}; // image index of crop voxel (0,0,0)
  std::array<double, 3> spacing{{1, 1, 1}};
  std::array<double, 3> origin{{0, 0, 0}}; // world position of crop voxel (0,0,0)
  std::vector<std::uint8_t> mask;          // 1 inside
  std::size_t count = 0;                   // voxels inside
  // A gray-level organ also keeps the crop's intensities and its threshold
  // (mask = intensity >= level), so that its iso-surface is the one of the
  // trilinear interpolant; empty for a label.
  std::vector<float> intensity;
  double level = 0.5;

  std::size_t size() const { return std::size_t(n[0] * n[1] * n[2]); }
  long id(long i, long j, long k) const { return i + n[0] * (j + n[1] * k); }
  bool inside(long i, long j, long k) const
  {
    return i >= 0 && j >= 0 && k >= 0 && i < n[0] && j < n[1] && k < n[2] && mask[std::size_t(id(i, j, k))] != 0;
  }
  std::array<long, 3> ijk(long v) const { return {{v % n[0], (v / n[0]) % n[1], v / (n[0] * n[1])}}; }
  Volume_kernel::Point_3 point(long i, long j, long k) const
  {
    return Volume_kernel::Point_3(origin[0] + double(i) * spacing[0], origin[1] + double(j) * spacing[1],
                                  origin[2] + double(k) * spacing[2]);
  }
  double voxel_volume() const { return spacing[0] * spacing[1] * spacing[2]; }
};

/*!
 * The voxels of `image` for which `selected(value)` holds, cropped with
 * `margin`. \throws Input_error(`empty_input`) naming `what` (e.g. "label 7")
 * and, for a labelled image, the values present.
 */
template <class Predicate>
Label_volume extract_region(const Voxel_image_3& image, const Predicate& selected, long margin, const std::string& what)
{
  const long nx = long(image.dims[0]), ny = long(image.dims[1]), nz = long(image.dims[2]);
  long lo[3] = {nx, ny, nz}, hi[3] = {-1, -1, -1};
  for(long k = 0; k < nz; ++k)
    for(long j = 0; j < ny; ++j)
    {
      const float* row = image.values.data() + image.index(0, std::size_t(j), std::size_t(k));
      for(long i = 0; i < nx; ++i)
        if(selected(row[i]))
        {
          lo[0] = std::min(lo[0], i), hi[0] = std::max(hi[0], i);
          lo[1] = std::min(lo[1], j), hi[1] = std::max(hi[1], j);
          lo[2] = std::min(lo[2], k), hi[2] = std::max(hi[2], k);
        }
    }
  if(hi[0] < 0)
  {
    std::string present;
    if(image.integral)
    {
      std::vector<float> values;
      for(float v : image.values)
        if(values.size() <= 16 && std::find(values.begin(), values.end(), v) == values.end())
          values.push_back(v);
      std::sort(values.begin(), values.end());
      for(std::size_t i = 0; i < values.size() && i < 16; ++i)
        present += (i ? ", " : "") + std::to_string(long(values[i]));
      if(values.size() > 16)
        present += ", ...";
      present = " (values present: " + present + ")";
    }
    else
    {
      const auto mm = std::minmax_element(image.values.begin(), image.values.end());
      present = " (intensities range from " + std::to_string(*mm.first) + " to " + std::to_string(*mm.second) + ")";
    }
    throw Input_error(Input_error_kind::empty_input, what + " is empty: no voxel of " + image.name + " is selected" + present);
  }
  Label_volume v;
  for(int a = 0; a < 3; ++a)
  {
    v.offset[a] = lo[a] - margin;
    v.n[a] = hi[a] - lo[a] + 1 + 2 * margin;
    v.spacing[a] = image.spacing[a];
    v.origin[a] = image.origin[a] + double(v.offset[a]) * image.spacing[a];
  }
  v.mask.assign(v.size(), 0);
  for(long k = lo[2]; k <= hi[2]; ++k)
    for(long j = lo[1]; j <= hi[1]; ++j)
      for(long i = lo[0]; i <= hi[0]; ++i)
        if(selected(image.value(std::size_t(i), std::size_t(j), std::size_t(k))))
        {
          v.mask[std::size_t(v.id(i - v.offset[0], j - v.offset[1], k - v.offset[2]))] = 1;
          ++v.count;
        }
  return v;
}

/*!
 * Keeps only the 26-connected component of `v` that contains voxel `seed`
 * (a crop id), or the largest one when `seed` < 0; returns the number of
 * components and the size of the one kept in `kept`.
 */
inline std::size_t keep_component(Label_volume& v, long seed, std::size_t& kept)
{
  std::vector<std::int32_t> comp(v.size(), -1);
  std::vector<std::size_t> sizes;
  std::vector<long> stack;
  for(long start = 0; start < long(v.size()); ++start)
  {
    if(!v.mask[std::size_t(start)] || comp[std::size_t(start)] >= 0)
      continue;
    const std::int32_t c = std::int32_t(sizes.size());
    sizes.push_back(0);
    comp[std::size_t(start)] = c;
    stack.assign(1, start);
    while(!stack.empty())
    {
      const long id = stack.back();
      stack.pop_back();
      ++sizes[std::size_t(c)];
      const auto p = v.ijk(id);
      for(long dk = -1; dk <= 1; ++dk)
        for(long dj = -1; dj <= 1; ++dj)
          for(long di = -1; di <= 1; ++di)
          {
            const long i = p[0] + di, j = p[1] + dj, k = p[2] + dk;
            if(!v.inside(i, j, k))
              continue;
            const long q = v.id(i, j, k);
            if(comp[std::size_t(q)] < 0)
            {
              comp[std::size_t(q)] = c;
              stack.push_back(q);
            }
          }
    }
  }
  std::int32_t keep = 0;
  if(seed >= 0)
    keep = comp[std::size_t(seed)];
  else
    keep = std::int32_t(std::max_element(sizes.begin(), sizes.end()) - sizes.begin());
  kept = 0;
  for(std::size_t i = 0; i < v.size(); ++i)
    if(v.mask[i] && comp[i] != keep)
      v.mask[i] = 0;
  kept = sizes[std::size_t(keep)];
  v.count = kept;
  return sizes.size();
}

/*!
 * Euler characteristic of the union of the closed voxels: V - E + F - C of
 * the cubical complex. For one connected solid it is 1 - g + c (g handles,
 * c enclosed cavities), so a ball-like organ (boundary of genus 0) has 1.
 */
inline long euler_characteristic(const Label_volume& v)
{
  long chi = 0;
  const auto in = [&](long i, long j, long k) { return v.inside(i, j, k); };
  for(long k = 0; k <= v.n[2]; ++k)
    for(long j = 0; j <= v.n[1]; ++j)
      for(long i = 0; i <= v.n[0]; ++i)
      {
        // the 8 voxels around grid point (i,j,k) are (i-a, j-b, k-c), a,b,c in {0,1}
        bool c[2][2][2];
        bool any = false;
        for(int a = 0; a < 2; ++a)
          for(int b = 0; b < 2; ++b)
            for(int d = 0; d < 2; ++d)
              any |= (c[a][b][d] = in(i - a, j - b, k - d));
        if(!any)
          continue;
        ++chi;                                                   // the grid point
        chi -= (c[0][0][0] || c[0][1][0] || c[0][0][1] || c[0][1][1]); // x edge from it
        chi -= (c[0][0][0] || c[1][0][0] || c[0][0][1] || c[1][0][1]); // y edge
        chi -= (c[0][0][0] || c[1][0][0] || c[0][1][0] || c[1][1][0]); // z edge
        chi += (c[0][0][0] || c[1][0][0]);                         // face normal to x
        chi += (c[0][0][0] || c[0][1][0]);                         // face normal to y
        chi += (c[0][0][0] || c[0][0][1]);                         // face normal to z
        chi -= c[0][0][0];                                         // the voxel
      }
  return chi;
}

/// Squared distance transform along one line (Felzenszwalb and Huttenlocher),
/// samples `step` apart; `f` is overwritten with the result.
inline void distance_transform_1d(std::vector<double>& f, double step, std::vector<double>& d,
                                  std::vector<long>& hull, std::vector<double>& cut)
{
  const long n = long(f.size());
  d.resize(std::size_t(n));
  hull.resize(std::size_t(n));
  cut.resize(std::size_t(n) + 1);
  const double inf = std::numeric_limits<double>::infinity();
  long k = -1;
  for(long q = 0; q < n; ++q)
  {
    if(f[std::size_t(q)] == inf)
      continue;
    const double xq = double(q) * step;
    double s = -inf;
    while(k >= 0)
    {
      const long p = hull[std::size_t(k)];
      const double xp = double(p) * step;
      s = ((f[std::size_t(q)] + xq * xq) - (f[std::size_t(p)] + xp * xp)) / (2 * (xq - xp));
      if(s > cut[std::size_t(k)])
        break;
      --k;
    }
    ++k;
    hull[std::size_t(k)] = q;
    cut[std::size_t(k)] = (k == 0) ? -inf : s;
  }
  if(k < 0)
  {
    d.assign(std::size_t(n), inf);
  }
  else
  {
    cut[std::size_t(k) + 1] = inf;
    long j = 0;
    for(long q = 0; q < n; ++q)
    {
      const double x = double(q) * step;
      while(cut[std::size_t(j) + 1] < x)
        ++j;
      const long p = hull[std::size_t(j)];
      const double dx = x - double(p) * step;
      d[std::size_t(q)] = dx * dx + f[std::size_t(p)];
    }
  }
  f.swap(d);
}

/// Squared Euclidean distance (world units) from each voxel centre to the
/// nearest voxel centre outside the organ (0 outside), or, with `to_inside`,
/// to the nearest one inside (0 inside).
inline std::vector<double> squared_distance_to_outside(const Label_volume& v, bool to_inside = false)
{
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<double> dt(v.size());
  for(std::size_t i = 0; i < v.size(); ++i)
    dt[i] = (v.mask[i] != 0) != to_inside ? inf : 0.0;
  std::vector<double> line, scratch, cut;
  std::vector<long> hull;
  for(int axis = 0; axis < 3; ++axis)
  {
    const int a1 = (axis + 1) % 3, a2 = (axis + 2) % 3;
    long stride[3] = {1, v.n[0], v.n[0] * v.n[1]};
    line.resize(std::size_t(v.n[axis]));
    for(long u = 0; u < v.n[a1]; ++u)
      for(long w = 0; w < v.n[a2]; ++w)
      {
        const long base = u * stride[a1] + w * stride[a2];
        for(long t = 0; t < v.n[axis]; ++t)
          line[std::size_t(t)] = dt[std::size_t(base + t * stride[axis])];
        distance_transform_1d(line, v.spacing[axis], scratch, hull, cut);
        for(long t = 0; t < v.n[axis]; ++t)
          dt[std::size_t(base + t * stride[axis])] = line[std::size_t(t)];
      }
  }
  return dt;
}

/*!
 * The label at voxel resolution as a field for the balloon: 0.5 + sd / (2
 * `width`), clamped to [0, 1], where sd is the signed distance of a voxel
 * centre to the nearest centre on the other side of the label (+ inside,
 * - outside, world units; exact Euclidean distance transform). Along the
 * segment between an inside and an outside centre the level 0.5 of the
 * trilinear interpolant is at the fraction d_in / (d_in + d_out): at the
 * midpoint, where the label boundary (the marching iso-surface) is, when the
 * two are each other's nearest (face neighbours across a flat boundary), and
 * always between them. Unlike a Gaussian-smoothed mask, it keeps sheets one
 * voxel thick.
 */
inline std::vector<float> sharp_indicator(const Label_volume& v, double width)
{
  const std::vector<double> in = squared_distance_to_outside(v, false);
  const std::vector<double> out = squared_distance_to_outside(v, true);
  std::vector<float> f(v.size());
  for(std::size_t i = 0; i < v.size(); ++i)
  {
    const double sd = std::sqrt(in[i]) - std::sqrt(out[i]);
    f[i] = float(std::max(0.0, std::min(1.0, 0.5 + 0.5 * sd / width)));
  }
  return f;
}

/*!
 * Where the balloon needs finer triangles: the voxels on one side of the
 * label that the level 0.5 of the smoothed field `smooth` puts on the other
 * side and that are more than `gap` voxels (each axis in its voxel units)
 * from any voxel that the field and the label agree on (thin rims and narrow
 * clefts that the smoothing erased), dilated by `radius` voxels. 1 = fine.
 */
inline std::vector<std::uint8_t> thin_feature_region(const Label_volume& v, const std::vector<float>& smooth,
                                                     double gap, double radius)
{
  Label_volume w = v;
  w.spacing = {{1, 1, 1}};
  // inside the label but outside the smoothed level: distance to the smoothed inside
  for(std::size_t i = 0; i < v.size(); ++i)
    w.mask[i] = smooth[i] >= 0.5f;
  const std::vector<double> to_smooth_inside = squared_distance_to_outside(w, true);
  const std::vector<double> to_smooth_outside = squared_distance_to_outside(w, false);
  for(std::size_t i = 0; i < v.size(); ++i)
  {
    const bool missed = v.mask[i] ? to_smooth_inside[i] > gap * gap : to_smooth_outside[i] > gap * gap;
    w.mask[i] = !missed; // the seeds of the region are the outside of this mask
  }
  const std::vector<double> to_seed = squared_distance_to_outside(w, false);
  std::vector<std::uint8_t> fine(v.size());
  for(std::size_t i = 0; i < v.size(); ++i)
    fine[i] = to_seed[i] <= radius * radius;
  return fine;
}

/// The mask smoothed by a separable Gaussian of `sigma` voxels along each axis.
inline std::vector<float> smoothed_mask(const Label_volume& v, double sigma)
{
  std::vector<float> f(v.mask.begin(), v.mask.end());
  if(!(sigma > 0))
    return f;
  const long r = long(std::ceil(3 * sigma));
  std::vector<float> w(std::size_t(2 * r + 1));
  double sum = 0;
  for(long t = -r; t <= r; ++t)
    sum += (w[std::size_t(t + r)] = float(std::exp(-0.5 * double(t * t) / (sigma * sigma))));
  for(float& x : w)
    x = float(x / sum);
  std::vector<float> line;
  for(int axis = 0; axis < 3; ++axis)
  {
    const int a1 = (axis + 1) % 3, a2 = (axis + 2) % 3;
    long stride[3] = {1, v.n[0], v.n[0] * v.n[1]};
    const long len = v.n[axis];
    line.resize(std::size_t(len));
    for(long u = 0; u < v.n[a1]; ++u)
      for(long s = 0; s < v.n[a2]; ++s)
      {
        const long base = u * stride[a1] + s * stride[a2];
        for(long t = 0; t < len; ++t)
          line[std::size_t(t)] = f[std::size_t(base + t * stride[axis])];
        for(long t = 0; t < len; ++t)
        {
          float acc = 0;
          for(long q = std::max(-r, -t); q <= std::min(r, len - 1 - t); ++q)
            acc += w[std::size_t(q + r)] * line[std::size_t(t + q)];
          f[std::size_t(base + t * stride[axis])] = acc;
        }
      }
  }
  return f;
}

/// Trilinear interpolation of a field on the crop's voxel centres, with its
/// gradient (the exact derivative of the interpolant); 0 outside the crop.
class Field_sampler
{
public:
  Field_sampler(const Label_volume& v, std::vector<float> field) : m_v(v), m_f(std::move(field)) {}

  /// Value at world point `p`, gradient in `g` (per world unit).
  double operator()(const Volume_kernel::Point_3& p, std::array<double, 3>& g) const
  {
    double u[3] = {(p.x() - m_v.origin[0]) / m_v.spacing[0], (p.y() - m_v.origin[1]) / m_v.spacing[1],
                   (p.z() - m_v.origin[2]) / m_v.spacing[2]};
    long i0[3];
    double t[3];
    for(int a = 0; a < 3; ++a)
    {
      const double fl = std::floor(u[a]);
      i0[a] = long(fl);
      t[a] = u[a] - fl;
      if(i0[a] < 0 || i0[a] + 1 >= m_v.n[a])
      {
        g = {{0, 0, 0}};
        return 0;
      }
    }
    double c[2][2][2];
    for(int a = 0; a < 2; ++a)
      for(int b = 0; b < 2; ++b)
        for(int d = 0; d < 2; ++d)
          c[a][b][d] = m_f[std::size_t(m_v.id(i0[0] + a, i0[1] + b, i0[2] + d))];
    const double x = t[0], y = t[1], z = t[2];
    double val = 0, gx = 0, gy = 0, gz = 0;
    for(int a = 0; a < 2; ++a)
      for(int b = 0; b < 2; ++b)
        for(int d = 0; d < 2; ++d)
        {
          const double wx = a ? x : 1 - x, wy = b ? y : 1 - y, wz = d ? z : 1 - z;
          const double sx = a ? 1 : -1, sy = b ? 1 : -1, sz = d ? 1 : -1;
          val += c[a][b][d] * wx * wy * wz;
          gx += c[a][b][d] * sx * wy * wz;
          gy += c[a][b][d] * wx * sy * wz;
          gz += c[a][b][d] * wx * wy * sz;
        }
    g = {{gx / m_v.spacing[0], gy / m_v.spacing[1], gz / m_v.spacing[2]}};
    return val;
  }

  const Label_volume& volume() const { return m_v; }

private:
  const Label_volume& m_v;
  std::vector<float> m_f;
};

} // namespace internal
} // namespace RevisedDelaunay

#endif // REVISED_DELAUNAY_INTERNAL_LABEL_VOLUME_H
