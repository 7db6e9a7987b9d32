#ifndef spall_material_holmquist_johnson_cook_h
#define spall_material_holmquist_johnson_cook_h

#include <spall/material/interface.h>

#include <string>
#include <vector>

namespace Spall
{
  namespace Material
  {
    /**
     * The constants of the Holmquist-Johnson-Cook concrete model, with the
     * names and meaning of the LS-DYNA *MAT_111 card (SI units). The
     * equations they enter are in doc/material-hjc.md.
     */
    struct HJCConstants
    {
      /** Reference mass density. Units: kg/m^3. */
      double density = 0.;
      /** Shear modulus G. Units: Pa. */
      double shear_modulus = 0.;
      /** Normalised cohesive strength A. Dimensionless. */
      double A = 0.;
      /** Normalised pressure hardening coefficient B. Dimensionless. */
      double B = 0.;
      /** Pressure hardening exponent N. Dimensionless. */
      double N = 0.;
      /** Strain rate coefficient C. Dimensionless. */
      double C = 0.;
      /** Quasi-static uniaxial compressive strength fc. Units: Pa. */
      double fc = 0.;
      /** Maximum tensile hydrostatic pressure T. Units: Pa. */
      double T = 0.;
      /** Reference strain rate eps0. Units: 1/s. */
      double eps0 = 0.;
      /** Minimum plastic strain to fracture EFMIN. Dimensionless. */
      double EFMIN = 0.;
      /** Normalised maximum strength SFMAX. Dimensionless. */
      double SFMAX = 0.;
      /** Crushing pressure. Units: Pa. */
      double P_crush = 0.;
      /** Crushing volumetric strain. Dimensionless. */
      double mu_crush = 0.;
      /** Locking pressure. Units: Pa. */
      double P_lock = 0.;
      /**
       * Locking volumetric strain: the volumetric strain of the fully
       * compacted material at zero pressure, where the fully dense curve
       * K1 mubar + K2 mubar^2 + K3 mubar^3 starts (mubar = 0).
       * Dimensionless.
       */
      double mu_lock = 0.;
      /** Damage constant D1. Dimensionless. */
      double D1 = 0.;
      /** Damage exponent D2. Dimensionless. */
      double D2 = 0.;
      /** Fully dense pressure constants. Units: Pa. */
      double K1 = 0., K2 = 0., K3 = 0.;

      /**
       * Preset "hanchak 48 MPa": exactly the constants of
       * data/hjc_48MPa.csv (Holmquist, Johnson & Cook 1993).
       */
      static HJCConstants hanchak_48MPa();

      /**
       * Preset "hanchak 140 MPa", derived from hanchak_48MPa() by the
       * calibration of doc/material-hjc.md §6: fc = 140 MPa; A, B, N, C,
       * SFMAX, eps0, EFMIN, D1, D2, Plock, mulock, K1, K2, K3 and the density
       * kept; E = 21.5 GPa (fc / 10 MPa)^(1/3) and nu = 0.2 (fib Model Code
       * 2010, eq. 5.1-21) give G and K; T = 2.12 MPa ln(1 + fc / 10 MPa)
       * (fib MC2010, eq. 5.1-3b); Pcrush = fc / 3; mucrush = Pcrush / K.
       */
      static HJCConstants hanchak_140MPa();
    };

    /**
     * The Holmquist-Johnson-Cook (HJC) concrete model as in LS-DYNA
     * *MAT_111, model "holmquist johnson cook" (doc/design.md §7). Parameters
     * in subsection "Material/Holmquist johnson cook"; doc/material-hjc.md has
     * every equation and where it departs from LS-DYNA.
     *
     * - Pressure P (compression positive) from the volumetric strain
     *   mu = 1/J - 1 by the three-region equation of state (effect
     *   "pressure function"; off: P = K mu with K = Pcrush / mucrush), with
     *   the history maximum mu_max for unloading.
     * - Deviatoric stress by a hypoelastic update in the frame of the polar
     *   rotation R of F (so superposed rigid rotations rotate the stress
     *   exactly), limited by radial return to the strength
     *   sigma_y = fc min(SFMAX, [A (1 - D) + B P*^N] (1 + C ln eps_dot*)),
     *   and the pressure limited in tension by -T (1 - D) (effect "damage";
     *   "rate effect" adds the C term).
     * - Damage D = sum (d eps_p + d mu_p) / max(EFMIN, D1 (P* + T*)^D2),
     *   never decreasing.
     *
     * With no effect on, the response is linear elastic with K and G and
     * the model has no state. The state (point-major doubles) holds, in
     * this order and only for the effects that are on: "mu max" (pressure
     * function), then "damage", "plastic strain" and the six components of
     * the deviatoric stress in the rotated frame, R^T s R (damage).
     */
    class HolmquistJohnsonCook : public Interface
    {
    public:
      /** Declare the entries of subsection "Material/Holmquist johnson cook".
       */
      static void declare_parameters(dealii::ParameterHandler &prm);

      /**
       * Read the preset and the entries that override it, check every
       * constant (std::runtime_error of type InputError naming the entry).
       */
      void parse_parameters(dealii::ParameterHandler &prm) override;

      double reference_density() const override;

      unsigned int n_state_variables() const override;

      std::vector<std::string> state_variable_names() const override;

      void initialize_state(double *state) const override;

      /**
       * Throws std::runtime_error for an inverted point (det F <= 0).
       */
      void update(const PointBatch &batch) const override;

      /**
       * An upper bound of the reference-configuration wave speed:
       * rho0 c^2 = [(K_max + 4/3 G) max(1, J) + 2 |s| + max(0, -P)] / c_min,
       * K_max the largest tangent bulk modulus the point has reached (the
       * elastic modulus, the unloading modulus of the transition region,
       * or K1 and the fully dense tangent beyond lock), c_min a lower bound
       * of the smallest eigenvalue of C = F^T F. Exactly
       * sqrt((K + 4/3 G) / rho0) for the virgin material at F = I.
       */
      double wave_speed(const Tensor2 &F, const double *state) const override;

      /** "damage", "rate effect", "pressure function". */
      std::vector<std::string> supported_effects() const override;

      /**
       * Density, shear modulus, compressive strength fc and tensile
       * strength T outside the usual ranges of concrete
       * (Material::ConcreteRange).
       */
      Warnings plausibility_warnings() const override;

      /**
       * Remember which effects are on; this fixes the state layout. Throws
       * std::runtime_error if "rate effect" is on without "damage": the rate
       * term scales the strength, which only exists with damage on.
       */
      void set_effects(const Effects &effects) override;

      /** The constants in use (after parse_parameters()). */
      const HJCConstants &
      constants() const
      {
        return c;
      }

      /** Elastic bulk modulus Pcrush / mucrush. Units: Pa. */
      double
      elastic_bulk_modulus() const
      {
        return K_elastic;
      }

      /**
       * Volumetric strain at which the transition line from (mucrush,
       * Pcrush) reaches Plock on the fully dense curve: mulock + (1 +
       * mulock) mubar_lock with K1 mubar_lock + K2 mubar_lock^2 + K3
       * mubar_lock^3 = Plock. Dimensionless.
       */
      double
      lock_volumetric_strain() const
      {
        return mu_plock;
      }

      /**
       * Equation of state: pressure at volumetric strain @p mu after the
       * history maximum @p mu_max >= mu (without the tension limit).
       * Units: Pa.
       */
      double pressure(double mu, double mu_max) const;

    private:
      /** Index of "mu max" etc. in a point's state; no_entry if absent. */
      static constexpr unsigned int no_entry = static_cast<unsigned int>(-1);

      HJCConstants c;

      bool damage_on   = false;
      bool rate_on     = false;
      bool pressure_on = false;

      unsigned int n_state    = 0;
      unsigned int i_mu_max   = no_entry;
      unsigned int i_damage   = no_entry;
      unsigned int i_eps_p    = no_entry;
      unsigned int i_deviator = no_entry;

      // Derived in parse_parameters().
      double K_elastic          = 0.;
      double K_transition       = 0.;
      double mu_plock           = 0.;
      double compaction_at_lock = 0.;

      /** Unloading bulk modulus after reaching mu_max. Units: Pa. */
      double unloading_modulus(double mu_max) const;

      /** Permanent (plastic) volumetric strain after reaching mu_max. */
      double compaction(double mu_max) const;

      /** Largest tangent bulk modulus reached up to mu_max. Units: Pa. */
      double max_tangent_modulus(double mu_max) const;
    };
  } // namespace Material
} // namespace Spall

#endif
