#ifndef spall_study_convergence_h
#define spall_study_convergence_h

#include <optional>
#include <vector>

namespace Spall
{
  namespace Study
  {
    /**
     * The Richardson extrapolation of a quantity q(h) = q0 + C h^p from
     * three resolutions.
     */
    struct Richardson
    {
      /** The extrapolated value q0, in the quantity's units. */
      double value = 0;
      /** The observed order p. */
      double order = 0;
      /** |q(h1) - q0|: the error estimate of the finest run. */
      double finest_error = 0;
    };

    /**
     * The Richardson extrapolation through (@p h[i], @p q[i]), i = 0, 1, 2,
     * h0 < h1 < h2 (any ratios): p solves (q2 - q1)/(q1 - q0) = (h2^p -
     * h1^p)/(h1^p - h0^p), found by bisection in [0.05, 20]; none if the
     * differences change sign (oscillating, not asymptotic) or vanish, or
     * p lies outside that interval.
     */
    std::optional<Richardson> richardson(const std::vector<double> &h,
                                         const std::vector<double> &q);

    /**
     * The least-squares slope of ln|e| against ln h over the points with
     * e != 0: the observed order of convergence; none with fewer than two.
     */
    std::optional<double> fitted_order(const std::vector<double> &h,
                                       const std::vector<double> &error);

    /**
     * Which of the points (@p cost[i], @p error[i]) (both >= 0) lie on the
     * Pareto front: no other point is at least as cheap and as accurate
     * and better in one of the two.
     */
    std::vector<bool> pareto_front(const std::vector<double> &cost,
                                   const std::vector<double> &error);
  } // namespace Study
} // namespace Spall

#endif
