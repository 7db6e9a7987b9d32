#ifndef spall_study_ballistic_fit_h
#define spall_study_ballistic_fit_h

#include <optional>
#include <string>
#include <vector>

namespace Spall
{
  namespace Study
  {
    /** One shot: what a run (or an experiment) gave. */
    struct BallisticPoint
    {
      /** Units: m/s. */
      double striking_velocity = 0;
      /**
       * Along the initial direction of flight; negative for a rebound.
       * Units: m/s.
       */
      double residual_velocity = 0;
      /** Whether the projectile went through the target. */
      bool perforated = false;
    };

    /**
     * The Recht–Ipson residual velocity
     * Vr = a (Vs^p - Vbl^p)^(1/p) for Vs > Vbl, 0 otherwise
     * (velocities in m/s; a and p dimensionless, a >= 0, p > 0).
     */
    double recht_ipson_residual_velocity(const double a,
                                         const double p,
                                         const double ballistic_limit,
                                         const double striking_velocity);

    /** A least-squares Recht–Ipson fit of a set of shots. */
    struct RechtIpsonFit
    {
      /** Dimensionless (for a rigid plug model, m / (m + m_plug)). */
      double a = 0;
      /** Dimensionless, in [min_exponent, max_exponent]. */
      double p = 2;
      /** Vbl. Units: m/s. */
      double ballistic_limit = 0;
      /**
       * Whether p was held at 2 (Recht and Ipson's value) because fewer
       * than three shots perforated: two perforating shots determine a
       * and Vbl, not p as well.
       */
      bool p_fixed = false;
      /**
       * sqrt(sum of squared residuals / number of shots), the residuals of
       * the fitted values (see fit_recht_ipson()). Units: m/s.
       */
      double       rms_residual  = 0;
      unsigned int n_points      = 0;
      unsigned int n_perforating = 0;

      /** The bounds of the search for p. */
      static constexpr double min_exponent = 1;
      static constexpr double max_exponent = 10;
    };

    /**
     * The least-squares Recht–Ipson fit of @p points: a, p and Vbl that
     * minimise sum_i (Vr_i - a (Vs_i^p - Vbl^p)^(1/p))^2, where a shot that
     * did not perforate counts as Vr_i = 0 whatever its residual velocity
     * (the projectile stopped or rebounded; its velocity at the end of a run
     * is not a residual velocity), and a perforating shot as
     * max(Vr_i, 0). For given (Vbl, p) the best a is in closed form; Vbl in
     * [0, the largest perforating Vs] and p in [min_exponent,
     * max_exponent] are found by a grid search refined by repeated zooming
     * (a function of two variables that has kinks where Vbl passes a shot,
     * so no derivatives are used). With fewer than three perforating shots
     * p is held at 2. Returns nothing with fewer than two perforating shots.
     * Points must have finite, positive striking velocities.
     */
    std::optional<RechtIpsonFit>
    fit_recht_ipson(const std::vector<BallisticPoint> &points);

    /** What the shots say about the ballistic limit without a model. */
    struct BallisticBracket
    {
      /** The highest Vs that did not perforate; none if all did. */
      std::optional<double> highest_non_perforating;
      /** The lowest Vs that perforated; none if none did. */
      std::optional<double> lowest_perforating;

      /**
       * Whether a shot failed to perforate above one that perforated (a
       * zone of mixed results): the limit lies in the zone between them.
       */
      bool
      mixed_results() const
      {
        return highest_non_perforating && lowest_perforating &&
               *highest_non_perforating > *lowest_perforating;
      }
    };

    /** The bracket of @p points. */
    BallisticBracket
    ballistic_bracket(const std::vector<BallisticPoint> &points);

    /** The ballistic limit a sweep reports, and how it was found. */
    struct BallisticLimit
    {
      /** Units: m/s; none if the shots do not determine it. */
      std::optional<double> value;
      /** Units: m/s; none if not known. */
      std::optional<double> uncertainty;
      /** "recht-ipson fit", "bracket midpoint" or "none". */
      std::string method;
      /** One sentence on how value and uncertainty were found. */
      std::string note;
    };

    /**
     * The ballistic limit from @p fit if there is one, else from
     * @p bracket. The runs are deterministic, so the limit is known to lie
     * in the bracket [min, max] of its two ends (the zone of mixed results
     * if there is one); the uncertainty is the half-width of the smallest
     * interval centred on the value that holds that bracket: for a fit,
     * max(|Vbl - lower|, |upper - Vbl|), for the bracket alone its half
     * width around its midpoint. Without a non-perforating or a perforating
     * shot the bracket is open and the uncertainty (and, without a fit, the
     * value) is not known.
     */
    BallisticLimit ballistic_limit(const BallisticBracket             &bracket,
                                   const std::optional<RechtIpsonFit> &fit);
  } // namespace Study
} // namespace Spall

#endif
