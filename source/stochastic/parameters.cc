#include <deal.II/base/utilities.h>

#include <spall/base/input_error.h>
#include <spall/stochastic/parameters.h>

#include <algorithm>
#include <cmath>

namespace Spall
{
  namespace Stochastic
  {
    namespace
    {
      /** "Sub / Entry" names the same entry as "Sub/Entry": the latter. */
      std::string
      entry_path(const std::string &text)
      {
        std::string path;
        for (const std::string &part :
             dealii::Utilities::split_string_list(text, '/'))
          path += (path.empty() ? "" : "/") + part;
        return path;
      }
    } // namespace



    void
    Parameters::declare_parameters(dealii::ParameterHandler &prm)
    {
      prm.enter_subsection("Stochastic");
      {
        prm.declare_entry(
          "Parameters",
          "",
          dealii::Patterns::Anything(),
          "The scene entries that `spall ensemble` samples, separated by "
          "';': 'Sub/Entry: distribution', e.g. 'Material/Viscous "
          "damage/Tensile strength: lognormal(3.53e6, 0.18); "
          "Projectile/Striking velocity: normal(434, 5)'. Each sample sets "
          "each entry as --set does. Distributions, arguments in the "
          "entry's units: normal(mean, sd); lognormal(median, cov) (the "
          "median and the coefficient of variation sd/mean); uniform(a, b); "
          "weibull(scale, shape); truncated(distribution, lo, hi). Empty: "
          "none (spall ensemble refuses such a scene; a normal run ignores "
          "this subsection).");
        prm.declare_entry(
          "Random fields",
          "",
          dealii::Patterns::Anything(),
          "Material parameters that vary in space, separated by ';': "
          "'Material/<Model name>/<Entry>: distribution, correlation "
          "length', e.g. 'Material/Viscous damage/Tensile strength: "
          "lognormal(3.53e6, 0.18), 0.02'. Each particle and FE quadrature "
          "point gets the value of one realisation at its reference position "
          "(Units: the entry's; the length in m). Applied only with Field "
          "sample >= 0, which spall ensemble sets for each sample; the "
          "material must take the entry per point (the viscous damage "
          "model: Tensile strength, with damage on). Empty: none.");
        prm.declare_entry("Correlation function",
                          "exponential",
                          dealii::Patterns::Selection("exponential|gaussian"),
                          "The random fields' correlation at distance r: "
                          "exponential exp(-r/l) or gaussian exp(-(r/l)^2), "
                          "l the field's correlation length (of the "
                          "underlying Gaussian field).");
        prm.declare_entry(
          "Field sample",
          "-1",
          dealii::Patterns::Integer(-1),
          "The realisation of the random fields a run applies: that of "
          "sample i of the ensemble (a function of Seed and i only); -1: "
          "none, the scene as written. spall ensemble sets it for each "
          "sample. Dimensionless.");
        prm.declare_entry("Number of samples",
                          "32",
                          dealii::Patterns::Integer(1, 100000),
                          "Samples per striking velocity. Dimensionless.");
        prm.declare_entry(
          "Seed",
          "1",
          dealii::Patterns::Integer(0),
          "The seed of the sampler: sample i depends only on (seed, i) (and, "
          "for a Latin hypercube, on the number of samples), never on the "
          "number of MPI ranks or threads. Dimensionless.");
        prm.declare_entry(
          "Sampling",
          "monte carlo",
          dealii::Patterns::Selection("monte carlo|latin hypercube"),
          "monte carlo: independent draws; latin hypercube: McKay's "
          "stratified design, each parameter's n samples one per "
          "probability stratum of width 1/n (the same sample i for another "
          "number of samples is another point).");
        prm.declare_entry(
          "Deterministic run",
          "true",
          dealii::Patterns::Bool(),
          "Also run the scene as written (no entry sampled) at each "
          "striking velocity, into <Output directory>/[v<velocity>/]"
          "deterministic, and show it beside the ensemble's band.");
        prm.declare_entry(
          "Run limit",
          "0",
          dealii::Patterns::Integer(0),
          "Compute at most this many runs in one invocation, the first not "
          "yet done in the ensemble's order (deterministic run first, then "
          "samples 0, 1, ... per velocity); the others are left for a "
          "later invocation, which resumes. 0: no limit.");
      }
      prm.leave_subsection();
    }



    void
    Parameters::parse_parameters(dealii::ParameterHandler &prm)
    {
      prm.enter_subsection("Stochastic");
      const std::string list       = prm.get("Parameters");
      const std::string field_list = prm.get("Random fields");
      correlation       = parse_correlation(prm.get("Correlation function"));
      field_sample      = prm.get_integer("Field sample");
      n_samples         = prm.get_integer("Number of samples");
      seed              = std::stoull(prm.get("Seed"));
      sampling          = prm.get("Sampling") == "latin hypercube"
                            ? Sampling::latin_hypercube
                            : Sampling::monte_carlo;
      deterministic_run = prm.get_bool("Deterministic run");
      run_limit         = prm.get_integer("Run limit");
      prm.leave_subsection();

      const std::string where = "Stochastic/Parameters";
      entries.clear();
      unsigned int number = 0;
      for (const std::string &item :
           dealii::Utilities::split_string_list(list, ';'))
        {
          ++number;
          if (item.empty())
            continue;
          const std::string which =
            "parameter " + std::to_string(number) + " '" + item + "'";
          const auto colon = item.find(':');
          if (colon == std::string::npos)
            throw InputError(where,
                             which +
                               ": expected 'Sub/Entry: distribution', e.g. "
                               "'Projectile/Striking velocity: normal(434, "
                               "5)'");
          const std::string path = entry_path(item.substr(0, colon));
          if (path.empty())
            throw InputError(where, which + ": the entry is empty");
          if (std::find_if(entries.begin(),
                           entries.end(),
                           [&](const SampledEntry &e) {
                             return e.entry == path;
                           }) != entries.end())
            throw InputError(where,
                             which + ": '" + path +
                               "' is sampled twice; give each entry once");
          try
            {
              entries.push_back(
                {path, Distribution::parse(item.substr(colon + 1))});
            }
          catch (const InputError &e)
            {
              throw InputError(where, which + ": " + e.what());
            }
        }

      fields.clear();
      number                        = 0;
      const std::string field_where = "Stochastic/Random fields";
      for (const std::string &item :
           dealii::Utilities::split_string_list(field_list, ';'))
        {
          ++number;
          if (item.empty())
            continue;
          const std::string which =
            "field " + std::to_string(number) + " '" + item + "'";
          const auto colon = item.find(':');
          const auto close = item.rfind(')');
          const auto comma = close == std::string::npos ? std::string::npos
                                                        : item.find(',', close);
          if (colon == std::string::npos || comma == std::string::npos)
            throw InputError(field_where,
                             which +
                               ": expected 'Material/<Model name>/<Entry>: "
                               "distribution, correlation length', e.g. "
                               "'Material/Viscous damage/Tensile strength: "
                               "lognormal(3.53e6, 0.18), 0.02'");
          const std::string path = entry_path(item.substr(0, colon));
          if (std::find_if(fields.begin(),
                           fields.end(),
                           [&](const FieldEntry &e) {
                             return e.entry == path;
                           }) != fields.end())
            throw InputError(field_where,
                             which + ": '" + path +
                               "' is given twice; give each entry once");
          FieldEntry field;
          field.entry = path;
          try
            {
              field.distribution =
                Distribution::parse(item.substr(colon + 1, comma - colon - 1));
            }
          catch (const InputError &e)
            {
              throw InputError(field_where, which + ": " + e.what());
            }
          const std::string length =
            dealii::Utilities::trim(item.substr(comma + 1));
          std::size_t used = 0;
          try
            {
              field.length = std::stod(length, &used);
            }
          catch (...)
            {
              used = 0;
            }
          if (used == 0 || used != length.size() ||
              !std::isfinite(field.length) || !(field.length > 0))
            throw InputError(field_where,
                             which + ": the correlation length '" + length +
                               "' is not a number > 0 (Units: m)");
          fields.push_back(field);
        }
    }



    std::vector<std::vector<double>>
    Parameters::samples() const
    {
      const Sampler sampler(seed, n_samples, entries.size(), sampling);
      std::vector<std::vector<double>> values(n_samples);
      for (unsigned int i = 0; i < n_samples; ++i)
        {
          const auto u = sampler.point(i);
          for (std::size_t j = 0; j < entries.size(); ++j)
            values[i].push_back(entries[j].distribution.quantile(u[j]));
        }
      return values;
    }
  } // namespace Stochastic
} // namespace Spall
