#include <deal.II/base/utilities.h>

#include <spall/base/input_error.h>
#include <spall/stochastic/parameters.h>

#include <algorithm>

namespace Spall
{
  namespace Stochastic
  {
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
      const std::string list = prm.get("Parameters");
      n_samples              = prm.get_integer("Number of samples");
      seed                   = std::stoull(prm.get("Seed"));
      sampling               = prm.get("Sampling") == "latin hypercube"
                                 ? Sampling::latin_hypercube
                                 : Sampling::monte_carlo;
      deterministic_run      = prm.get_bool("Deterministic run");
      run_limit              = prm.get_integer("Run limit");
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
          // "Sub / Entry" names the same entry as "Sub/Entry".
          std::string path;
          for (const std::string &part :
               dealii::Utilities::split_string_list(item.substr(0, colon), '/'))
            path += (path.empty() ? "" : "/") + part;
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
