#include <deal.II/base/utilities.h>

#include <spall/base/input_error.h>
#include <spall/stochastic/distribution.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <vector>

namespace Spall
{
  namespace Stochastic
  {
    double
    inverse_normal_cdf(const double u)
    {
      // P. J. Acklam's rational approximation (relative error 1.15e-9),
      // then one Halley step on erfc, which brings it to machine accuracy.
      static const double a[] = {-3.969683028665376e+01,
                                 2.209460984245205e+02,
                                 -2.759285104469687e+02,
                                 1.383577518672690e+02,
                                 -3.066479806614716e+01,
                                 2.506628277459239e+00};
      static const double b[] = {-5.447609879822406e+01,
                                 1.615858368580409e+02,
                                 -1.556989798598866e+02,
                                 6.680131188771972e+01,
                                 -1.328068155288572e+01};
      static const double c[] = {-7.784894002430293e-03,
                                 -3.223964580411365e-01,
                                 -2.400758277161838e+00,
                                 -2.549732539343734e+00,
                                 4.374664141464968e+00,
                                 2.938163982698783e+00};
      static const double d[] = {7.784695709041462e-03,
                                 3.224671290700398e-01,
                                 2.445134137142996e+00,
                                 3.754408661907416e+00};
      constexpr double    low = 0.02425;
      double              x   = 0;
      if (u < low)
        {
          const double q = std::sqrt(-2 * std::log(u));
          x = (((((c[0] * q + c[1]) * q + c[2]) * q + c[3]) * q + c[4]) * q +
               c[5]) /
              ((((d[0] * q + d[1]) * q + d[2]) * q + d[3]) * q + 1);
        }
      else if (u <= 1 - low)
        {
          const double q = u - 0.5, r = q * q;
          x =
            (((((a[0] * r + a[1]) * r + a[2]) * r + a[3]) * r + a[4]) * r +
             a[5]) *
            q /
            (((((b[0] * r + b[1]) * r + b[2]) * r + b[3]) * r + b[4]) * r + 1);
        }
      else
        {
          const double q = std::sqrt(-2 * std::log1p(-u));
          x = -(((((c[0] * q + c[1]) * q + c[2]) * q + c[3]) * q + c[4]) * q +
                c[5]) /
              ((((d[0] * q + d[1]) * q + d[2]) * q + d[3]) * q + 1);
        }
      const double e = 0.5 * std::erfc(-x / std::sqrt(2.)) - u;
      const double h = e * std::sqrt(2 * M_PI) * std::exp(x * x / 2);
      return x - h / (1 + x * h / 2);
    }



    namespace
    {

      /** The arguments between the outer parentheses, split at depth 0. */
      std::vector<std::string>
      arguments(const std::string &inside)
      {
        std::vector<std::string> parts(1);
        int                      depth = 0;
        for (const char c : inside)
          {
            depth += (c == '(') - (c == ')');
            if (c == ',' && depth == 0)
              parts.emplace_back();
            else
              parts.back() += c;
          }
        for (std::string &p : parts)
          p = dealii::Utilities::trim(p);
        return parts;
      }



      double
      number(const std::string &text, const std::string &what)
      {
        char        *end   = nullptr;
        const double value = std::strtod(text.c_str(), &end);
        if (text.empty() || end != text.c_str() + text.size() ||
            !std::isfinite(value))
          throw InputError("",
                           what + ": '" + text + "' is not a finite number");
        return value;
      }



      std::string
      format(const double v)
      {
        char buffer[40];
        std::snprintf(buffer, sizeof(buffer), "%.10g", v);
        return buffer;
      }
    } // namespace



    Distribution
    Distribution::parse(const std::string &given)
    {
      const std::string text  = dealii::Utilities::trim(given);
      const auto        open  = text.find('(');
      const std::string known = "normal(mean, sd), lognormal(median, cov), "
                                "uniform(a, b), weibull(scale, shape), "
                                "truncated(distribution, lo, hi)";
      if (open == std::string::npos || text.back() != ')')
        throw InputError("",
                         "'" + text + "' is not a distribution; write one of " +
                           known);
      std::string name = dealii::Utilities::trim(text.substr(0, open));
      std::transform(name.begin(),
                     name.end(),
                     name.begin(),
                     [](const unsigned char c) { return std::tolower(c); });
      const std::vector<std::string> args =
        arguments(text.substr(open + 1, text.size() - open - 2));
      const auto expect = [&](const std::size_t n, const std::string &form) {
        if (args.size() != n || (n > 0 && args[0].empty()))
          throw InputError("",
                           "'" + text + "': " + name + " takes " +
                             std::to_string(n) + " arguments: " + form);
      };

      Distribution d;
      if (name == "truncated")
        {
          expect(3, "truncated(distribution, lo, hi)");
          d = parse(args[0]);
          if (d.lower)
            throw InputError("",
                             "'" + text +
                               "': truncate a distribution once, with the "
                               "interval of both truncations");
          const double lo = number(args[1], "'" + text + "': lo");
          const double hi = number(args[2], "'" + text + "': hi");
          if (!(lo < hi))
            throw InputError("",
                             "'" + text + "': lo = " + format(lo) +
                               " must be below hi = " + format(hi));
          if (!(d.base_cdf(hi) - d.base_cdf(lo) > 0))
            throw InputError("",
                             "'" + text + "': " + d.description() +
                               " has no probability between " + format(lo) +
                               " and " + format(hi));
          d.lower = lo;
          d.upper = hi;
          return d;
        }

      const auto two = [&](const std::string &form) {
        expect(2, form);
        d.p1 = number(args[0], "'" + text + "': the first argument");
        d.p2 = number(args[1], "'" + text + "': the second argument");
      };
      const auto positive =
        [&](const double v, const std::string &what, const std::string &why) {
          if (!(v > 0))
            throw InputError("",
                             "'" + text + "': " + what + " = " + format(v) +
                               " must be > 0" + why);
        };
      if (name == "normal")
        {
          two("normal(mean, sd)");
          d.kind = Kind::normal;
          positive(d.p2,
                   "the standard deviation sd",
                   " (for a fixed value, set the entry itself)");
        }
      else if (name == "lognormal")
        {
          two("lognormal(median, cov)");
          d.kind = Kind::lognormal;
          positive(d.p1, "the median", " (a lognormal value is positive)");
          positive(d.p2,
                   "the coefficient of variation cov",
                   " (for a fixed value, set the entry itself)");
        }
      else if (name == "uniform")
        {
          two("uniform(a, b)");
          d.kind = Kind::uniform;
          if (!(d.p1 < d.p2))
            throw InputError("",
                             "'" + text + "': a = " + format(d.p1) +
                               " must be below b = " + format(d.p2));
        }
      else if (name == "weibull")
        {
          two("weibull(scale, shape)");
          d.kind = Kind::weibull;
          positive(d.p1, "the scale", "");
          positive(d.p2, "the shape", "");
        }
      else
        throw InputError("",
                         "'" + text + "': unknown distribution '" + name +
                           "'; the distributions are " + known);
      return d;
    }



    double
    Distribution::base_quantile(const double u) const
    {
      switch (kind)
        {
          case Kind::normal:
            return p1 + p2 * inverse_normal_cdf(u);
          case Kind::lognormal:
            return p1 * std::exp(std::sqrt(std::log1p(p2 * p2)) *
                                 inverse_normal_cdf(u));
          case Kind::uniform:
            return p1 + u * (p2 - p1);
          case Kind::weibull:
            return p1 * std::pow(-std::log1p(-u), 1 / p2);
        }
      return 0;
    }



    double
    Distribution::base_cdf(const double x) const
    {
      switch (kind)
        {
          case Kind::normal:
            return 0.5 * std::erfc(-(x - p1) / (p2 * std::sqrt(2.)));
          case Kind::lognormal:
            return x <= 0 ? 0.
                          : 0.5 * std::erfc(-std::log(x / p1) /
                                            (std::sqrt(std::log1p(p2 * p2)) *
                                             std::sqrt(2.)));
          case Kind::uniform:
            return std::clamp((x - p1) / (p2 - p1), 0., 1.);
          case Kind::weibull:
            return x <= 0 ? 0. : -std::expm1(-std::pow(x / p1, p2));
        }
      return 0;
    }



    double
    Distribution::quantile(const double u) const
    {
      if (!lower)
        return base_quantile(u);
      const double low = base_cdf(*lower), high = base_cdf(*upper);
      return std::clamp(base_quantile(low + u * (high - low)), *lower, *upper);
    }



    double
    Distribution::cdf(const double x) const
    {
      if (!lower)
        return base_cdf(x);
      if (x <= *lower)
        return 0;
      if (x >= *upper)
        return 1;
      const double low = base_cdf(*lower), high = base_cdf(*upper);
      return (base_cdf(x) - low) / (high - low);
    }



    std::string
    Distribution::description() const
    {
      const char       *names[] = {"normal", "lognormal", "uniform", "weibull"};
      const std::string base    = std::string(names[static_cast<int>(kind)]) +
                               "(" + format(p1) + ", " + format(p2) + ")";
      if (!lower)
        return base;
      return "truncated(" + base + ", " + format(*lower) + ", " +
             format(*upper) + ")";
    }
  } // namespace Stochastic
} // namespace Spall
