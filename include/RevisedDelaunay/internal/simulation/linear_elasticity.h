// Linear P1 tetrahedra for isotropic linear elasticity: shape-function
// gradients, element stiffness and lumped mass, each element's own largest
// frequency, and the global stiffness assembled block by block.
#ifndef REVISED_DELAUNAY_INTERNAL_SIMULATION_LINEAR_ELASTICITY_H
#define REVISED_DELAUNAY_INTERNAL_SIMULATION_LINEAR_ELASTICITY_H

#include <RevisedDelaunay/Tetrahedral_mesh_3.h>

#include <CGAL/number_utils.h>

#include <Eigen/Dense>
#include <Eigen/Sparse>

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

namespace RevisedDelaunay {
namespace internal {
namespace simulation {

using Matrix12d = Eigen::Matrix<double, 12, 12>;
using Matrix6d = Eigen::Matrix<double, 6, 6>;
using Sparse_matrix = Eigen::SparseMatrix<double>;

/// Lamé's parameters of an isotropic material.
struct Lame_parameters
{
  double lambda;
  double mu;
};

inline Lame_parameters lame_parameters(double young_modulus, double poisson_ratio)
{
  return {young_modulus * poisson_ratio / ((1 + poisson_ratio) * (1 - 2 * poisson_ratio)),
          young_modulus / (2 * (1 + poisson_ratio))};
}

/// A linear tetrahedron: its signed volume and the gradients of its four
/// barycentric shape functions.
struct Linear_tet
{
  double volume = 0;
  std::array<Eigen::Vector3d, 4> gradient;
};

/// False when the tet is flat or inverted (no gradients then).
inline bool make_linear_tet(const std::array<Eigen::Vector3d, 4>& p, Linear_tet& t)
{
  Eigen::Matrix3d J;
  J.col(0) = p[1] - p[0];
  J.col(1) = p[2] - p[0];
  J.col(2) = p[3] - p[0];
  const double det = J.determinant();
  t.volume = det / 6;
  if(!(det > 0) || !std::isfinite(det))
    return false;
  // x = p0 + J xi, so the gradient of N_k = xi_k is row k of J^-1.
  const Eigen::Matrix3d inv = J.inverse();
  t.gradient[0] = -(inv.row(0) + inv.row(1) + inv.row(2)).transpose();
  for(int k = 0; k < 3; ++k)
    t.gradient[k + 1] = inv.row(k).transpose();
  return true;
}

/// The 3x3 block of the element stiffness that couples nodes a and b.
inline Eigen::Matrix3d stiffness_block(const Linear_tet& t, const Lame_parameters& m, int a, int b)
{
  const Eigen::Vector3d& ga = t.gradient[a];
  const Eigen::Vector3d& gb = t.gradient[b];
  Eigen::Matrix3d k = m.lambda * ga * gb.transpose() + m.mu * gb * ga.transpose();
  k.diagonal().array() += m.mu * ga.dot(gb);
  return t.volume * k;
}

inline Matrix12d element_stiffness(const Linear_tet& t, const Lame_parameters& m)
{
  Matrix12d k;
  for(int a = 0; a < 4; ++a)
    for(int b = 0; b < 4; ++b)
      k.block<3, 3>(3 * a, 3 * b) = stiffness_block(t, m, a, b);
  return k;
}

/*!
 * The square root of the Voigt elasticity matrix D (engineering shears),
 * so that K_e = V B^T D B has the nonzero eigenvalues of the 6x6
 * V D^1/2 B B^T D^1/2: one small symmetric eigenproblem per element.
 */
template <class Matrix = Matrix6d> // a template so that including the header instantiates nothing
Matrix elasticity_root(const Lame_parameters& m)
{
  Matrix d = Matrix::Zero();
  d.template topLeftCorner<3, 3>().setConstant(m.lambda);
  for(int i = 0; i < 3; ++i)
  {
    d(i, i) += 2 * m.mu;
    d(3 + i, 3 + i) = m.mu;
  }
  Eigen::SelfAdjointEigenSolver<Matrix> es(d);
  return es.eigenvectors() * es.eigenvalues().cwiseSqrt().asDiagonal() * es.eigenvectors().transpose();
}

/// The largest eigenvalue of the element stiffness K_e.
template <class Matrix>
double element_stiffness_max_eigenvalue(const Linear_tet& t, const Matrix& root)
{
  // B B^T in Voigt order (xx, yy, zz, yz, xz, xy), summed over the nodes.
  Matrix g = Matrix::Zero();
  for(const Eigen::Vector3d& n : t.gradient)
  {
    Eigen::Matrix<double, 6, 3> b;
    b << n.x(), 0, 0, 0, n.y(), 0, 0, 0, n.z(), 0, n.z(), n.y(), n.z(), 0, n.x(), n.y(), n.x(), 0;
    g.noalias() += b * b.transpose();
  }
  const Matrix s = root * g * root;
  Eigen::SelfAdjointEigenSolver<Matrix> es(s, Eigen::EigenvaluesOnly);
  return t.volume * es.eigenvalues()(5);
}

/// Mesh points in metres, as Eigen vectors.
template <class GT>
std::vector<Eigen::Vector3d> points_in_metres(const Tetrahedral_mesh_3<GT>& mesh, double metres_per_unit)
{
  std::vector<Eigen::Vector3d> x(mesh.points.size());
  for(std::size_t i = 0; i < x.size(); ++i)
  {
    const auto& p = mesh.points[i];
    x[i] = metres_per_unit * Eigen::Vector3d(CGAL::to_double(p.x()), CGAL::to_double(p.y()), CGAL::to_double(p.z()));
  }
  return x;
}

inline std::array<Eigen::Vector3d, 4> corners(const std::vector<Eigen::Vector3d>& x, const std::array<Index, 4>& c)
{
  return {x[c[0]], x[c[1]], x[c[2]], x[c[3]]};
}

/*!
 * A symmetric matrix with 3x3 blocks on the vertex graph (each vertex with
 * itself and its edge neighbours), stored as Eigen's compressed columns.
 * The pattern is built once from the cells, so assembly writes in place
 * and needs no triplet list (144 per tet would not fit a large mesh).
 */
class Block_matrix_3
{
public:
  Block_matrix_3(std::size_t vertices, const std::vector<std::array<Index, 4>>& cells)
  {
    std::vector<std::vector<Index>> adjacent(vertices);
    for(std::size_t v = 0; v < vertices; ++v)
      adjacent[v].push_back(Index(v));
    for(const auto& c : cells)
      for(int a = 0; a < 4; ++a)
        for(int b = 0; b < 4; ++b)
          if(a != b)
            adjacent[c[a]].push_back(c[b]);
    m_start.assign(vertices + 1, 0);
    for(std::size_t v = 0; v < vertices; ++v)
    {
      std::sort(adjacent[v].begin(), adjacent[v].end());
      adjacent[v].erase(std::unique(adjacent[v].begin(), adjacent[v].end()), adjacent[v].end());
      m_start[v + 1] = m_start[v] + adjacent[v].size();
    }
    m_neighbor.reserve(m_start.back());
    for(auto& a : adjacent)
      m_neighbor.insert(m_neighbor.end(), a.begin(), a.end());
    const Eigen::Index n = Eigen::Index(3 * vertices);
    m_matrix.resize(n, n);
    m_matrix.resizeNonZeros(Eigen::Index(9 * m_start.back()));
    int* outer = m_matrix.outerIndexPtr();
    int* inner = m_matrix.innerIndexPtr();
    for(std::size_t v = 0; v < vertices; ++v)
    {
      const std::size_t deg = m_start[v + 1] - m_start[v];
      for(int a = 0; a < 3; ++a)
      {
        const std::size_t col_start = 9 * m_start[v] + a * 3 * deg;
        outer[3 * v + a] = int(col_start);
        for(std::size_t j = 0; j < deg; ++j)
          for(int b = 0; b < 3; ++b)
            inner[col_start + 3 * j + b] = int(3 * m_neighbor[m_start[v] + j] + b);
      }
    }
    outer[n] = int(9 * m_start.back());
    std::fill(m_matrix.valuePtr(), m_matrix.valuePtr() + m_matrix.nonZeros(), 0.0);
  }

  /// Adds `k` to the block (row vertex u, column vertex v).
  void add(Index u, Index v, const Eigen::Matrix3d& k)
  {
    const auto first = m_neighbor.begin() + std::ptrdiff_t(m_start[v]);
    const auto last = m_neighbor.begin() + std::ptrdiff_t(m_start[v + 1]);
    const std::size_t j = std::size_t(std::lower_bound(first, last, u) - first);
    const std::size_t deg = m_start[v + 1] - m_start[v];
    double* values = m_matrix.valuePtr();
    for(int a = 0; a < 3; ++a)
    {
      const std::size_t at = 9 * m_start[v] + a * 3 * deg + 3 * j;
      for(int b = 0; b < 3; ++b)
        values[at + b] += k(b, a);
    }
  }

  /// Where block (row vertex u, column vertex v) starts in the values; its
  /// three columns are `column_stride(v)` apart.
  std::size_t block_offset(Index u, Index v) const
  {
    const auto first = m_neighbor.begin() + std::ptrdiff_t(m_start[v]);
    const auto last = m_neighbor.begin() + std::ptrdiff_t(m_start[v + 1]);
    return 9 * m_start[v] + 3 * std::size_t(std::lower_bound(first, last, u) - first);
  }
  std::size_t column_stride(Index v) const { return 3 * (m_start[v + 1] - m_start[v]); }

  /// Zeroes the column block of vertex v (its three columns).
  void clear_column(Index v)
  {
    const std::size_t first = 9 * m_start[v], last = 9 * m_start[v + 1];
    std::fill(m_matrix.valuePtr() + first, m_matrix.valuePtr() + last, 0.0);
  }

  Sparse_matrix& matrix() { return m_matrix; }

private:
  std::vector<std::size_t> m_start;
  std::vector<Index> m_neighbor;
  Sparse_matrix m_matrix;
};

/// The global stiffness of the elements (all of them must be valid).
inline Sparse_matrix assemble_stiffness(std::size_t vertices, const std::vector<std::array<Index, 4>>& cells,
                                        const std::vector<Linear_tet>& tets, const Lame_parameters& m)
{
  Block_matrix_3 k(vertices, cells);
  for(std::size_t e = 0; e < cells.size(); ++e)
    for(int a = 0; a < 4; ++a)
      for(int b = 0; b < 4; ++b)
        k.add(cells[e][a], cells[e][b], stiffness_block(tets[e], m, a, b));
  return std::move(k.matrix());
}

/// The lumped mass of each vertex: a quarter of each incident tet's mass.
inline std::vector<double> lumped_masses(std::size_t vertices, const std::vector<std::array<Index, 4>>& cells,
                                         const std::vector<Linear_tet>& tets, double density)
{
  std::vector<double> mass(vertices, 0.0);
  for(std::size_t e = 0; e < cells.size(); ++e)
    for(Index v : cells[e])
      mass[v] += density * tets[e].volume / 4;
  return mass;
}

} // namespace simulation
} // namespace internal
} // namespace RevisedDelaunay

#endif // REVISED_DELAUNAY_INTERNAL_SIMULATION_LINEAR_ELASTICITY_H
