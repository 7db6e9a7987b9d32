#include <spall/study/convergence.h>

#include <cmath>

namespace Spall
{
  namespace Study
  {
    std::optional<Richardson>
    richardson(const std::vector<double> &h, const std::vector<double> &q)
    {
      if (h.size() != 3 || q.size() != 3 || !(h[0] < h[1] && h[1] < h[2]))
        return std::nullopt;
      const double d01 = q[1] - q[0], d12 = q[2] - q[1];
      if (d01 == 0 || d12 == 0 || (d01 > 0) != (d12 > 0))
        return std::nullopt;
      const double ratio = d12 / d01;
      // g(p) = (h2^p - h1^p)/(h1^p - h0^p) grows with p (for h0 < h1 < h2).
      const auto g = [&](const double p) {
        return (std::pow(h[2], p) - std::pow(h[1], p)) /
               (std::pow(h[1], p) - std::pow(h[0], p));
      };
      double low = 0.05, high = 20;
      if (!(g(low) <= ratio && ratio <= g(high)))
        return std::nullopt;
      for (unsigned int i = 0; i < 200 && high - low > 1e-12; ++i)
        {
          const double mid              = 0.5 * (low + high);
          (g(mid) < ratio ? low : high) = mid;
        }
      Richardson r;
      r.order = 0.5 * (low + high);
      const double c =
        d01 / (std::pow(h[1], r.order) - std::pow(h[0], r.order));
      r.value        = q[0] - c * std::pow(h[0], r.order);
      r.finest_error = std::abs(q[0] - r.value);
      return r;
    }



    std::optional<double>
    fitted_order(const std::vector<double> &h, const std::vector<double> &error)
    {
      std::vector<double> x, y;
      for (std::size_t i = 0; i < h.size() && i < error.size(); ++i)
        if (error[i] != 0 && std::isfinite(error[i]) && h[i] > 0)
          {
            x.push_back(std::log(h[i]));
            y.push_back(std::log(std::abs(error[i])));
          }
      if (x.size() < 2)
        return std::nullopt;
      double mx = 0, my = 0;
      for (std::size_t i = 0; i < x.size(); ++i)
        {
          mx += x[i] / x.size();
          my += y[i] / x.size();
        }
      double sxy = 0, sxx = 0;
      for (std::size_t i = 0; i < x.size(); ++i)
        {
          sxy += (x[i] - mx) * (y[i] - my);
          sxx += (x[i] - mx) * (x[i] - mx);
        }
      if (!(sxx > 0))
        return std::nullopt;
      return sxy / sxx;
    }



    std::vector<bool>
    pareto_front(const std::vector<double> &cost,
                 const std::vector<double> &error)
    {
      std::vector<bool> front(cost.size(), true);
      for (std::size_t i = 0; i < cost.size(); ++i)
        for (std::size_t j = 0; j < cost.size() && front[i]; ++j)
          if (j != i && cost[j] <= cost[i] && error[j] <= error[i] &&
              (cost[j] < cost[i] || error[j] < error[i]))
            front[i] = false;
      return front;
    }
  } // namespace Study
} // namespace Spall
