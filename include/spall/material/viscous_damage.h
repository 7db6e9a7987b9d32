#ifndef spall_material_viscous_damage_h
#define spall_material_viscous_damage_h

#include <spall/material/interface.h>
#include <spall/material/linear_elastic.h>

#include <array>
#include <string>
#include <vector>

namespace Spall
{
  namespace Material
  {
    /**
     * The viscous damage model of the seed paper (§3, after Rabczuk et al.)
     * with the plasticity removed, model "viscous damage", parameters in
     * subsection "Material/Viscous damage". The equations, their units and
     * every interpretation are in doc/material-viscous-damage.md; in short:
     *
     * - Strain: corotational, F = R U, eps = U - I (as LinearElastic), so a
     *   rigid rotation of a damaged point rotates its stress and changes
     *   nothing else. The stress S computed from eps is rotated back,
     *   P = R S (first Piola-Kirchhoff, as LinearElastic's corotational
     *   law).
     * - Stress: S = (1 - D) 2 mu dev(eps) + k_v K tr(eps) I, the seed's
     *   sigma = (1 - D) gamma C : eps, where the pressure function gamma
     *   makes k_v = 1 under volumetric compression (tr eps < 0: crushed
     *   concrete still carries pressure) and k_v = 1 - D otherwise.
     * - Damage surface (seed eq. 10): kappa = [b + sqrt(b^2 + 4 c1 J2)] / 2,
     *   b = c2 sqrt(J2) + c3 eps_max + c4 I1 of eps; kappa_max its history
     *   maximum.
     * - Static damage (seed eq. 11), "Softening law":
     *   "exponential stress" (default): 1 - D_S = (e0/kappa_max)
     *   exp(-((kappa_max - e0)/e_d)^g); "seed": 1 - D_S =
     *   exp(-((kappa_max - e0)/e_d)^g); D_S = 0 for kappa_max < e0.
     * - Rate effect (seed eq. 12 with an exponential kernel):
     *   dq/dt = dD_S/dt - q/t_c, D_D = -q, integrated exactly over a step
     *   with dD_S/dt constant in it.
     * - D = D_S + D_D, kept as a history maximum and clamped to
     *   [0, 1 - residual_stiffness].
     * - Crack band: e_d is computed per point from the fracture energy G_f
     *   and the point's characteristic length h so that a uniaxial tension
     *   test dissipates G_f / h per unit volume; h >= 2 E G_f / ft^2 (snap
     *   back) is refused.
     *
     * Effects (set_effects()): "damage" switches the model from linear
     * elastic (identical to LinearElastic with corotational kinematics, no
     * state) to damaging; "rate effect" adds the delay q; "pressure function"
     * keeps the compressive volumetric response undamaged. The last two need
     * damage and are refused without it.
     *
     * State per point: none with damage off; {kappa_max, D, w_d} with damage
     * on; {kappa_max, D, q, w_d} with the rate effect too. w_d is the energy
     * dissipated per unit volume, the sum over the steps of
     * (Y_n + Y_{n+1})/2 (D_{n+1} - D_n) with the energy release rate
     * Y = -d psi/dD of psi = 1/2 eps : S (1/2 eps : C : eps without the
     * pressure function).
     */
    class ViscousDamage : public Interface
    {
    public:
      /** The numeric parameters of the model (everything a preset sets). */
      struct Parameters
      {
        /** Reference mass density. Units: kg/m^3. */
        double density = 0.;
        /** Young's modulus. Units: Pa. */
        double youngs_modulus = 0.;
        /** Poisson's ratio. Dimensionless. */
        double poissons_ratio = 0.;
        /** Uniaxial tensile strength ft; sets e0. Units: Pa. */
        double tensile_strength = 0.;
        /** Mode I fracture energy G_f. Units: J/m^2. */
        double fracture_energy = 0.;
        /** c1..c4 of the damage surface. Dimensionless. */
        std::array<double, 4> c{{0., 0., 0., 0.}};
        /** Exponent g of the static damage law. Dimensionless. */
        double g = 0.;
        /** Relaxation time t_c of the damage delay. Units: s. */
        double t_c = 0.;
      };

      /** The two static damage laws (entry "Softening law"). */
      enum class SofteningLaw
      {
        /** 1 - D_S = (e0/kappa) exp(-((kappa - e0)/e_d)^g). */
        exponential_stress,
        /** 1 - D_S = exp(-((kappa - e0)/e_d)^g), the seed's eq. 11. */
        seed
      };

      /** The presets of entry "Preset". */
      enum class Preset
      {
        none,
        hanchak_48MPa,
        hanchak_140MPa
      };

      /**
       * The largest damage: D <= 1 - residual_stiffness. A fully damaged
       * point keeps this fraction of its stiffness so that its stress
       * (whose principal direction orients a crack, doc/design.md §9) never
       * vanishes identically.
       */
      static constexpr double residual_stiffness = 1e-6;

      /**
       * Declare the entries of subsection "Material/Viscous damage". Every
       * numeric entry defaults to the empty string, meaning "take the value
       * of the Preset"; with Preset = none every one of them except
       * "Reference element size" must be set.
       */
      static void declare_parameters(dealii::ParameterHandler &prm);

      /**
       * The parameters of @p preset, derived from the compressive strength
       * fc (48 or 140 MPa) through the relations cited in
       * doc/material-viscous-damage.md. Throws std::invalid_argument for
       * Preset::none.
       */
      static Parameters preset_parameters(Preset preset);

      /**
       * Read the entries. Throws InputError whose entry and message start
       * with the entry name ("t_c: must be > 0, got 0"); for the rate effect
       * or the pressure function without damage, a std::runtime_error
       * naming the Effects entry.
       */
      void parse_parameters(dealii::ParameterHandler &prm) override;

      /** Called before parse_parameters(). */
      void set_effects(const Effects &effects) override;

      /** "damage", "rate effect", "pressure function". */
      std::vector<std::string> supported_effects() const override;

      /**
       * Density, Young's modulus, Poisson's ratio and the tensile strength
       * outside the usual ranges of concrete (Material::ConcreteRange).
       */
      Warnings plausibility_warnings() const override;

      double reference_density() const override;

      /**
       * 0, 3 or 4 (see the class documentation), one more where the
       * tensile strength varies per point.
       */
      unsigned int n_state_variables() const override;

      /** "Tensile strength", with damage on. */
      std::vector<std::string> point_parameters() const override;

      /**
       * The tensile strength per point (the last state variable, "tensile
       * strength", Pa): e0 and the softening strain of each point follow
       * its own strength. Throws InputError for any other name, or with
       * damage off (the strength would change nothing).
       */
      unsigned int vary_per_point(const std::string &name) override;

      /**
       * "damage strain" (kappa_max), "damage" (D), "damage delay" (q),
       * "dissipated energy" (w_d, J/m^3).
       */
      std::vector<std::string> state_variable_names() const override;

      /** The last state variable, w_d; -1 with damage off. */
      int dissipated_energy_index() const override;

      /** All zero (undamaged), the per-point strength that of the scene. */
      void initialize_state(double *state) const override;

      /**
       * Update state and stress. Throws std::runtime_error for det F <= 0,
       * and, once a point starts to damage, for a characteristic length at
       * or beyond the snap-back limit or for none at all (no
       * PointBatch::characteristic_length and no "Reference element size").
       */
      void update(const PointBatch &batch) const override;

      /**
       * The undamaged p-wave speed sqrt((lambda + 2 mu)/rho), which bounds
       * the wave speed of every damaged state (damage lowers the secant
       * moduli, the pressure function restores at most the bulk modulus).
       * Under a volumetric stretch beyond what concrete survives
       * (lambda tr(U - I) > 2 mu, i.e. tr(U - I) > 3 for nu = 0.2) the
       * corotational law stiffens and a coarser bound of LinearElastic's
       * kind is returned instead. Throws for det F <= 0.
       */
      double wave_speed(const Tensor2 &F, const double *state) const override;

      /**
       * kappa(eps)/e0 of the corotational strain of @p F: 1 where a virgin
       * point starts to damage (whether or not damage is on), with the
       * scene's tensile strength.
       */
      double strength_ratio(const Tensor2 &F) const override;

      /** The parameters as read (preset values with overrides). */
      const Parameters &
      parameters() const
      {
        return params;
      }

      /** The static damage law read from "Softening law". */
      SofteningLaw
      softening_law() const
      {
        return law;
      }

      /**
       * Equivalent damage strain kappa of the (symmetric) small strain
       * @p eps: the root of the damage surface, seed eq. 10.
       */
      double equivalent_strain(const Tensor2 &eps) const;

      /**
       * Damage threshold e0 = kappa_t ft / E, where kappa_t is kappa of the
       * elastic uniaxial-tension strain (1, -nu, -nu) (= 1 for the presets).
       * Dimensionless (kappa is a strain).
       */
      double
      damage_threshold() const
      {
        return e0;
      }

      /**
       * Softening strain e_d (in kappa units) for characteristic length
       * @p h (m), from the crack band condition. Throws std::runtime_error
       * naming "Fracture energy" if h is at or beyond the snap-back limit
       * snap_back_length().
       */
      double softening_strain(double h) const;

      /** softening_strain() of a point whose tensile strength is @p ft. */
      double softening_strain(double h, double ft) const;

      /**
       * The largest admissible characteristic length 2 E G_f / ft^2 (twice
       * Hillerborg's characteristic length). Units: m.
       */
      double snap_back_length() const;

      /**
       * Uniaxial compressive stress at which damage starts (the onset of
       * the surface kappa = e0 under elastic uniaxial compression). Units:
       * Pa.
       */
      double compressive_onset_strength() const;

    private:
      /**
       * Energy release rate Y = -d psi/dD of the corotational strain @p eps
       * (trace @p theta): mu e : e + K theta^2 / 2, without the volumetric
       * part where the pressure function keeps it undamaged. Units: J/m^3.
       */
      double energy_release_rate(const Tensor2 &eps, double theta) const;

      /**
       * Static damage D_S for history kappa_max, softening strain e_d and
       * damage threshold @p threshold (e0, or a point's own).
       */
      double
      static_damage(double kappa_max, double e_d, double threshold) const;

      /** The state variables of damage, rate and dissipation: 0, 3 or 4. */
      unsigned int n_damage_variables() const;

      Parameters   params;
      SofteningLaw law = SofteningLaw::exponential_stress;

      /**
       * The same elastic constants, corotational: update() with damage off
       * is this model's update, so that the effects cost nothing when off.
       */
      LinearElastic elastic;

      bool damage_on   = false;
      bool rate_on     = false;
      bool pressure_on = false;

      /**
       * The index of the tensile strength among the state variables where
       * it varies per point (a random field, vary_per_point()), else -1.
       */
      int strength_index = -1;

      /** "Reference element size", if set. Units: m. */
      bool   has_reference_length = false;
      double reference_length     = 0.;

      // Derived in parse_parameters().
      double lambda  = 0.;
      double mu      = 0.;
      double bulk    = 0.;
      double e0      = 0.;
      double kappa_t = 1.;
      /** Gamma(1 + 1/g) and Gamma(2/g)/g, for the crack band energy. */
      double gamma_1 = 1.;
      double gamma_2 = 1.;
    };
  } // namespace Material
} // namespace Spall

#endif
