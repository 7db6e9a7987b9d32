#include <deal.II/base/utilities.h>

#include <spall/base/input_error.h>
#include <spall/constraints/boundary_conditions.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <iomanip>
#include <iostream>
#include <map>
#include <regex>
#include <set>
#include <sstream>

namespace Spall
{
  namespace Constraints
  {
    void
    BoundaryConditionParameters::declare_parameters(
      dealii::ParameterHandler &prm)
    {
      const auto ids = dealii::Patterns::List(dealii::Patterns::Integer(0));
      prm.enter_subsection("Boundary conditions");
      {
        prm.declare_entry("Fixed boundaries",
                          "",
                          ids,
                          "Boundary ids where the velocity is zero in all "
                          "components.");
        prm.declare_entry("Symmetry boundaries",
                          "",
                          ids,
                          "Boundary ids of symmetry planes (normal velocity "
                          "zero); each must be a plane normal to a "
                          "coordinate axis.");
        prm.declare_entry("Velocity boundaries",
                          "",
                          ids,
                          "Boundary ids with the prescribed velocity of "
                          "subsection 'Prescribed velocity'.");
        prm.declare_entry("Pressure boundaries",
                          "",
                          ids,
                          "Boundary ids loaded by the pressure of "
                          "subsection 'Pressure' (on the reference surface, "
                          "positive pushes inwards).");
        prm.enter_subsection("Prescribed velocity");
        {
          prm.declare_entry("Function expression",
                            "0; 0; 0",
                            dealii::Patterns::Anything(),
                            "Velocity as dim expressions separated by ';' "
                            "in the coordinates x, y(, z) and time t "
                            "(muparser syntax). Units: m/s.");
          prm.declare_entry("Function constants",
                            "",
                            dealii::Patterns::Anything(),
                            "Constants for the expressions, 'name=value, "
                            "...'.");
          prm.declare_entry("Components",
                            "x, y, z",
                            dealii::Patterns::MultipleSelection("x|y|z"),
                            "Components of the velocity that are "
                            "prescribed; the others are free. 'x, y, z' "
                            "means all components in 2D too.");
        }
        prm.leave_subsection();
        prm.enter_subsection("Pressure");
        {
          prm.declare_entry("Function expression",
                            "0",
                            dealii::Patterns::Anything(),
                            "Pressure as an expression of time t only (x, "
                            "y and z are refused: the pressure is applied "
                            "uniformly over the pressure boundaries). Units: "
                            "Pa.");
          prm.declare_entry("Function constants",
                            "",
                            dealii::Patterns::Anything(),
                            "Constants for the expression, 'name=value, "
                            "...'.");
        }
        prm.leave_subsection();
      }
      prm.leave_subsection();

      prm.enter_subsection("Initial conditions");
      {
        prm.declare_entry("Velocity expression",
                          "0; 0; 0",
                          dealii::Patterns::Anything(),
                          "Initial velocity as dim expressions separated by "
                          "';' in x, y(, z). Units: m/s.");
        prm.declare_entry("Function constants",
                          "",
                          dealii::Patterns::Anything(),
                          "Constants for the expressions, 'name=value, "
                          "...'.");
      }
      prm.leave_subsection();
    }



    namespace
    {
      std::vector<unsigned int>
      get_ids(dealii::ParameterHandler &prm, const std::string &entry)
      {
        std::vector<unsigned int> ids;
        for (const auto &s :
             dealii::Utilities::split_string_list(prm.get(entry), ','))
          ids.push_back(dealii::Utilities::string_to_int(s));
        return ids;
      }



      /** Drop the trailing components of a "a; b; c" list beyond dim. */
      std::string
      first_components(const std::string &expression, const unsigned int dim)
      {
        auto parts = dealii::Utilities::split_string_list(expression, ';');
        if (parts.size() == 3 && dim == 2)
          parts.pop_back();
        std::string result;
        for (unsigned int i = 0; i < parts.size(); ++i)
          result += (i ? ";" : "") + parts[i];
        return result;
      }



      std::map<std::string, double>
      parse_constants(const std::string &text, const std::string &entry)
      {
        std::map<std::string, double> constants;
        for (const auto &c : dealii::Utilities::split_string_list(text, ','))
          {
            if (c.empty())
              continue;
            const auto eq = c.find('=');
            if (eq == std::string::npos)
              throw InputError(entry,
                               "'" + c + "' is not of the form name=value");
            double value = 0;
            try
              {
                value = dealii::Utilities::string_to_double(
                  dealii::Utilities::trim(c.substr(eq + 1)));
              }
            catch (...)
              {
                throw InputError(entry, "'" + c + "': value is not a number");
              }
            if (!std::isfinite(value))
              throw InputError(entry, "'" + c + "': value is not finite");
            constants[dealii::Utilities::trim(c.substr(0, eq))] = value;
          }
        return constants;
      }



      template <int dim>
      std::unique_ptr<dealii::FunctionParser<dim>>
      make_function(const std::string &expression,
                    const std::string &constants,
                    const unsigned int n_components,
                    const bool         time_dependent,
                    const std::string &entry,
                    const std::string &constants_entry,
                    const bool         time_only = false)
      {
        // A function of t only (the pressure, applied as one resultant per
        // boundary) gets a coordinate name no one writes, so that x, y or z
        // is refused instead of silently evaluated at 0.
        const std::string space =
          time_only ? std::string("spall_no_coordinate")
                    : dealii::FunctionParser<dim>::default_variable_names();
        const std::string variables = space + (time_dependent ? ",t" : "");
        auto              function =
          std::make_unique<dealii::FunctionParser<dim>>(n_components);
        const auto parts =
          dealii::Utilities::split_string_list(expression, ';');
        if (parts.size() != n_components)
          throw InputError(entry,
                           "expected " + std::to_string(n_components) +
                             " expression(s) separated by ';', got " +
                             std::to_string(parts.size()));
        std::map<std::string, double> all_constants = {{"pi", M_PI},
                                                       {"e", M_E}};
        for (const auto &c : parse_constants(constants, constants_entry))
          all_constants[c.first] = c.second;
        // deal.II prints muparser's diagnostics to std::cerr before it
        // throws; the message below says the same in one line.
        std::ostringstream    muparser_noise;
        std::streambuf *const cerr_buffer =
          std::cerr.rdbuf(muparser_noise.rdbuf());
        try
          {
            function->initialize(variables,
                                 parts,
                                 all_constants,
                                 time_dependent);
            // Evaluate once, so that syntax errors surface now.
            for (unsigned int c = 0; c < n_components; ++c)
              function->value(dealii::Point<dim>(), c);
            std::cerr.rdbuf(cerr_buffer);
          }
        catch (const std::exception &e)
          {
            std::cerr.rdbuf(cerr_buffer);
            std::string message = muparser_noise.str();
            for (char &ch : message)
              if (ch == '\n')
                ch = ' ';
            // muparser says "Message: <...> Formula: <...> Token: <...>
            // Position: <...>"; keep what it found and where.
            std::smatch m;
            if (std::regex_search(message,
                                  m,
                                  std::regex("Message: *<([^>]*)> *Formula: "
                                             "*<([^>]*)>.*Position: *<([0-9]+)"
                                             ">")))
              message = dealii::Utilities::trim(m[1].str()) + " in '" +
                        dealii::Utilities::trim(m[2].str()) + "' at position " +
                        m[3].str();
            std::string names = time_only ? std::string("t") : variables;
            for (const auto &c : all_constants)
              names += "," + c.first;
            if (time_only)
              names += " (a function of time only: x, y and z are not "
                       "available; a pressure that varies over a face needs "
                       "several boundary ids)";
            throw InputError(entry,
                             "cannot parse the expression '" + expression +
                               "'" +
                               (message.empty() ? std::string()
                                                : ": " + message) +
                               "; expressions use muparser syntax (e.g. "
                               "'if(t < T, sin(pi*t/T)^2, 0)') in the names " +
                               names);
          }
        return function;
      }
    } // namespace



    void
    BoundaryConditionParameters::parse_parameters(dealii::ParameterHandler &prm,
                                                  const unsigned int        dim)
    {
      prm.enter_subsection("Boundary conditions");
      {
        fixed    = get_ids(prm, "Fixed boundaries");
        symmetry = get_ids(prm, "Symmetry boundaries");
        velocity = get_ids(prm, "Velocity boundaries");
        pressure = get_ids(prm, "Pressure boundaries");
        prm.enter_subsection("Prescribed velocity");
        velocity_expression =
          first_components(prm.get("Function expression"), dim);
        velocity_constants = prm.get("Function constants");
        velocity_components.assign(dim, false);
        auto components =
          dealii::Utilities::split_string_list(prm.get("Components"), ',');
        // "x, y, z" (the default) means every component, also in 2D.
        if (dim == 2 && components.size() == 3)
          components.pop_back();
        for (const auto &c : components)
          {
            const unsigned int d = c[0] - 'x';
            if (d >= dim)
              throw InputError(
                "Boundary conditions/Prescribed velocity/Components",
                "component " + c + " does not exist in " + std::to_string(dim) +
                  "D");
            velocity_components[d] = true;
          }
        prm.leave_subsection();
        prm.enter_subsection("Pressure");
        pressure_expression = prm.get("Function expression");
        pressure_constants  = prm.get("Function constants");
        prm.leave_subsection();
      }
      prm.leave_subsection();
      prm.enter_subsection("Initial conditions");
      initial_velocity_expression =
        first_components(prm.get("Velocity expression"), dim);
      initial_velocity_constants = prm.get("Function constants");
      prm.leave_subsection();

      // An id may carry one kind of condition only.
      std::map<unsigned int, std::string>                              kind;
      const std::pair<const std::vector<unsigned int> *, const char *> lists[] =
        {{&fixed, "Fixed boundaries"},
         {&symmetry, "Symmetry boundaries"},
         {&velocity, "Velocity boundaries"},
         {&pressure, "Pressure boundaries"}};
      for (const auto &l : lists)
        for (const unsigned int id : *l.first)
          {
            if (kind.count(id) && kind[id] != l.second)
              throw InputError(std::string("Boundary conditions/") + l.second,
                               "boundary id " + std::to_string(id) +
                                 " is also listed in '" + kind[id] +
                                 "'; give each boundary one condition");
            kind[id] = l.second;
          }
    }



    template <int dim>
    BoundaryConditions<dim>::BoundaryConditions(
      const BoundaryConditionParameters              &p,
      const std::vector<const BoundarySource<dim> *> &sources)
      : parameters(p)
      , sources(sources)
    {
      const std::string bc = "Boundary conditions/";
      if (!p.velocity.empty())
        prescribed_velocity =
          make_function<dim>(p.velocity_expression,
                             p.velocity_constants,
                             dim,
                             true,
                             bc + "Prescribed velocity/Function expression",
                             bc + "Prescribed velocity/Function constants");
      if (!p.pressure.empty())
        pressure_function =
          make_function<1>(p.pressure_expression,
                           p.pressure_constants,
                           1,
                           true,
                           bc + "Pressure/Function expression",
                           bc + "Pressure/Function constants",
                           true);
      initial_velocity_function =
        make_function<dim>(p.initial_velocity_expression,
                           p.initial_velocity_constants,
                           dim,
                           false,
                           "Initial conditions/Velocity expression",
                           "Initial conditions/Function constants");

      std::set<unsigned int> present;
      for (const auto *source : sources)
        for (const unsigned int id : source->boundary_ids())
          present.insert(id);
      const std::pair<const std::vector<unsigned int> *, const char *> lists[] =
        {{&p.fixed, "Fixed boundaries"},
         {&p.symmetry, "Symmetry boundaries"},
         {&p.velocity, "Velocity boundaries"},
         {&p.pressure, "Pressure boundaries"}};
      for (const auto &l : lists)
        for (const unsigned int id : *l.first)
          if (present.count(id) == 0)
            {
              std::string ids;
              for (const unsigned int b : present)
                ids += (ids.empty() ? "" : ", ") + std::to_string(b);
              throw InputError(bc + l.second,
                               "boundary id " + std::to_string(id) +
                                 " does not occur in the geometry; its "
                                 "boundary ids are: " +
                                 ids);
            }

      // Unit pressure load, summed over the sources.
      if (has_pressure())
        {
          std::map<index_type, dealii::Tensor<1, dim>> sum;
          for (const auto *source : sources)
            for (const auto &entry : source->unit_pressure_load(p.pressure))
              sum[entry.first] += entry.second;
          unit_load.assign(sum.begin(), sum.end());
        }
    }



    template <int dim>
    void
    BoundaryConditions<dim>::add_constraints(
      VelocityConstraints<dim> &velocity_constraints) const
    {
      const auto       &p  = parameters;
      const std::string bc = "Boundary conditions/";
      auto in = [](const std::vector<unsigned int> &v, const unsigned int id) {
        return std::find(v.begin(), v.end(), id) != v.end();
      };
      std::vector<unsigned int> essential = p.fixed;
      essential.insert(essential.end(), p.symmetry.begin(), p.symmetry.end());
      essential.insert(essential.end(), p.velocity.begin(), p.velocity.end());
      if (essential.empty())
        return;
      // A node of a mesh can lie on several faces: constrain each of its
      // components once.
      std::set<std::pair<std::vector<index_type>, unsigned int>> done;
      auto add = [&](const ConstraintPoint<dim> &point,
                     const unsigned int          d,
                     dealii::Function<dim>      *target) {
        if (point.node.size() == 1 && !done.insert({point.node, d}).second)
          return;
        velocity_constraints.add(
          d, point.node, point.coefficient, point.location, target);
      };
      for (const auto *source : sources)
        for (const auto &point : source->constraint_points(essential))
          {
            if (in(p.fixed, point.boundary_id))
              for (unsigned int d = 0; d < dim; ++d)
                add(point, d, nullptr);
            else if (in(p.symmetry, point.boundary_id))
              {
                unsigned int axis = dim;
                for (unsigned int d = 0; d < dim; ++d)
                  if (std::abs(point.normal[d]) > 0.999)
                    axis = d;
                if (axis == dim)
                  throw InputError(bc + "Symmetry boundaries",
                                   "boundary id " +
                                     std::to_string(point.boundary_id) +
                                     " is not a plane normal to a "
                                     "coordinate axis; symmetry conditions "
                                     "need one");
                add(point, axis, nullptr);
              }
            else if (in(p.velocity, point.boundary_id))
              for (unsigned int d = 0; d < dim; ++d)
                if (p.velocity_components[d])
                  add(point, d, prescribed_velocity.get());
          }
    }



    template <int dim>
    void
    BoundaryConditions<dim>::add_pressure_load(
      const double                         t,
      std::vector<dealii::Tensor<1, dim>> &force) const
    {
      if (!pressure_function)
        return;
      pressure_function->set_time(t);
      const double p = pressure_function->value(dealii::Point<1>());
      for (const auto &entry : unit_load)
        force[entry.first] += p * entry.second;
    }



    std::string
    LoadDuration::description() const
    {
      std::ostringstream text;
      text << std::setprecision(3);
      if (entry.empty() || !acts)
        text << "no prescribed load that varies in time";
      else if (duration == 0)
        text << load << " applied as a step";
      else
        text << load << (pulse ? " pulse of " : " rise time ") << duration
             << " s";
      return text.str();
    }



    Warnings
    LoadDuration::plausibility_warnings(const double       dt,
                                        const unsigned int minimum_steps) const
    {
      Warnings warnings;
      // A step has no time scale to resolve.
      if (entry.empty() || !acts || duration == 0 ||
          duration >= minimum_steps * dt)
        return warnings;
      std::ostringstream message;
      message << std::setprecision(3) << "the " << description()
              << " is resolved by " << duration / dt << " time steps of " << dt
              << " s; the usual resolution is at least " << minimum_steps
              << " steps per load duration: lengthen the load or set a "
                 "smaller Time/Time step";
      warnings.emplace_back(entry, message.str());
      return warnings;
    }



    template <int dim>
    LoadDuration
    BoundaryConditions<dim>::load_duration(const double end_time,
                                           const double dt) const
    {
      LoadDuration      result;
      const std::string bc = "Boundary conditions/";
      // The magnitude of the load at time t.
      std::function<double(double)>   magnitude;
      std::vector<dealii::Point<dim>> points;
      if (pressure_function)
        {
          result.entry = bc + "Pressure/Function expression";
          result.load  = "pressure";
          magnitude    = [this](const double t) {
            pressure_function->set_time(t);
            return std::abs(pressure_function->value(dealii::Point<1>()));
          };
        }
      else if (prescribed_velocity)
        {
          result.entry = bc + "Prescribed velocity/Function expression";
          result.load  = "prescribed velocity";
          std::vector<dealii::Point<dim>> all;
          for (const auto *source : sources)
            for (const auto &point :
                 source->constraint_points(parameters.velocity))
              all.push_back(point.location);
          const std::size_t stride = std::max<std::size_t>(1, all.size() / 64);
          for (std::size_t i = 0; i < all.size(); i += stride)
            points.push_back(all[i]);
          magnitude = [this, &points](const double t) {
            prescribed_velocity->set_time(t);
            double largest = 0;
            for (const auto &x : points)
              {
                double v2 = 0;
                for (unsigned int d = 0; d < dim; ++d)
                  if (parameters.velocity_components[d])
                    v2 += std::pow(prescribed_velocity->value(x, d), 2);
                largest = std::max(largest, std::sqrt(v2));
              }
            return largest;
          };
        }
      else
        return result;

      const unsigned int n = static_cast<unsigned int>(
        std::clamp(std::ceil(4 * end_time / dt), 1000., 1e5));
      std::vector<double> g(n + 1);
      double              largest = 0;
      for (unsigned int k = 0; k <= n; ++k)
        {
          g[k]    = magnitude(end_time * k / n);
          largest = std::max(largest, g[k]);
        }
      // Zero throughout (here: a rank may have none of the points).
      result.acts = largest > 0;
      if (!result.acts)
        return result;
      // Where the magnitude crosses @p level between the sample times of
      // @p below and @p above (either order).
      const auto crossing = [&](const unsigned int below,
                                const unsigned int above,
                                const double       level) {
        double t_below = end_time * below / n, t_above = end_time * above / n;
        for (unsigned int i = 0; i < 50; ++i)
          {
            const double t = 0.5 * (t_below + t_above);
            (magnitude(t) > level ? t_above : t_below) = t;
          }
        return t_above;
      };
      const double acting = 1e-6 * largest;
      unsigned int first = 0, last = n;
      while (g[first] <= acting)
        ++first;
      while (g[last] <= acting)
        --last;
      const double start = first == 0 ? 0. : crossing(first - 1, first, acting);
      result.pulse       = last < n;
      if (result.pulse)
        result.duration = crossing(last + 1, last, acting) - start;
      else
        {
          const double near_peak = (1 - 1e-3) * largest;
          unsigned int peak      = first;
          while (g[peak] < near_peak)
            ++peak;
          // Within one sample of the start: a step.
          result.duration = peak <= first + 1
                              ? 0.
                              : crossing(peak - 1, peak, near_peak) - start;
        }
      return result;
    }



    template <int dim>
    double
    BoundaryConditions<dim>::initial_velocity(const dealii::Point<dim> &x,
                                              const unsigned int        d) const
    {
      return initial_velocity_function->value(x, d);
    }



#define INSTANTIATE(dim) template class BoundaryConditions<dim>;
    SPALL_INSTANTIATE(INSTANTIATE)
#undef INSTANTIATE
  } // namespace Constraints
} // namespace Spall
