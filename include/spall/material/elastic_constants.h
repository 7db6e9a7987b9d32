#ifndef spall_material_elastic_constants_h
#define spall_material_elastic_constants_h

#include <spall/material/interface.h>

namespace Spall
{
  namespace Material
  {
    /**
     * Isotropic elastic constants as a model reads them from its parameter
     * subsection: "Density", "Young's modulus", "Poisson's ratio", and the
     * Lamé constants derived from them. Shared by the elastic models (and
     * meant for any isotropic model that starts from them).
     *
     * Invariants after parse_parameters(): density > 0, youngs_modulus > 0,
     * 0 <= poissons_ratio < 0.5, hence lambda >= 0 and mu > 0. A negative
     * Poisson's ratio is refused because the wave-speed bounds of the models
     * assume lambda >= 0; 0.5 (incompressible) makes lambda infinite.
     */
    struct ElasticConstants
    {
      /** Reference mass density. Units: kg/m^3. */
      double density = 2400.;
      /** Young's modulus. Units: Pa. */
      double youngs_modulus = 30.e9;
      /** Poisson's ratio. Dimensionless. */
      double poissons_ratio = 0.2;
      /** First Lamé constant; set by parse_parameters(). Units: Pa. */
      double lambda = 0.;
      /** Shear modulus; set by parse_parameters(). Units: Pa. */
      double mu = 0.;

      /**
       * Declare "Density", "Young's modulus" and "Poisson's ratio" in the
       * current subsection; the defaults are those of a normal-strength
       * concrete.
       */
      static void declare_parameters(dealii::ParameterHandler &prm);

      /**
       * Read the entries and compute lambda and mu. Throws InputError (a
       * std::runtime_error) for a value outside the range stated above; its
       * entry() and its message start with the entry name ("Density"),
       * which create_material_model() prefixes with the subsection path.
       */
      void parse_parameters(dealii::ParameterHandler &prm);

      /**
       * Set lambda and mu from youngs_modulus and poissons_ratio (without
       * checking them): mu = E / (2 (1 + nu)), lambda = E nu / ((1 + nu)
       * (1 - 2 nu)).
       */
      void compute_lame_constants();

      /**
       * Append the warnings of check_usual_range() for the three constants
       * against the ranges of concrete, naming the entries @p density_entry,
       * @p youngs_entry and @p poisson_entry.
       */
      void check_plausibility(Warnings          &warnings,
                              const std::string &density_entry,
                              const std::string &youngs_entry,
                              const std::string &poisson_entry) const;

      /** P-wave (constrained) modulus lambda + 2 mu. Units: Pa. */
      double
      p_wave_modulus() const
      {
        return lambda + 2. * mu;
      }
    };

    /**
     * Base of the models whose parameters are the ElasticConstants of their
     * subsection (linear elastic, neo-Hookean): it declares and reads the
     * constants, keeps them, and answers reference_density() from them. A
     * model with more entries (LinearElastic's "Kinematics") declares and
     * parses them after these.
     */
    class ElasticModel : public Interface
    {
    public:
      /**
       * Declare "Density", "Young's modulus" and "Poisson's ratio" in the
       * current subsection (ElasticConstants::declare_parameters()).
       */
      static void declare_parameters(dealii::ParameterHandler &prm);

      /** Read them (ElasticConstants::parse_parameters()). */
      void parse_parameters(dealii::ParameterHandler &prm) override;

      /** The density of the constants. Units: kg/m^3. */
      double reference_density() const override;

      /**
       * Density, Young's modulus and Poisson's ratio outside the usual
       * ranges of concrete (Material::ConcreteRange).
       */
      Warnings plausibility_warnings() const override;

      /** The elastic constants read from the parameters. */
      const ElasticConstants &
      elastic_constants() const
      {
        return constants;
      }

    protected:
      /** The constants' defaults, until parse_parameters(). */
      ElasticModel() = default;

      /**
       * The model with the density, Young's modulus and Poisson's ratio of
       * @p constants; lambda and mu are computed from them here. They are
       * not range-checked; the caller has checked them.
       */
      explicit ElasticModel(const ElasticConstants &constants);

      ElasticConstants constants;
    };
  } // namespace Material
} // namespace Spall

#endif
