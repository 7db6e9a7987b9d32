#include <deal.II/base/parameter_handler.h>

#include <spall/base/input_error.h>
#include <spall/material/elastic_constants.h>

#include <sstream>
#include <string>

namespace Spall
{
  namespace Material
  {
    void
    ElasticConstants::declare_parameters(dealii::ParameterHandler &prm)
    {
      prm.declare_entry("Density",
                        "2400",
                        dealii::Patterns::Double(0.),
                        "Mass density in the reference configuration; must "
                        "be > 0. Units: kg/m^3.");
      prm.declare_entry("Young's modulus",
                        "30e9",
                        dealii::Patterns::Double(0.),
                        "Young's modulus (of the small-strain response); "
                        "must be > 0. Units: Pa.");
      prm.declare_entry("Poisson's ratio",
                        "0.2",
                        dealii::Patterns::Double(0., 0.5),
                        "Poisson's ratio (of the small-strain response), in "
                        "[0, 0.5): 0.5, the incompressible limit, would make "
                        "the bulk modulus and the wave speed infinite and the "
                        "stable time step zero. Dimensionless.");
    }



    void
    ElasticConstants::parse_parameters(dealii::ParameterHandler &prm)
    {
      density        = prm.get_double("Density");
      youngs_modulus = prm.get_double("Young's modulus");
      poissons_ratio = prm.get_double("Poisson's ratio");

      const auto refuse = [](const std::string &entry,
                             const double       value,
                             const std::string &requirement) {
        std::ostringstream message;
        message << entry << " = " << value << " is not allowed: " << requirement
                << ".";
        throw InputError(entry, message.str());
      };
      if (!(density > 0.))
        refuse("Density", density, "the density must be > 0 (kg/m^3)");
      if (!(youngs_modulus > 0.))
        refuse("Young's modulus",
               youngs_modulus,
               "Young's modulus must be > 0 (Pa)");
      if (!(poissons_ratio >= 0. && poissons_ratio < 0.5))
        refuse("Poisson's ratio",
               poissons_ratio,
               "Poisson's ratio must lie in [0, 0.5); 0.5 is the "
               "incompressible limit, where lambda and the wave speed are "
               "infinite");

      compute_lame_constants();
    }



    void
    ElasticConstants::check_plausibility(Warnings          &warnings,
                                         const std::string &density_entry,
                                         const std::string &youngs_entry,
                                         const std::string &poisson_entry) const
    {
      namespace R = ConcreteRange;
      const struct
      {
        const std::string &entry;
        double             value;
        const double      *range;
        const char        *unit;
      } checks[] = {{density_entry, density, R::density, "kg/m^3"},
                    {youngs_entry, youngs_modulus, R::youngs_modulus, "Pa"},
                    {poisson_entry, poissons_ratio, R::poissons_ratio, ""}};
      for (const auto &c : checks)
        check_usual_range(warnings,
                          c.entry,
                          c.value,
                          c.range[0],
                          c.range[1],
                          c.unit,
                          "concrete");
    }



    void
    ElasticConstants::compute_lame_constants()
    {
      mu     = youngs_modulus / (2. * (1. + poissons_ratio));
      lambda = youngs_modulus * poissons_ratio /
               ((1. + poissons_ratio) * (1. - 2. * poissons_ratio));
    }



    ElasticModel::ElasticModel(const ElasticConstants &elastic)
      : constants(elastic)
    {
      constants.compute_lame_constants();
    }



    void
    ElasticModel::declare_parameters(dealii::ParameterHandler &prm)
    {
      ElasticConstants::declare_parameters(prm);
    }



    void
    ElasticModel::parse_parameters(dealii::ParameterHandler &prm)
    {
      constants.parse_parameters(prm);
    }



    double
    ElasticModel::reference_density() const
    {
      return constants.density;
    }



    Warnings
    ElasticModel::plausibility_warnings() const
    {
      Warnings warnings;
      constants.check_plausibility(warnings,
                                   "Density",
                                   "Young's modulus",
                                   "Poisson's ratio");
      return warnings;
    }
  } // namespace Material
} // namespace Spall
