#include <spall/constraints/velocity_constraints.h>

#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace Spall
{
  namespace Constraints
  {
    template <int dim>
    struct VelocityConstraints<dim>::Factorization
    {
      /** Rows of this component, in the order of the system. */
      std::vector<unsigned int>                          rows;
      Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt;
    };



    template <int dim>
    VelocityConstraints<dim>::VelocityConstraints() = default;
    template <int dim>
    VelocityConstraints<dim>::~VelocityConstraints() = default;
    template <int dim>
    VelocityConstraints<dim>::VelocityConstraints(
      VelocityConstraints &&) noexcept = default;
    template <int dim>
    VelocityConstraints<dim> &VelocityConstraints<dim>::operator=(
      VelocityConstraints &&) noexcept = default;



    template <int dim>
    void
    VelocityConstraints<dim>::add(const unsigned int             component,
                                  const std::vector<index_type> &node,
                                  const std::vector<double>     &coefficient,
                                  const dealii::Point<dim>      &location,
                                  dealii::Function<dim>         *target)
    {
      rows.push_back(Row{component, node, coefficient, location, target});
    }



    template <int dim>
    void
    VelocityConstraints<dim>::replace_entries(
      const unsigned int             r,
      const index_type               first,
      const index_type               end,
      const std::vector<index_type> &nodes,
      const std::vector<double>     &coefficients)
    {
      AssertIndexRange(r, rows.size());
      AssertDimension(nodes.size(), coefficients.size());
      Row                    &row = rows[r];
      std::vector<index_type> n;
      std::vector<double>     c;
      for (std::size_t k = 0; k < row.node.size(); ++k)
        if (row.node[k] < first || row.node[k] >= end)
          {
            n.push_back(row.node[k]);
            c.push_back(row.coefficient[k]);
          }
      n.insert(n.end(), nodes.begin(), nodes.end());
      c.insert(c.end(), coefficients.begin(), coefficients.end());
      row.node        = std::move(n);
      row.coefficient = std::move(c);
    }



    template <int dim>
    void
    VelocityConstraints<dim>::refactorize()
    {
      std::vector<double> mass(inverse_mass.size());
      for (std::size_t i = 0; i < mass.size(); ++i)
        mass[i] = 1.0 / inverse_mass[i];
      initialize(mass);
    }



    template <int dim>
    void
    VelocityConstraints<dim>::initialize(const std::vector<double> &mass)
    {
      inverse_mass.resize(mass.size());
      for (std::size_t i = 0; i < mass.size(); ++i)
        inverse_mass[i] = 1.0 / mass[i];

      constrained_nodes.clear();
      for (const Row &row : rows)
        constrained_nodes.insert(constrained_nodes.end(),
                                 row.node.begin(),
                                 row.node.end());
      std::sort(constrained_nodes.begin(), constrained_nodes.end());
      constrained_nodes.erase(std::unique(constrained_nodes.begin(),
                                          constrained_nodes.end()),
                              constrained_nodes.end());

      factorization.clear();
      for (unsigned int c = 0; c < dim; ++c)
        {
          auto f = std::make_unique<Factorization>();
          for (unsigned int r = 0; r < rows.size(); ++r)
            if (rows[r].component == c)
              f->rows.push_back(r);
          const unsigned int m = f->rows.size();
          if (m == 0)
            {
              factorization.push_back(nullptr);
              continue;
            }
          // C M^-1/2 as a sparse matrix, then A = (C M^-1/2)(C M^-1/2)^T.
          std::vector<Eigen::Triplet<double>> triplets;
          for (unsigned int i = 0; i < m; ++i)
            {
              const Row &row = rows[f->rows[i]];
              for (std::size_t k = 0; k < row.node.size(); ++k)
                triplets.emplace_back(i,
                                      row.node[k],
                                      row.coefficient[k] *
                                        std::sqrt(inverse_mass[row.node[k]]));
            }
          Eigen::SparseMatrix<double> C(m, mass.size());
          C.setFromTriplets(triplets.begin(), triplets.end());
          // Constraints at the face centres of neighbouring boundary cells
          // can be (nearly) dependent, e.g. along the edges of a box fixed
          // on all faces. A tiny diagonal shift keeps the system positive
          // definite; it changes the correction only in those dependent
          // directions, where consistent targets are met anyway, and
          // elsewhere by a relative 1e-10.
          Eigen::SparseMatrix<double> A             = C * C.transpose();
          double                      mean_diagonal = 0;
          for (unsigned int i = 0; i < m; ++i)
            mean_diagonal += A.coeff(i, i) / m;
          for (unsigned int i = 0; i < m; ++i)
            A.coeffRef(i, i) += 1e-10 * mean_diagonal;
          f->ldlt.compute(A);
          if (f->ldlt.info() != Eigen::Success ||
              f->ldlt.vectorD().minCoeff() <= 0)
            {
              std::ostringstream message;
              message << "the " << m << " velocity constraints on component "
                      << c
                      << " could not be factorised (the system is not "
                         "positive definite)";
              throw std::runtime_error(message.str());
            }
          factorization.push_back(std::move(f));
        }
    }



    template <int dim>
    void
    VelocityConstraints<dim>::apply(
      std::vector<dealii::Tensor<1, dim>> &velocity,
      const double                         t,
      std::vector<dealii::Tensor<1, dim>> &correction,
      std::vector<index_type>             &touched) const
    {
      touched = constrained_nodes;
      for (unsigned int c = 0; c < dim; ++c)
        {
          const Factorization *f = factorization[c].get();
          if (f == nullptr)
            continue;
          const unsigned int m = f->rows.size();
          for (const unsigned int r : f->rows)
            if (rows[r].target != nullptr)
              rows[r].target->set_time(t);
          Eigen::VectorXd residual(m);
          for (unsigned int i = 0; i < m; ++i)
            {
              const Row &row = rows[f->rows[i]];
              double     s   = 0;
              for (std::size_t k = 0; k < row.node.size(); ++k)
                s += row.coefficient[k] * velocity[row.node[k]][c];
              if (row.target != nullptr)
                s -= row.target->value(row.location, c);
              residual[i] = s;
            }
          const Eigen::VectorXd lambda = f->ldlt.solve(residual);
          // v -= M^-1 C^T lambda; the impulse on node J is -C^T lambda.
          for (unsigned int i = 0; i < m; ++i)
            {
              const Row &row = rows[f->rows[i]];
              for (std::size_t k = 0; k < row.node.size(); ++k)
                {
                  const index_type J = row.node[k];
                  const double     dv =
                    -inverse_mass[J] * row.coefficient[k] * lambda[i];
                  velocity[J][c] += dv;
                  correction[J][c] += dv;
                }
            }
        }
    }



    template <int dim>
    double
    VelocityConstraints<dim>::target_value(const unsigned int r,
                                           const double       t) const
    {
      const Row &row = rows[r];
      if (row.target == nullptr)
        return 0;
      row.target->set_time(t);
      return row.target->value(row.location, row.component);
    }



#define INSTANTIATE(dim) template class VelocityConstraints<dim>;
    SPALL_INSTANTIATE(INSTANTIATE)
#undef INSTANTIATE
  } // namespace Constraints
} // namespace Spall
