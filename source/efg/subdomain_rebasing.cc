// EFG::Subdomain<dim>: re-basing the shape functions on the current
// configuration under large deformation (the updated Lagrangian kernel).
// doc/theory.md §17.
#include <deal.II/base/symmetric_tensor.h>

#include <spall/efg/mls.h>
#include <spall/efg/neighbor_search.h>
#include <spall/efg/subdomain.h>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>

namespace Spall
{
  namespace EFG
  {
    template <int dim>
    std::vector<unsigned int>
    Subdomain<dim>::rows_holding(const std::vector<unsigned char> &marked) const
    {
      std::vector<unsigned int> rows;
      for (unsigned int i = 0; i < n_particles(); ++i)
        for (unsigned int k = gradient.start[i]; k < gradient.start[i + 1]; ++k)
          if (marked[gradient.node[k]])
            {
              rows.push_back(i);
              break;
            }
      return rows;
    }



    template <int dim>
    typename Subdomain<dim>::CurrentConfiguration
    Subdomain<dim>::current_configuration() const
    {
      const unsigned int   n = n_particles();
      CurrentConfiguration now;
      now.position.resize(n);
      now.radius.resize(n);
      now.metric.resize(n);
      tbb::parallel_for(
        tbb::blocked_range<unsigned int>(0, n, 512),
        [&](const tbb::blocked_range<unsigned int> &range) {
          for (unsigned int i = range.begin(); i < range.end(); ++i)
            {
              dealii::Tensor<1, dim> u = displacement_offset[i];
              for (unsigned int k = gradient.start[i];
                   k < gradient.start[i + 1];
                   ++k)
                u += value[k] * previous_displacement[gradient.node[k]];
              now.position[i] = cloud.position[i] + u;
              // The support: the image of the reference sphere under the
              // in-plane part of F (the hoop stretch of the axisymmetric
              // case does not move nodes apart in the plane), B = F F^T
              // with its principal stretches limited.
              dealii::SymmetricTensor<2, dim> B;
              for (unsigned int a = 0; a < dim; ++a)
                for (unsigned int b = a; b < dim; ++b)
                  for (unsigned int k = 0; k < dim; ++k)
                    B[a][b] += F[i][a][k] * F[i][b][k];
              const auto eigen   = dealii::eigenvectors(B);
              double     largest = 0;
              now.metric[i]      = dealii::Tensor<2, dim>();
              for (const auto &[lambda_square, e] : eigen)
                {
                  const double stretch =
                    std::min(std::max(std::sqrt(std::max(lambda_square, 0.0)),
                                      1 / max_support_stretch),
                             max_support_stretch);
                  largest = std::max(largest, stretch);
                  now.metric[i] +=
                    (1 / (stretch * stretch)) * dealii::outer_product(e, e);
                }
              // Kernel distance sqrt(d^T A d) / (r largest) with A =
              // largest^2 B^{-1} >= I: the support is the ellipsoid, and
              // the search radius r largest finds all of it.
              now.metric[i] *= largest * largest;
              now.radius[i] = support_radius[i] * largest;
            }
        });
      now.search =
        std::make_unique<NeighborSearch<dim>>(now.position, now.radius);
      return now;
    }



    template <int dim>
    dealii::Point<dim>
    Subdomain<dim>::current_image(const unsigned int          i,
                                  const dealii::Point<dim>   &X,
                                  const CurrentConfiguration &now) const
    {
      const dealii::Tensor<1, dim> dX = X - cloud.position[i];
      dealii::Point<dim>           x  = now.position[i];
      for (unsigned int a = 0; a < dim; ++a)
        for (unsigned int b = 0; b < dim; ++b)
          x[a] += F[i][a][b] * dX[b];
      return x;
    }



    template <int dim>
    void
    Subdomain<dim>::rebase_rows(const std::vector<unsigned int> &particles,
                                const Visibility                &visible)
    {
      if (particles.empty())
        return;
      const CurrentConfiguration   now    = current_configuration();
      const Configuration          config = now.view();
      const MLSShapeFunctions<dim> mls(
        Kernel{parameters.kernel, parameters.exponential_shape});

      // The new rows, each in its own pattern: with F the particle's
      // deformation, its cell's image x_i + F (X - X_i) is the cell in the
      // current configuration, and the SCNI gradient of the new shape
      // functions N^ on it, expressed in the reference configuration, is
      // F^T (1/(J V)) sum_q N^(x_q) J F^{-T} n_q w_q = (1/V) sum_q N^(x_q)
      // n_q w_q: the reference normals and weights at the images of the
      // face points. F, P and V stay those of the reference configuration.
      struct NewRow
      {
        std::vector<index_type>             node;
        std::vector<dealii::Tensor<1, dim>> gradient;
        std::vector<double>                 value;
      };
      std::vector<NewRow> rows(particles.size());
      tbb::parallel_for(
        tbb::blocked_range<std::size_t>(0, particles.size(), 8),
        [&](const tbb::blocked_range<std::size_t> &range) {
          std::vector<index_type>                                    nodes;
          std::vector<double>                                        values;
          std::vector<std::pair<index_type, dealii::Tensor<1, dim>>> g;
          std::vector<std::pair<index_type, double>>                 v;
          for (std::size_t r = range.begin(); r < range.end(); ++r)
            {
              const unsigned int i = particles[r];
              g.clear();
              v.clear();
              if (is_released(i))
                v.emplace_back(i, 1.0);
              else
                {
                  const double inv_measure = 1.0 / cloud.cell_measure[i];
                  for (unsigned int q = cloud.face_start[i];
                       q < cloud.face_start[i + 1];
                       ++q)
                    {
                      const auto &X = cloud.face_point[q];
                      visible_shape_values(current_image(i, X, now),
                                           X,
                                           config,
                                           i,
                                           visible,
                                           mls,
                                           nodes,
                                           values);
                      const dealii::Tensor<1, dim> nw =
                        cloud.face_weighted_normal[q] * inv_measure;
                      for (unsigned int k = 0; k < nodes.size(); ++k)
                        g.emplace_back(nodes[k], values[k] * nw);
                    }
                  visible_shape_values(now.position[i],
                                       cloud.position[i],
                                       config,
                                       i,
                                       visible,
                                       mls,
                                       nodes,
                                       values);
                  for (unsigned int k = 0; k < nodes.size(); ++k)
                    v.emplace_back(nodes[k], values[k]);
                }
              // Merge into one sorted pattern.
              NewRow &row = rows[r];
              row.node.clear();
              for (const auto &e : g)
                row.node.push_back(e.first);
              for (const auto &e : v)
                row.node.push_back(e.first);
              std::sort(row.node.begin(), row.node.end());
              row.node.erase(std::unique(row.node.begin(), row.node.end()),
                             row.node.end());
              row.gradient.assign(row.node.size(), dealii::Tensor<1, dim>());
              row.value.assign(row.node.size(), 0.0);
              auto slot = [&](const index_type J) {
                return std::lower_bound(row.node.begin(), row.node.end(), J) -
                       row.node.begin();
              };
              for (const auto &e : g)
                row.gradient[slot(e.first)] += e.second;
              for (const auto &e : v)
                row.value[slot(e.first)] += e.second;
            }
        });

      // Splice the new rows into the CSR arrays, and keep each particle's
      // physical displacement where it was.
      const unsigned int        n = n_particles();
      std::vector<unsigned int> new_row(n,
                                        dealii::numbers::invalid_unsigned_int);
      for (std::size_t r = 0; r < particles.size(); ++r)
        new_row[particles[r]] = r;
      CSRRows<dealii::Tensor<1, dim>> spliced;
      std::vector<double>             spliced_value;
      spliced.start.resize(n + 1);
      spliced.start[0] = 0;
      for (unsigned int i = 0; i < n; ++i)
        spliced.start[i + 1] =
          spliced.start[i] +
          (new_row[i] == dealii::numbers::invalid_unsigned_int
             ? gradient.start[i + 1] - gradient.start[i]
             : rows[new_row[i]].node.size());
      spliced.node.resize(spliced.start[n]);
      spliced.coefficient.resize(spliced.start[n]);
      spliced_value.resize(spliced.start[n]);
      tbb::parallel_for(
        tbb::blocked_range<unsigned int>(0, n, 1024),
        [&](const tbb::blocked_range<unsigned int> &range) {
          for (unsigned int i = range.begin(); i < range.end(); ++i)
            {
              const unsigned int to = spliced.start[i];
              if (new_row[i] == dealii::numbers::invalid_unsigned_int)
                {
                  const unsigned int s = gradient.start[i],
                                     e = gradient.start[i + 1];
                  std::copy(gradient.node.begin() + s,
                            gradient.node.begin() + e,
                            spliced.node.begin() + to);
                  std::copy(gradient.coefficient.begin() + s,
                            gradient.coefficient.begin() + e,
                            spliced.coefficient.begin() + to);
                  std::copy(value.begin() + s,
                            value.begin() + e,
                            spliced_value.begin() + to);
                  continue;
                }
              const NewRow &row = rows[new_row[i]];
              std::copy(row.node.begin(),
                        row.node.end(),
                        spliced.node.begin() + to);
              std::copy(row.gradient.begin(),
                        row.gradient.end(),
                        spliced.coefficient.begin() + to);
              std::copy(row.value.begin(),
                        row.value.end(),
                        spliced_value.begin() + to);
              dealii::Tensor<1, dim> u;
              for (unsigned int k = 0; k < row.node.size(); ++k)
                u += row.value[k] * previous_displacement[row.node[k]];
              displacement_offset[i] = now.position[i] - cloud.position[i] - u;
            }
        });
      gradient = std::move(spliced);
      value    = std::move(spliced_value);

      for (const unsigned int i : particles)
        if (!is_released(i))
          {
            base_inverse[i] = dealii::invert(F[i]);
            rebased[i]      = 1;
          }
      rebased_row_count += particles.size();
      ++rebasing_count;
      // The thread blocks' touched ranges follow the patterns.
      partition_into_blocks();
    }



    // The members defined here (the class itself is instantiated in
    // subdomain.cc, with the members defined there).
#define INSTANTIATE(dim)                                                       \
  template std::vector<unsigned int> Subdomain<dim>::rows_holding(             \
    const std::vector<unsigned char> &) const;                                 \
  template typename Subdomain<dim>::CurrentConfiguration                       \
                              Subdomain<dim>::current_configuration() const;   \
  template dealii::Point<dim> Subdomain<dim>::current_image(                   \
    const unsigned int,                                                        \
    const dealii::Point<dim> &,                                                \
    const CurrentConfiguration &) const;                                       \
  template void Subdomain<dim>::rebase_rows(const std::vector<unsigned int> &, \
                                            const Visibility &);
    SPALL_INSTANTIATE(INSTANTIATE)
#undef INSTANTIATE
  } // namespace EFG
} // namespace Spall
