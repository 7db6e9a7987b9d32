#ifndef spall_efg_mls_h
#define spall_efg_mls_h

#include <deal.II/base/point.h>
#include <deal.II/base/tensor.h>

#include <spall/base/config.h>
#include <spall/efg/kernel.h>

#include <stdexcept>
#include <string>
#include <vector>

namespace Spall
{
  namespace EFG
  {
    /**
     * Thrown by MLSShapeFunctions::compute() when the moment matrix at a
     * point is not positive definite or is too ill-conditioned to invert:
     * too few nodes cover the point, or the covering nodes lie on one line
     * (2D) or plane (3D). The usual cause is a dilation (support radius /
     * particle spacing) too small for the linear basis.
     */
    class SingularMomentMatrix : public std::runtime_error
    {
    public:
      /**
       * @p message is what what() returns; the other arguments are kept for
       * callers that want to react to the failure programmatically.
       */
      SingularMomentMatrix(const std::string &message,
                           const unsigned int n_nonzero_weights,
                           const double       reciprocal_condition_number);

      /** Number of neighbours that had a non-zero weight at the point. */
      unsigned int n_nonzero_weights() const;

      /**
       * Reciprocal 1-norm condition number of the scaled moment matrix, or 0
       * if the matrix was found not to be positive definite before it could
       * be computed.
       */
      double reciprocal_condition_number() const;

    private:
      unsigned int n_nonzero;
      double       rcond;
    };



    /**
     * Moving least squares (MLS) shape functions with a linear basis, as in
     * the seed paper's eq. (2)-(4) and doc/design.md §3:
     * N_J(x) = p^T(x) A^{-1}(x) w_J(x) p(X_J), A(x) = sum_J w_J p(X_J)
     * p^T(X_J), with p(y) = [1, (y - x)/s] (dim + 1 entries). The basis is
     * shifted to the evaluation point x, so that p(x) = e_0, and scaled by
     * the largest support radius s of the nodes that cover x, so that the
     * entries of the moment matrix are all of the same order and its
     * condition number measures the geometry of the neighbourhood rather
     * than the units. The shape functions do not depend on the shift or the
     * scale. Gradients are analytic:
     * dN_J/dx_k = w_J p_J^T dgamma/dx_k + dw_J/dx_k p_J^T gamma, with
     * A gamma = e_0 and A dgamma/dx_k = e_{k+1}/s - dA/dx_k gamma.
     *
     * Properties (up to round-off): partition of unity sum_J N_J = 1, and
     * linear reproduction sum_J N_J X_J = x, with the corresponding
     * identities sum_J grad N_J = 0 and sum_J X_J (x) grad N_J = I. N_J is
     * not interpolating: N_J(X_I) != delta_IJ in general.
     *
     * The class holds only the kernel; compute() is const and uses no
     * mutable state, so one object may be shared by several threads.
     */
    template <int dim>
    class MLSShapeFunctions
    {
    public:
      /**
       * Smallest reciprocal condition number of the scaled moment matrix
       * that compute() accepts. A well-posed neighbourhood (dilation 1.5 or
       * more on a lattice) gives values of order 1e-2 to 1e-1.
       */
      static constexpr double min_reciprocal_condition_number = 1e-12;

      /**
       * Shape functions with the weight function @p kernel. Throws
       * std::invalid_argument if the exponential kernel has a non-positive
       * or non-finite shape parameter.
       */
      explicit MLSShapeFunctions(const Kernel &kernel);

      /** The kernel given to the constructor. */
      const Kernel &get_kernel() const;

      /**
       * Shape function values N_J(x) and, if @p gradients is not nullptr,
       * gradients dN_J/dx (units: 1/m) at the point @p x (units: m) for the
       * nodes J = neighbors[k], which are indices into @p positions (units:
       * m) and @p radii (support radius r_J > 0 of node J, units: m). Node J
       * has the weight w(|x - X_J| / r_J). Entry k of @p values and
       * @p gradients belongs to neighbors[k]; with @p metric (one symmetric
       * positive definite tensor A_J per node), the weight is
       * w(sqrt(d^T A_J d) / r_J), d = x - X_J: the support is the
       * ellipsoid d^T A_J d < r_J^2 (the image of a sphere of radius rho
       * under a deformation F_J for A_J = (r_J / rho)^2 (F_J F_J^T)^{-1}),
       * inside the sphere of radius r_J when A_J >= I, as a neighbour
       * search by r_J then needs. Nodes that do not cover x may
       * be listed and get N_J = 0, grad N_J = 0. @p values and @p gradients
       * are resized to neighbors.size(); nothing is allocated when their
       * capacity suffices, as this is called millions of times at set-up.
       *
       * Returns the reciprocal condition number 1 / (||A||_1 ||A^{-1}||_1)
       * of the scaled moment matrix A, computed exactly in the 1-norm (the
       * matrix is small enough to invert), in (0, 1].
       *
       * Throws SingularMomentMatrix when A is not positive definite or its
       * reciprocal condition number is below
       * min_reciprocal_condition_number; the message says how many
       * neighbours had a non-zero weight. The contents of @p values and
       * @p gradients are then unspecified.
       */
      double compute(
        const dealii::Point<dim>                  &x,
        const std::vector<index_type>             &neighbors,
        const std::vector<dealii::Point<dim>>     &positions,
        const std::vector<double>                 &radii,
        std::vector<double>                       &values,
        std::vector<dealii::Tensor<1, dim>>       *gradients,
        const std::vector<dealii::Tensor<2, dim>> *metric = nullptr) const;

    private:
      /** The weight function. */
      Kernel kernel;
    };
  } // namespace EFG
} // namespace Spall

#endif
