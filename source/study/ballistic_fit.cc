#include <deal.II/base/exceptions.h>

#include <spall/study/ballistic_fit.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

namespace Spall
{
  namespace Study
  {
    double
    recht_ipson_residual_velocity(const double a,
                                  const double p,
                                  const double ballistic_limit,
                                  const double striking_velocity)
    {
      if (!(striking_velocity > ballistic_limit))
        return 0;
      // Scaled by Vs, so that Vs^p cannot overflow for large p.
      const double ratio = std::max(ballistic_limit, 0.0) / striking_velocity;
      return a * striking_velocity * std::pow(1 - std::pow(ratio, p), 1 / p);
    }



    namespace
    {
      /** The shots as the fit sees them: Vs and the fitted Vr >= 0. */
      struct Data
      {
        std::vector<double> vs, vr;
      };



      /**
       * The least sum of squared residuals over a at (Vbl, p), and that a:
       * a = sum g y / sum g^2 with g_i = (Vs_i^p - Vbl^p)^(1/p)^+.
       */
      std::pair<double, double>
      best_a(const Data &data, const double vbl, const double p)
      {
        double gg = 0, gy = 0, yy = 0;
        for (std::size_t i = 0; i < data.vs.size(); ++i)
          {
            const double g =
              recht_ipson_residual_velocity(1, p, vbl, data.vs[i]);
            gg += g * g;
            gy += g * data.vr[i];
            yy += data.vr[i] * data.vr[i];
          }
        if (!(gg > 0))
          return {yy, 0.0};
        const double a = std::max(gy / gg, 0.0);
        // sum (y - a g)^2, summed directly: yy - gy^2/gg loses the digits
        // of a fit that is nearly exact.
        double sse = 0;
        for (std::size_t i = 0; i < data.vs.size(); ++i)
          {
            const double r =
              data.vr[i] -
              a * recht_ipson_residual_velocity(1, p, vbl, data.vs[i]);
            sse += r * r;
          }
        return {sse, a};
      }
    } // namespace



    std::optional<RechtIpsonFit>
    fit_recht_ipson(const std::vector<BallisticPoint> &points)
    {
      Data         data;
      unsigned int n_perforating = 0;
      double       vmax          = 0;
      for (const BallisticPoint &point : points)
        {
          Assert(std::isfinite(point.striking_velocity) &&
                   point.striking_velocity > 0,
                 dealii::ExcMessage("striking velocities must be > 0"));
          data.vs.push_back(point.striking_velocity);
          data.vr.push_back(
            point.perforated ? std::max(point.residual_velocity, 0.0) : 0.0);
          if (point.perforated)
            {
              ++n_perforating;
              vmax = std::max(vmax, point.striking_velocity);
            }
        }
      if (n_perforating < 2)
        return std::nullopt;

      const bool   p_fixed = n_perforating < 3;
      const double q_lo    = std::log(RechtIpsonFit::min_exponent);
      const double q_hi    = std::log(RechtIpsonFit::max_exponent);

      // The box [x_lo, x_hi] x [q_lo, q_hi] of Vbl and ln p, searched on an
      // n x m grid; then a box around the best point, half as wide if that
      // point is inside the box, as wide if it is on an edge that is not a
      // bound of the search (the minimum may lie beyond: Vbl and p trade off
      // along a narrow valley, which the box follows so), until the box is
      // far below anything a velocity can resolve. The first grid is fine
      // (steps of 0.5 % of the ranges) so that the zooming starts in the
      // right valley.
      double best_x = 0, best_q = std::log(2.0), best_sse = 0, best_a_value = 0;
      bool   found = false;
      double x_lo = 0, x_hi = vmax, box_q_lo = q_lo, box_q_hi = q_hi;
      unsigned int n = 201, m = p_fixed ? 1 : 201;
      for (unsigned int level = 0; level < 200; ++level)
        {
          const double dx = (x_hi - x_lo) / (n - 1);
          const double dq = m > 1 ? (box_q_hi - box_q_lo) / (m - 1) : 0;
          // Where on this grid the best point is, if this grid found it.
          int edge_i = -1, edge_j = -1;
          for (unsigned int i = 0; i < n; ++i)
            for (unsigned int j = 0; j < m; ++j)
              {
                const double x = x_lo + i * dx;
                const double q = p_fixed ? std::log(2.0) : box_q_lo + j * dq;
                const auto [sse, a] =
                  best_a(data, x, p_fixed ? 2.0 : std::exp(q));
                if (!found || sse < best_sse)
                  {
                    found        = true;
                    best_sse     = sse;
                    best_x       = x;
                    best_q       = q;
                    best_a_value = a;
                    edge_i       = i;
                    edge_j       = j;
                  }
              }
          const bool on_x_edge =
            (edge_i == 0 && x_lo > 0) || (edge_i == int(n) - 1 && x_hi < vmax);
          const bool on_q_edge =
            m > 1 && ((edge_j == 0 && box_q_lo > q_lo) ||
                      (edge_j == int(m) - 1 && box_q_hi < q_hi));
          const double shrink = on_x_edge || on_q_edge ? 1.0 : 0.5;
          const double wx = level == 0 ? 4 * dx : shrink * (x_hi - x_lo) / 2;
          const double wq =
            level == 0 ? 4 * dq : shrink * (box_q_hi - box_q_lo) / 2;
          x_lo     = std::max(0.0, best_x - wx);
          x_hi     = std::min(vmax, best_x + wx);
          box_q_lo = std::max(q_lo, best_q - wq);
          box_q_hi = std::min(q_hi, best_q + wq);
          n        = 21;
          m        = p_fixed ? 1 : 21;
          if (x_hi - x_lo < 1e-12 * vmax &&
              (p_fixed || box_q_hi - box_q_lo < 1e-12))
            break;
        }

      RechtIpsonFit fit;
      fit.a               = best_a_value;
      fit.p               = p_fixed ? 2.0 : std::exp(best_q);
      fit.ballistic_limit = best_x;
      fit.p_fixed         = p_fixed;
      fit.n_points        = points.size();
      fit.n_perforating   = n_perforating;
      fit.rms_residual    = std::sqrt(best_sse / points.size());
      return fit;
    }



    BallisticBracket
    ballistic_bracket(const std::vector<BallisticPoint> &points)
    {
      BallisticBracket bracket;
      for (const BallisticPoint &point : points)
        {
          std::optional<double> &end = point.perforated
                                         ? bracket.lowest_perforating
                                         : bracket.highest_non_perforating;
          const double           v   = point.striking_velocity;
          if (!end)
            end = v;
          else
            end = point.perforated ? std::min(*end, v) : std::max(*end, v);
        }
      return bracket;
    }



    namespace
    {
      std::string
      velocity(const double v)
      {
        char buffer[32];
        std::snprintf(buffer, sizeof(buffer), "%.4g m/s", v);
        return buffer;
      }
    } // namespace



    BallisticLimit
    ballistic_limit(const BallisticBracket             &bracket,
                    const std::optional<RechtIpsonFit> &fit)
    {
      BallisticLimit limit;
      const bool     closed =
        bracket.highest_non_perforating && bracket.lowest_perforating;
      double lower = 0, upper = 0;
      if (closed)
        {
          lower = std::min(*bracket.highest_non_perforating,
                           *bracket.lowest_perforating);
          upper = std::max(*bracket.highest_non_perforating,
                           *bracket.lowest_perforating);
        }
      const std::string bracket_words =
        closed
          ? (bracket.mixed_results() ? "the zone of mixed results "
                                     : "the bracket ") +
              std::string("[") + velocity(lower) + ", " + velocity(upper) + "]"
          : std::string();
      if (fit)
        {
          limit.value  = fit->ballistic_limit;
          limit.method = "recht-ipson fit";
          if (closed)
            {
              limit.uncertainty =
                std::max(std::abs(fit->ballistic_limit - lower),
                         std::abs(upper - fit->ballistic_limit));
              limit.note = "Vbl of the Recht-Ipson fit; the uncertainty is "
                           "the half-width of the interval around it that "
                           "holds " +
                           bracket_words;
            }
          else
            limit.note = "Vbl of the Recht-Ipson fit, extrapolated: no run "
                         "stayed below the limit, so the bracket is open and "
                         "the uncertainty is not known";
          return limit;
        }
      if (closed)
        {
          limit.value       = 0.5 * (lower + upper);
          limit.uncertainty = 0.5 * (upper - lower);
          limit.method      = "bracket midpoint";
          limit.note        = "fewer than two runs perforated, so there is no "
                              "fit: the midpoint of " +
                       bracket_words + " and its half-width";
          return limit;
        }
      limit.method = "none";
      if (bracket.lowest_perforating)
        limit.note = "fewer than two runs perforated and none stayed below "
                     "the limit: it lies below " +
                     velocity(*bracket.lowest_perforating);
      else if (bracket.highest_non_perforating)
        limit.note = "no run perforated: the limit lies above " +
                     velocity(*bracket.highest_non_perforating);
      else
        limit.note = "no run finished";
      return limit;
    }
  } // namespace Study
} // namespace Spall
