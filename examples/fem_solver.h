// The linear solver of rd_corotational_fem: conjugate gradients on the
// assembled system with a diagonal or a two-level preconditioner, the
// vector work split over TBB's threads with sums in a fixed order (the same
// answer on any thread count).
#ifndef REVISED_DELAUNAY_EXAMPLES_FEM_SOLVER_H
#define REVISED_DELAUNAY_EXAMPLES_FEM_SOLVER_H

#include <RevisedDelaunay/internal/simulation/linear_elasticity.h>

#ifdef CGAL_LINKED_WITH_TBB
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_reduce.h>
#endif

#include <Eigen/Dense>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <map>
#include <vector>

namespace rd_fem {

namespace sim = RevisedDelaunay::internal::simulation;
using RevisedDelaunay::Index;

template <class F>
void for_range(std::size_t n, const F& f)
{
#ifdef CGAL_LINKED_WITH_TBB
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 512), [&](const tbb::blocked_range<std::size_t>& r) {
    for(std::size_t i = r.begin(); i != r.end(); ++i)
      f(i);
  });
#else
  for(std::size_t i = 0; i < n; ++i)
    f(i);
#endif
}

// sum_i f(i), in a fixed association order whatever the thread count.
template <class F>
double sum_range(std::size_t n, const F& f)
{
#ifdef CGAL_LINKED_WITH_TBB
  return tbb::parallel_deterministic_reduce(
      tbb::blocked_range<std::size_t>(0, n, 1024), 0.0,
      [&](const tbb::blocked_range<std::size_t>& r, double acc) {
        for(std::size_t i = r.begin(); i != r.end(); ++i)
          acc += f(i);
        return acc;
      },
      [](double a, double b) { return a + b; });
#else
  double acc = 0;
  for(std::size_t i = 0; i < n; ++i)
    acc += f(i);
  return acc;
#endif
}

// y = A x for the symmetric A in compressed columns: column i is row i, so
// each thread writes its own rows.
inline void multiply(const sim::Sparse_matrix& a, const Eigen::VectorXd& x, Eigen::VectorXd& y)
{
  const int* outer = a.outerIndexPtr();
  const int* inner = a.innerIndexPtr();
  const double* value = a.valuePtr();
  for_range(std::size_t(a.cols()), [&](std::size_t i) {
    double acc = 0;
    for(int k = outer[i]; k < outer[i + 1]; ++k)
      acc += value[k] * x[inner[k]];
    y[Eigen::Index(i)] = acc;
  });
}

// Preconditioned CG from the guess in `x` until the residual is below
// `tolerance` times `scale` (the load's norm: a residual relative to the
// right-hand side alone would tighten as the body comes to rest), or
// `max_iterations`; returns the iterations. `precondition(r, z)` sets z = P^-1 r.
template <class Preconditioner>
std::size_t conjugate_gradients(const sim::Sparse_matrix& a, const Eigen::VectorXd& b, Eigen::VectorXd& x,
                                double tolerance, double scale, std::size_t max_iterations,
                                const Preconditioner& precondition, double& residual)
{
  const std::size_t n = std::size_t(b.size());
  Eigen::VectorXd r(b.size()), z(b.size()), p(b.size()), q(b.size());
  multiply(a, x, q);
  for_range(n, [&](std::size_t i) { r[Eigen::Index(i)] = b[Eigen::Index(i)] - q[Eigen::Index(i)]; });
  precondition(r, z);
  p = z;
  const double b_norm = scale;
  double rz = sum_range(n, [&](std::size_t i) { return r[Eigen::Index(i)] * z[Eigen::Index(i)]; });
  for(std::size_t it = 0; it < max_iterations; ++it)
  {
    const double r_norm = std::sqrt(sum_range(n, [&](std::size_t i) { return r[Eigen::Index(i)] * r[Eigen::Index(i)]; }));
    residual = r_norm / b_norm;
    if(r_norm <= tolerance * b_norm)
      return it;
    multiply(a, p, q);
    const double alpha = rz / sum_range(n, [&](std::size_t i) { return p[Eigen::Index(i)] * q[Eigen::Index(i)]; });
    for_range(n, [&](std::size_t i) {
      x[Eigen::Index(i)] += alpha * p[Eigen::Index(i)];
      r[Eigen::Index(i)] -= alpha * q[Eigen::Index(i)];
    });
    precondition(r, z);
    const double rz_new = sum_range(n, [&](std::size_t i) { return r[Eigen::Index(i)] * z[Eigen::Index(i)]; });
    const double beta = rz_new / rz;
    rz = rz_new;
    for_range(n, [&](std::size_t i) { p[Eigen::Index(i)] = z[Eigen::Index(i)] + beta * p[Eigen::Index(i)]; });
  }
  const double r_norm = std::sqrt(sum_range(n, [&](std::size_t i) { return r[Eigen::Index(i)] * r[Eigen::Index(i)]; }));
  residual = r_norm / b_norm;
  return max_iterations;
}

/*!
 * A two-level additive preconditioner, z = B^-1 r + P Ac^-1 P^T r.
 *
 * B holds each vertex's 3x3 diagonal block (block Jacobi, which damps the
 * short waves); P spans the rigid motions of groups of about
 * `per_aggregate` vertices (the cells of a grid over the body, each
 * with 3 translations and 3 rotations about its centre) and Ac = P^T A P
 * corrects the long waves that Jacobi needs hundreds of iterations for.
 * Both parts are symmetric positive definite, so CG stays CG. Built from
 * one matrix and kept: with moderate rotations the co-rotated system stays
 * close to it. The coarse solve is a product with Ac's inverse, which
 * splits over the threads (triangular solves would not).
 */
class Two_level_preconditioner
{
public:
  void build(const sim::Sparse_matrix& a, const std::vector<Eigen::Vector3d>& x, const std::vector<char>& fixed,
             std::size_t per_aggregate)
  {
    const std::size_t n = x.size();
    aggregate(x, fixed, per_aggregate);
    m_rows.assign(18 * n, 0.0);
    for(std::size_t v = 0; v < n; ++v)
      if(m_aggregate[v] >= 0)
        for(int d = 0; d < 3; ++d)
        {
          double* p = m_rows.data() + 6 * (3 * v + std::size_t(d));
          p[d] = 1; // translation along d
          const Eigen::Vector3d& o = m_offset[v];
          for(int k = 0; k < 3; ++k)
            p[3 + k] = Eigen::Vector3d::Unit(k).cross(o)[d]; // rotation about axis k
        }
    const Eigen::Index nc = 6 * Eigen::Index(m_count);
    Eigen::MatrixXd ac = Eigen::MatrixXd::Zero(nc, nc);
    const int* outer = a.outerIndexPtr();
    const int* inner = a.innerIndexPtr();
    const double* value = a.valuePtr();
    for(Eigen::Index j = 0; j < a.cols(); ++j)
    {
      const std::size_t vj = std::size_t(j / 3);
      if(m_aggregate[vj] < 0)
        continue;
      const double* pj = row(vj, int(j % 3));
      for(int k = outer[j]; k < outer[j + 1]; ++k)
      {
        const std::size_t vi = std::size_t(inner[k] / 3);
        if(m_aggregate[vi] < 0)
          continue;
        const double* pi = row(vi, inner[k] % 3);
        const Eigen::Index bi = 6 * m_aggregate[vi], bj = 6 * m_aggregate[vj];
        for(int r = 0; r < 6; ++r)
          for(int c = 0; c < 6; ++c)
            ac(bi + r, bj + c) += pi[r] * value[k] * pj[c];
      }
    }
    // A group of one or two vertices (or on a line) has rotations that do
    // not move it: a tiny shift keeps Ac definite.
    ac.diagonal().array() += 1e-12 * ac.diagonal().maxCoeff();
    m_coarse_inverse = ac.llt().solve(Eigen::MatrixXd::Identity(nc, nc));
    m_block_inverse.resize(n);
    for(std::size_t v = 0; v < n; ++v)
    {
      Eigen::Matrix3d b;
      for(int r = 0; r < 3; ++r)
        for(int c = 0; c < 3; ++c)
          b(r, c) = a.coeff(Eigen::Index(3 * v + r), Eigen::Index(3 * v + c));
      m_block_inverse[v] = b.inverse();
    }
    m_rc.resize(nc);
    m_zc.resize(nc);
  }

  /// The groups (not counting clamped vertices, which are in none).
  int aggregates() const { return m_count; }

  void apply(const Eigen::VectorXd& r, Eigen::VectorXd& z) const
  {
    for_range(m_members.size(), [&](std::size_t g) {
      double acc[6] = {0, 0, 0, 0, 0, 0};
      for(Index v : m_members[g])
        for(int d = 0; d < 3; ++d)
        {
          const double* p = row(v, d);
          const double rv = r[Eigen::Index(3 * v + std::size_t(d))];
          for(int k = 0; k < 6; ++k)
            acc[k] += p[k] * rv;
        }
      for(int k = 0; k < 6; ++k)
        m_rc[Eigen::Index(6 * g + std::size_t(k))] = acc[k];
    });
    for_range(std::size_t(m_rc.size()), [&](std::size_t i) {
      m_zc[Eigen::Index(i)] = m_coarse_inverse.col(Eigen::Index(i)).dot(m_rc); // symmetric: a column is a row
    });
    for_range(m_aggregate.size(), [&](std::size_t v) {
      const Eigen::Vector3d zv = m_block_inverse[v] * r.segment<3>(Eigen::Index(3 * v));
      for(int d = 0; d < 3; ++d)
      {
        double acc = zv[d];
        if(m_aggregate[v] >= 0)
        {
          const double* p = row(v, d);
          const Eigen::Index b = 6 * m_aggregate[v];
          for(int k = 0; k < 6; ++k)
            acc += p[k] * m_zc[b + k];
        }
        z[Eigen::Index(3 * v + std::size_t(d))] = acc;
      }
    });
  }

private:
  // Groups: the non-empty cells of a grid, its spacing scaled until their
  // number is within a quarter of n / per_aggregate (a body fills only part
  // of its box). Numbered by their first vertex: deterministic.
  void aggregate(const std::vector<Eigen::Vector3d>& x, const std::vector<char>& fixed, std::size_t per_aggregate)
  {
    const std::size_t n = x.size();
    Eigen::Vector3d lo = x[0], hi = x[0];
    for(const auto& p : x)
    {
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
    const double target = std::max(1.0, double(n) / double(std::max<std::size_t>(per_aggregate, 1)));
    double h = std::cbrt((hi - lo).cwiseMax(1e-300).prod() / target);
    for(int attempt = 0; attempt < 12; ++attempt)
    {
      m_aggregate.assign(n, -1);
      std::map<std::array<long, 3>, int> cell;
      for(std::size_t v = 0; v < n; ++v)
        if(!fixed[v])
        {
          std::array<long, 3> k;
          for(int d = 0; d < 3; ++d)
            k[std::size_t(d)] = long(std::floor((x[v][d] - lo[d]) / h));
          m_aggregate[v] = cell.emplace(k, int(cell.size())).first->second;
        }
      m_count = int(cell.size());
      const double ratio = double(std::max(m_count, 1)) / target;
      if(ratio > 0.8 && ratio < 1.25)
        break;
      h *= std::cbrt(ratio);
    }
    std::vector<Eigen::Vector3d> centre(std::size_t(m_count), Eigen::Vector3d::Zero());
    m_members.assign(std::size_t(m_count), {});
    for(std::size_t v = 0; v < n; ++v)
      if(m_aggregate[v] >= 0)
      {
        centre[std::size_t(m_aggregate[v])] += x[v];
        m_members[std::size_t(m_aggregate[v])].push_back(Index(v));
      }
    m_offset.assign(n, Eigen::Vector3d::Zero());
    for(std::size_t v = 0; v < n; ++v)
      if(m_aggregate[v] >= 0)
      {
        const std::size_t g = std::size_t(m_aggregate[v]);
        m_offset[v] = x[v] - centre[g] / double(m_members[g].size());
      }
  }

  // Row (v, d) of P, its 6 entries in the columns of v's group.
  const double* row(std::size_t v, int d) const { return m_rows.data() + 6 * (3 * v + std::size_t(d)); }

  std::vector<int> m_aggregate; // per vertex, -1 if clamped
  std::vector<std::vector<Index>> m_members;
  std::vector<Eigen::Vector3d> m_offset; // from the group's centre
  std::vector<double> m_rows;
  int m_count = 0;
  Eigen::MatrixXd m_coarse_inverse;
  std::vector<Eigen::Matrix3d> m_block_inverse;
  mutable Eigen::VectorXd m_rc, m_zc;
};

} // namespace rd_fem

#endif // REVISED_DELAUNAY_EXAMPLES_FEM_SOLVER_H
