#ifndef spall_efg_kernel_h
#define spall_efg_kernel_h

#include <string>

namespace Spall
{
  namespace EFG
  {
    /**
     * The weight functions (kernels) of the moving least squares
     * approximation. The seed paper uses the exponential one; the cubic
     * spline is the common C2 alternative.
     */
    enum class KernelType
    {
      exponential,
      cubic_spline
    };

    /**
     * The kernel type called @p name: "exponential" or "cubic spline"
     * (the names of kernel_type_names()). Any other name throws
     * std::invalid_argument with a message that lists the allowed names.
     */
    KernelType kernel_type_from_name(const std::string &name);

    /**
     * The allowed kernel names separated by '|', "exponential|cubic spline",
     * ready for a dealii::Patterns::Selection.
     */
    std::string kernel_type_names();

    /**
     * A radial kernel w(q) of the normalised distance q = |x - X_J| / r_J,
     * with compact support q < 1.
     *
     * Invariants: w is largest at q = 0, decreases monotonically, is > 0 for
     * q < 1 (up to underflow of the exponential kernel right at the edge)
     * and is exactly 0, with dw/dq = 0, for q >= 1. The exponential kernel
     * is only C0 at q = 1 (its slope jumps there to 0); the cubic spline is
     * C2 everywhere. MLS shape functions do not depend on the overall scale
     * of w, so neither kernel is normalised to unit integral.
     */
    struct Kernel
    {
      /** Which kernel to evaluate. */
      KernelType type = KernelType::exponential;

      /**
       * Shape parameter alpha of the exponential kernel,
       * w(q) = (exp(-(q/alpha)^2) - exp(-1/alpha^2)) / (1 - exp(-1/alpha^2))
       * for q < 1 and 0 beyond, so that w(0) = 1. Smaller alpha gives a more
       * peaked kernel. Must be > 0; ignored by the cubic spline.
       * Dimensionless.
       */
      double exponential_shape = 0.4;

      /**
       * The value @p w = w(q) and the slope @p dw_dq = dw/dq at the
       * normalised distance @p q >= 0 (dimensionless); both are 0 for
       * q >= 1. Cubic spline: the standard C2 one,
       * w = 2/3 - 4q^2 + 4q^3 for q <= 1/2 and
       * w = 4/3 - 4q + 4q^2 - 4/3 q^3 for 1/2 < q <= 1, so w(0) = 2/3.
       */
      void evaluate(const double q, double &w, double &dw_dq) const;
    };
  } // namespace EFG
} // namespace Spall

#endif
