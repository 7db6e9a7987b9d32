#include <spall/efg/mls.h>

#include <algorithm>
#include <cmath>
#include <sstream>

namespace Spall
{
  namespace EFG
  {
    SingularMomentMatrix::SingularMomentMatrix(
      const std::string &message,
      const unsigned int n_nonzero_weights,
      const double       reciprocal_condition_number)
      : std::runtime_error(message)
      , n_nonzero(n_nonzero_weights)
      , rcond(reciprocal_condition_number)
    {}



    unsigned int
    SingularMomentMatrix::n_nonzero_weights() const
    {
      return n_nonzero;
    }



    double
    SingularMomentMatrix::reciprocal_condition_number() const
    {
      return rcond;
    }



    namespace
    {
      /**
       * Cholesky factor L (lower triangle of @p l) of the symmetric matrix
       * @p a, of which only the upper triangle a[i][j], j >= i, is read.
       * Returns false, leaving @p l incomplete, if a pivot is not positive,
       * i.e. if @p a is not (numerically) positive definite.
       */
      template <unsigned int m>
      bool
      cholesky(const double (&a)[m][m], double (&l)[m][m])
      {
        for (unsigned int j = 0; j < m; ++j)
          {
            double pivot = a[j][j];
            for (unsigned int k = 0; k < j; ++k)
              pivot -= l[j][k] * l[j][k];
            // Written so that a NaN pivot also fails.
            if (!(pivot > 0))
              return false;
            l[j][j]                   = std::sqrt(pivot);
            const double inv_diagonal = 1. / l[j][j];
            for (unsigned int i = j + 1; i < m; ++i)
              {
                double sum = a[j][i];
                for (unsigned int k = 0; k < j; ++k)
                  sum -= l[i][k] * l[j][k];
                l[i][j] = sum * inv_diagonal;
              }
          }
        return true;
      }



      /** Solve L L^T x = b with the factor from cholesky(). */
      template <unsigned int m>
      void
      cholesky_solve(const double (&l)[m][m],
                     const double (&b)[m],
                     double (&x)[m])
      {
        double y[m];
        for (unsigned int i = 0; i < m; ++i)
          {
            double sum = b[i];
            for (unsigned int k = 0; k < i; ++k)
              sum -= l[i][k] * y[k];
            y[i] = sum / l[i][i];
          }
        for (unsigned int i = m; i-- > 0;)
          {
            double sum = y[i];
            for (unsigned int k = i + 1; k < m; ++k)
              sum -= l[k][i] * x[k];
            x[i] = sum / l[i][i];
          }
      }



      /** 1-norm (largest column sum of absolute values) of @p a. */
      template <unsigned int m>
      double
      norm_1(const double (&a)[m][m])
      {
        double result = 0;
        for (unsigned int j = 0; j < m; ++j)
          {
            double column_sum = 0;
            for (unsigned int i = 0; i < m; ++i)
              column_sum += std::abs(a[i][j]);
            result = std::max(result, column_sum);
          }
        return result;
      }



      /** Kept out of line: the message is only built on failure. */
      template <int dim>
      [[noreturn]] void
      throw_singular(const dealii::Point<dim> &x,
                     const unsigned int        n_nonzero,
                     const std::size_t         n_neighbors,
                     const double              rcond)
      {
        std::ostringstream message;
        message << "MLS shape functions: the moment matrix at x = (" << x
                << ") is ";
        if (rcond > 0)
          message << "ill-conditioned (reciprocal condition number " << rcond
                  << " < "
                  << MLSShapeFunctions<dim>::min_reciprocal_condition_number
                  << ")";
        else
          message << "not positive definite";
        message << ": " << n_nonzero << " of the " << n_neighbors
                << " neighbours given have a non-zero weight there, but a "
                << "linear basis in " << dim << "D needs at least " << dim + 1
                << " of them, not all on one " << (dim == 2 ? "line" : "plane")
                << ". The dilation (support radius / particle spacing) is "
                << "probably too small for the linear basis.";
        throw SingularMomentMatrix(message.str(), n_nonzero, rcond);
      }
    } // namespace



    template <int dim>
    MLSShapeFunctions<dim>::MLSShapeFunctions(const Kernel &kernel)
      : kernel(kernel)
    {
      if (kernel.type == KernelType::exponential &&
          !(kernel.exponential_shape > 0 &&
            std::isfinite(kernel.exponential_shape)))
        throw std::invalid_argument(
          "The shape parameter of the exponential MLS kernel must be a "
          "positive number.");
    }



    template <int dim>
    const Kernel &
    MLSShapeFunctions<dim>::get_kernel() const
    {
      return kernel;
    }



    template <int dim>
    double
    MLSShapeFunctions<dim>::compute(
      const dealii::Point<dim>                  &x,
      const std::vector<index_type>             &neighbors,
      const std::vector<dealii::Point<dim>>     &positions,
      const std::vector<double>                 &radii,
      std::vector<double>                       &values,
      std::vector<dealii::Tensor<1, dim>>       *gradients,
      const std::vector<dealii::Tensor<2, dim>> *metric) const
    {
      constexpr unsigned int m = dim + 1;
      const std::size_t      n = neighbors.size();
      values.resize(n);
      if (gradients != nullptr)
        gradients->resize(n);
      AssertThrow(gradients == nullptr || metric == nullptr,
                  dealii::ExcNotImplemented(
                    "MLS gradients with an ellipsoidal support"));

      // The basis is [1, T (X_J - x)]: T = I, or with a metric T = L^T for
      // L L^T the mean metric of the candidates, so that the moment matrix
      // of a deformed neighbourhood is as well conditioned as that of the
      // undeformed one (the shape functions do not depend on T, the
      // condition number does).
      dealii::Tensor<2, dim> T;
      for (unsigned int i = 0; i < dim; ++i)
        T[i][i] = 1;
      if (metric != nullptr && n > 0)
        {
          dealii::Tensor<2, dim> mean;
          for (std::size_t k = 0; k < n; ++k)
            mean += (*metric)[neighbors[k]];
          mean /= double(n);
          // Cholesky: mean = L L^T, T = L^T.
          dealii::Tensor<2, dim> L;
          bool                   positive = true;
          for (unsigned int j = 0; j < dim && positive; ++j)
            {
              double diagonal = mean[j][j];
              for (unsigned int k = 0; k < j; ++k)
                diagonal -= L[j][k] * L[j][k];
              positive = diagonal > 0;
              if (!positive)
                break;
              L[j][j] = std::sqrt(diagonal);
              for (unsigned int i = j + 1; i < dim; ++i)
                {
                  double v = mean[i][j];
                  for (unsigned int k = 0; k < j; ++k)
                    v -= L[i][k] * L[j][k];
                  L[i][j] = v / L[j][j];
                }
            }
          if (positive)
            T = dealii::transpose(L);
        }

      // Pass 1: weights w_J and their gradients (kept in the output arrays
      // until pass 2), the moment matrix A and its derivatives dA/dx_c in
      // the basis p_J = [1, X_J - x], shifted but not yet scaled. Only the
      // upper triangles are accumulated.
      double       a[m][m]       = {};
      double       da[dim][m][m] = {};
      unsigned int n_nonzero     = 0;
      double       scale         = 0;
      for (std::size_t k = 0; k < n; ++k)
        {
          const index_type             J = neighbors[k];
          const dealii::Tensor<1, dim> d = positions[J] - x;
          const double                 r = radii[J];
          // The kernel's distance, and A d (its gradient times it).
          const dealii::Tensor<1, dim> Ad = metric ? (*metric)[J] * d : d;
          const double                 distance =
            metric ? std::sqrt(std::max(d * Ad, 0.0)) : d.norm();
          if (!(distance < r))
            {
              values[k] = 0;
              if (gradients != nullptr)
                (*gradients)[k] = dealii::Tensor<1, dim>();
              continue;
            }

          double w, dw_dq;
          kernel.evaluate(distance / r, w, dw_dq);
          values[k] = w;
          if (w > 0)
            {
              ++n_nonzero;
              scale = std::max(scale, r);
            }

          const dealii::Tensor<1, dim> Td = metric ? T * d : d;
          double                       p[m];
          p[0] = 1;
          for (unsigned int i = 0; i < dim; ++i)
            p[i + 1] = Td[i];
          for (unsigned int i = 0; i < m; ++i)
            for (unsigned int j = i; j < m; ++j)
              a[i][j] += w * p[i] * p[j];

          if (gradients != nullptr)
            {
              // grad_x |x - X_J| = -d / |d|; both kernels have dw/dq = 0 at
              // q = 0, where the direction is undefined.
              dealii::Tensor<1, dim> grad_w;
              if (distance > 0)
                grad_w = (-dw_dq / (r * distance)) * Ad;
              (*gradients)[k] = grad_w;
              for (unsigned int c = 0; c < dim; ++c)
                for (unsigned int i = 0; i < m; ++i)
                  for (unsigned int j = i; j < m; ++j)
                    da[c][i][j] += grad_w[c] * p[i] * p[j];
            }
        }

      if (n_nonzero == 0)
        throw_singular(x, n_nonzero, n, 0.);

      // Scale the basis to p_J = [1, (X_J - x)/s]: A -> D A D with
      // D = diag(1, 1/s, ..., 1/s).
      double sigma[m];
      sigma[0] = 1;
      for (unsigned int i = 1; i < m; ++i)
        sigma[i] = 1. / scale;
      for (unsigned int i = 0; i < m; ++i)
        for (unsigned int j = i; j < m; ++j)
          {
            a[i][j] *= sigma[i] * sigma[j];
            a[j][i] = a[i][j];
          }

      double l[m][m];
      if (!cholesky(a, l))
        throw_singular(x, n_nonzero, n, 0.);

      // The inverse, column by column, for the exact 1-norm condition
      // number; its first column is gamma = A^{-1} e_0.
      double inverse[m][m];
      for (unsigned int c = 0; c < m; ++c)
        {
          double e[m] = {};
          e[c]        = 1;
          double column[m];
          cholesky_solve(l, e, column);
          for (unsigned int i = 0; i < m; ++i)
            inverse[i][c] = column[i];
        }
      const double rcond = 1. / (norm_1(a) * norm_1(inverse));
      if (!(rcond >= min_reciprocal_condition_number))
        throw_singular(x, n_nonzero, n, rcond);

      // g = D gamma, so that N_J = w_J g . [1, X_J - x] in the unscaled
      // basis.
      double gamma[m], g[m];
      for (unsigned int i = 0; i < m; ++i)
        {
          gamma[i] = inverse[i][0];
          g[i]     = sigma[i] * gamma[i];
        }

      // dgamma/dx_c = A^{-1} (e_{c+1}/s - dA/dx_c gamma), all scaled, and
      // dg_c = D dgamma/dx_c.
      double dg[dim][m];
      if (gradients != nullptr)
        for (unsigned int c = 0; c < dim; ++c)
          {
            double rhs[m];
            for (unsigned int i = 0; i < m; ++i)
              {
                double sum = 0;
                for (unsigned int j = 0; j < m; ++j)
                  sum +=
                    (i <= j ? da[c][i][j] : da[c][j][i]) * sigma[j] * gamma[j];
                rhs[i] = -sigma[i] * sum;
              }
            rhs[c + 1] += sigma[c + 1];
            double dgamma[m];
            cholesky_solve(l, rhs, dgamma);
            for (unsigned int i = 0; i < m; ++i)
              dg[c][i] = sigma[i] * dgamma[i];
          }

      // Pass 2: N_J = w_J g.p_J and
      // dN_J/dx_c = w_J dg_c.p_J + dw_J/dx_c g.p_J.
      // Nodes outside their support have w_J = 0 and grad w_J = 0 and come
      // out as exact zeros.
      for (std::size_t k = 0; k < n; ++k)
        {
          const dealii::Tensor<1, dim> d   = positions[neighbors[k]] - x;
          const dealii::Tensor<1, dim> Td  = metric ? T * d : d;
          const double                 w   = values[k];
          double                       g_p = g[0];
          for (unsigned int i = 0; i < dim; ++i)
            g_p += g[i + 1] * Td[i];
          values[k] = w * g_p;
          if (gradients != nullptr)
            {
              dealii::Tensor<1, dim> &gradient = (*gradients)[k];
              for (unsigned int c = 0; c < dim; ++c)
                {
                  double dg_p = dg[c][0];
                  for (unsigned int i = 0; i < dim; ++i)
                    dg_p += dg[c][i + 1] * d[i];
                  gradient[c] = w * dg_p + gradient[c] * g_p;
                }
            }
        }

      return rcond;
    }



#define INSTANTIATE(dim) template class MLSShapeFunctions<dim>;
    SPALL_INSTANTIATE(INSTANTIATE)
#undef INSTANTIATE
  } // namespace EFG
} // namespace Spall
