// A point deep in the kernel of a polyhedron given by its outward boundary
// faces: the centre of the largest ball inside all their inner half-spaces
// (the Chebyshev centre), a linear program in four unknowns (x, y, z and the
// radius r) that the recovery solves for Steiner points.
//
// Two solvers of the same program. CGAL's exact one (Gmpzf), which the
// first recovery uses, and one in doubles: an active-set (primal simplex)
// method with Bland's rule and a step limit that grows with the number of
// faces, so that it always ends soon, which the second recovery uses
// (recover_boundary.h): on the thin, nearly empty kernels its reflex-edge
// trials meet, the exact solver ran for 18 minutes and more on one call.
// Exactness is not needed for the answer: the point is a candidate, and
// every cell made from it is checked by the exact orientation afterwards.
#ifndef REVISED_DELAUNAY_INTERNAL_RECOVERY_KERNEL_POINT_H
#define REVISED_DELAUNAY_INTERNAL_RECOVERY_KERNEL_POINT_H

#include <RevisedDelaunay/internal/recovery/working_mesh.h>

#include <CGAL/Gmpzf.h>
#include <CGAL/QP_functions.h>
#include <CGAL/QP_models.h>
#include <CGAL/number_utils.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <vector>

namespace RevisedDelaunay {
namespace internal {

/// Solves the n x n system M v = rhs (n <= 4) by Gaussian elimination with
/// partial pivoting; false if M is singular to working precision.
inline bool solve_small_system(int n, double M[4][4], double rhs[4], double v[4])
{
  double big = 0;
  for(int i = 0; i < n; ++i)
    for(int j = 0; j < n; ++j)
      big = std::max(big, std::abs(M[i][j]));
  if(!(big > 0))
    return false;
  for(int col = 0; col < n; ++col)
  {
    int pivot = col;
    for(int i = col + 1; i < n; ++i)
      if(std::abs(M[i][col]) > std::abs(M[pivot][col]))
        pivot = i;
    if(!(std::abs(M[pivot][col]) > 1e-13 * big))
      return false;
    if(pivot != col)
    {
      for(int j = 0; j < n; ++j)
        std::swap(M[pivot][j], M[col][j]);
      std::swap(rhs[pivot], rhs[col]);
    }
    for(int i = col + 1; i < n; ++i)
    {
      const double f = M[i][col] / M[col][col];
      for(int j = col; j < n; ++j)
        M[i][j] -= f * M[col][j];
      rhs[i] -= f * rhs[col];
    }
  }
  for(int i = n - 1; i >= 0; --i)
  {
    double s = rhs[i];
    for(int j = i + 1; j < n; ++j)
      s -= M[i][j] * v[j];
    v[i] = s / M[i][i];
  }
  return true;
}

/*!
 * Maximizes the last unknown r of z = (x, y, z, r) subject to
 * rows[i] . z <= rhs[i], starting from the feasible point `z` with the rows
 * in `active` tight on it (at most 4, independent). Each step either moves
 * along the objective's projection on the active rows' null space until a
 * row blocks, or drops an active row of negative multiplier (the smallest
 * such index, and the smallest blocking index on ties: Bland's rule, so
 * that degenerate steps cannot cycle). False if the step limit is reached
 * or the active rows become dependent to working precision.
 */
inline bool maximize_last_unknown(const std::vector<std::array<double, 4>>& rows, const std::vector<double>& rhs,
                                  std::array<double, 4>& z, std::vector<std::size_t> active, std::size_t max_steps)
{
  auto dot = [](const std::array<double, 4>& a, const double* d) {
    return a[0] * d[0] + a[1] * d[1] + a[2] * d[2] + a[3] * d[3];
  };
  const double c[4] = {0, 0, 0, 1};
  std::vector<char> in(rows.size(), 0);
  for(std::size_t i : active)
    in[i] = 1;
  for(std::size_t step = 0; step < max_steps; ++step)
  {
    const int m = int(active.size());
    // y solves (A A^T) y = A c; then c - A^T y is c's part off the active rows.
    double d[4] = {0, 0, 0, 1}, y[4] = {0, 0, 0, 0};
    if(m > 0)
    {
      double G[4][4], g[4];
      for(int i = 0; i < m; ++i)
      {
        for(int j = 0; j < m; ++j)
          G[i][j] = dot(rows[active[i]], rows[active[j]].data());
        g[i] = dot(rows[active[i]], c);
      }
      if(!solve_small_system(m, G, g, y))
        return false;
      for(int i = 0; i < m; ++i)
        for(int k = 0; k < 4; ++k)
          d[k] -= y[i] * rows[active[i]][k];
    }
    const double dn = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2] + d[3] * d[3]);
    if(m == 4 || dn < 1e-12)
    {
      // c is spanned by the active rows: optimal unless a multiplier is negative.
      int drop = -1;
      for(int i = 0; i < m; ++i)
        if(y[i] < -1e-12 && (drop < 0 || active[i] < active[std::size_t(drop)]))
          drop = i;
      if(drop < 0)
        return true;
      in[active[std::size_t(drop)]] = 0;
      active.erase(active.begin() + drop);
      continue;
    }
    std::size_t enter = rows.size();
    double t_min = 0;
    for(std::size_t i = 0; i < rows.size(); ++i)
    {
      if(in[i])
        continue;
      const double ad = dot(rows[i], d);
      if(!(ad > 1e-12 * dn))
        continue;
      const double t = std::max(0.0, rhs[i] - dot(rows[i], z.data())) / ad;
      if(enter == rows.size() || t < t_min)
        enter = i, t_min = t;
    }
    if(enter == rows.size())
      return false; // unbounded: the caller bounds every unknown, so only by rounding
    for(int k = 0; k < 4; ++k)
      z[std::size_t(k)] += t_min * d[k];
    in[enter] = 1;
    active.push_back(enter);
  }
  return false;
}

/// The program's face rows (unit outward normal, 1) . (x, y, z, r) <= the
/// plane's offset, and the faces' bounding box; false without a face.
template <class Point_3, class Faces>
bool kernel_rows(const std::vector<Point_3>& points, const Faces& faces, std::vector<std::array<double, 4>>& rows,
                 std::vector<double>& rhs, double lo[3], double hi[3])
{
  rows.clear();
  rhs.clear();
  for(int k = 0; k < 3; ++k)
    lo[k] = 1e300, hi[k] = -1e300;
  for(const auto& f : faces)
  {
    double P[3][3];
    const Index v[3] = {f[0], f[1], f[2]};
    for(int j = 0; j < 3; ++j)
    {
      const Point_3& q = points[v[j]];
      P[j][0] = CGAL::to_double(q.x());
      P[j][1] = CGAL::to_double(q.y());
      P[j][2] = CGAL::to_double(q.z());
      for(int k = 0; k < 3; ++k)
      {
        lo[k] = std::min(lo[k], P[j][k]);
        hi[k] = std::max(hi[k], P[j][k]);
      }
    }
    const double u[3] = {P[1][0] - P[0][0], P[1][1] - P[0][1], P[1][2] - P[0][2]};
    const double w[3] = {P[2][0] - P[0][0], P[2][1] - P[0][1], P[2][2] - P[0][2]};
    const double n[3] = {u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2], u[0] * w[1] - u[1] * w[0]};
    const double len = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    if(!(len > 0))
      continue;
    rows.push_back({n[0] / len, n[1] / len, n[2] / len, 1.0});
    rhs.push_back((n[0] * P[0][0] + n[1] * P[0][1] + n[2] * P[0][2]) / len);
  }
  return !rows.empty();
}

/// Which solver kernel_point() uses.
enum class Kernel_solver
{
  exact,  ///< CGAL's exact LP solver on the rounded planes
  bounded ///< the active-set method in doubles, with its step limit
};

/*!
 * A point deep in the kernel of the polyhedron bounded by the outward faces
 * (vertex triples into `points`): the centre of the largest ball inside all
 * their inner half-spaces and the faces' bounding box. False if the kernel
 * is empty or too thin to hold a ball of a billionth of the box's size, or
 * if the bounded solver reaches its step limit.
 */
template <class Point_3, class Faces>
bool kernel_point(const std::vector<Point_3>& points, const Faces& faces, Point_3& p,
                  Kernel_solver solver = Kernel_solver::bounded)
{
  std::vector<std::array<double, 4>> rows;
  std::vector<double> rhs;
  double lo[3], hi[3];
  if(!kernel_rows(points, faces, rows, rhs, lo, hi))
    return false;
  const std::size_t face_rows = rows.size();
  const double scale = std::max({hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]});
  std::array<double, 4> z{};
  if(solver == Kernel_solver::exact)
  {
    CGAL::Quadratic_program<double> lp(CGAL::SMALLER, false, 0, false, 0);
    for(std::size_t i = 0; i < face_rows; ++i)
    {
      for(int k = 0; k < 4; ++k)
        lp.set_a(k, int(i), rows[i][std::size_t(k)]);
      lp.set_b(int(i), rhs[i]);
    }
    for(int k = 0; k < 3; ++k)
    {
      lp.set_l(k, true, lo[k]);
      lp.set_u(k, true, hi[k]);
    }
    lp.set_u(3, true, scale);
    lp.set_c(3, -1.0);
    const CGAL::Quadratic_program_solution<CGAL::Gmpzf> s = CGAL::solve_linear_program(lp, CGAL::Gmpzf());
    if(!s.is_optimal())
      return false;
    std::size_t k = 0;
    for(auto it = s.variable_values_begin(); it != s.variable_values_end() && k < 4; ++it, ++k)
      z[k] = CGAL::to_double(*it);
    if(k < 4)
      return false;
  }
  else
  {
    if(!(scale > 0))
      return false;
    for(int k = 0; k < 3; ++k)
    {
      std::array<double, 4> up{0, 0, 0, 0}, down{0, 0, 0, 0};
      up[std::size_t(k)] = 1;
      down[std::size_t(k)] = -1;
      rows.push_back(up);
      rhs.push_back(hi[k]);
      rows.push_back(down);
      rhs.push_back(-lo[k]);
    }
    rows.push_back({0, 0, 0, 1});
    rhs.push_back(scale);
    // Start at the box's centre with the radius the nearest face plane
    // allows (negative if the centre is outside): feasible, one row tight.
    z = {(lo[0] + hi[0]) / 2, (lo[1] + hi[1]) / 2, (lo[2] + hi[2]) / 2, scale};
    std::size_t tight = rows.size() - 1;
    for(std::size_t i = 0; i < face_rows; ++i)
    {
      const double r = rhs[i] - (rows[i][0] * z[0] + rows[i][1] * z[1] + rows[i][2] * z[2]);
      if(r < z[3])
        z[3] = r, tight = i;
    }
    const std::size_t max_steps = 64 + 8 * rows.size();
    if(!maximize_last_unknown(rows, rhs, z, {tight}, max_steps))
      return false;
  }
  if(!(z[3] > 1e-9 * scale))
    return false;
  p = Point_3(z[0], z[1], z[2]);
  return true;
}

} // namespace internal
} // namespace RevisedDelaunay

#endif // REVISED_DELAUNAY_INTERNAL_RECOVERY_KERNEL_POINT_H
