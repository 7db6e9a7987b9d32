#include <deal.II/base/numbers.h>
#include <deal.II/base/parameter_handler.h>

#include <spall/base/effects.h>
#include <spall/base/input_error.h>
#include <spall/material/kinematics.h>
#include <spall/material/linear_elastic.h>
#include <spall/material/viscous_damage.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <sstream>
#include <stdexcept>

namespace Spall
{
  namespace Material
  {
    namespace
    {
      constexpr char model_name[]   = "viscous damage";
      constexpr char entry_prefix[] = "Material/Viscous damage/";

      // Entry names, spelled once.
      constexpr char        preset_entry[]           = "Preset";
      constexpr char        law_entry[]              = "Softening law";
      constexpr char        density_entry[]          = "Density";
      constexpr char        youngs_entry[]           = "Young's modulus";
      constexpr char        poisson_entry[]          = "Poisson's ratio";
      constexpr char        tensile_entry[]          = "Tensile strength";
      constexpr char        fracture_entry[]         = "Fracture energy";
      constexpr char        g_entry[]                = "g";
      constexpr char        t_c_entry[]              = "t_c";
      constexpr char        reference_size_entry[]   = "Reference element size";
      constexpr const char *c_entries[4]             = {"c1", "c2", "c3", "c4"};
      constexpr char        preset_hanchak_48[]      = "hanchak 48 MPa";
      constexpr char        preset_hanchak_140[]     = "hanchak 140 MPa";
      constexpr char        law_exponential_stress[] = "exponential stress";
      constexpr char        law_seed[]               = "seed";

      /** @p text without leading and trailing white space. */
      std::string
      trimmed(const std::string &text)
      {
        const auto is_space = [](const char c) {
          return std::isspace(static_cast<unsigned char>(c)) != 0;
        };
        const auto begin = std::find_if_not(text.begin(), text.end(), is_space);
        const auto end =
          std::find_if_not(text.rbegin(), text.rend(), is_space).base();
        return begin < end ? std::string(begin, end) : std::string();
      }

      /**
       * The finite number that @p text spells out entirely, or an
       * InputError naming @p entry.
       */
      double
      checked_double(const std::string &entry, const std::string &text)
      {
        const char  *begin = text.c_str();
        char        *end   = nullptr;
        const double value = std::strtod(begin, &end);
        if (end == begin || *end != '\0' || !std::isfinite(value))
          throw InputError(entry,
                           entry + ": expected a finite number, got '" + text +
                             "'");
        return value;
      }

      [[noreturn]] void
      refuse(const std::string &entry,
             const std::string &requirement,
             const double       value)
      {
        std::ostringstream message;
        message << entry << ": must be " << requirement << ", got " << value;
        throw InputError(entry, message.str());
      }

      /** eps = sym(R^T F) - I, the corotational strain of F = R U. */
      Tensor2
      corotational_strain(const Tensor2 &F, const Tensor2 &R)
      {
        const Tensor2 U = dealii::transpose(R) * F;
        Tensor2       e;
        for (unsigned int i = 0; i < 3; ++i)
          for (unsigned int j = 0; j < 3; ++j)
            e[i][j] = 0.5 * (U[i][j] + U[j][i]) - (i == j ? 1. : 0.);
        return e;
      }



      /**
       * Largest eigenvalue of the symmetric deviator s (entries d.., second
       * invariant J2), accurate to round-off also when it is a double root
       * (uniaxial compression: equal lateral strains). The trigonometric
       * solution s_k = 2 sqrt(J2/3) cos(alpha - 2 pi k/3), cos(3 alpha) =
       * (3 sqrt(3)/2) J3/J2^(3/2), loses half the digits of the eigenvalue
       * that is close to another one (acos near -1); so, after Scherzinger
       * and Dohrmann (2008), only the most distinct eigenvalue is taken from
       * it, and the other two from the 2x2 projection of s onto the plane
       * normal to the eigenvector of the distinct one.
       */
      double
      largest_eigenvalue(const double d00,
                         const double d11,
                         const double d22,
                         const double d01,
                         const double d02,
                         const double d12,
                         const double J2)
      {
        // Below, the deviator is zero to round-off of any strain > 1e-20.
        if (!(J2 > 1e-40))
          return 0.;
        const double J3 = d00 * (d11 * d22 - d12 * d12) -
                          d01 * (d01 * d22 - d12 * d02) +
                          d02 * (d01 * d12 - d11 * d02);
        const double c =
          std::clamp(1.5 * std::sqrt(3.) * J3 / (J2 * std::sqrt(J2)), -1., 1.);
        const double alpha  = std::acos(c) / 3.;
        const double radius = 2. * std::sqrt(J2 / 3.);
        // alpha < pi/6: the largest eigenvalue is the distinct one, and
        // cos is flat where acos is ill-conditioned (alpha -> 0).
        if (alpha < dealii::numbers::PI / 6.)
          return radius * std::cos(alpha);

        // The smallest is the distinct one.
        const double eta =
          radius * std::cos(alpha + 2. * dealii::numbers::PI / 3.);
        using Vector         = dealii::Tensor<1, 3>;
        const Vector rows[3] = {Vector({d00 - eta, d01, d02}),
                                Vector({d01, d11 - eta, d12}),
                                Vector({d02, d12, d22 - eta})};
        // Its eigenvector: the longest cross product of two rows of s - eta I
        // (rank 2).
        Vector v          = dealii::cross_product_3d(rows[0], rows[1]);
        double v_norm_sqr = v.norm_square();
        for (const auto &[i, j] : {std::pair<int, int>{0, 2}, {1, 2}})
          {
            const Vector w = dealii::cross_product_3d(rows[i], rows[j]);
            if (w.norm_square() > v_norm_sqr)
              v = w, v_norm_sqr = w.norm_square();
          }
        v /= std::sqrt(v_norm_sqr);
        // An orthonormal basis u1, u2 of the plane normal to v.
        unsigned int k = 0;
        for (unsigned int d = 1; d < 3; ++d)
          if (std::abs(v[d]) < std::abs(v[k]))
            k = d;
        Vector axis;
        axis[k]   = 1.;
        Vector u1 = dealii::cross_product_3d(v, axis);
        u1 /= u1.norm();
        const Vector u2      = dealii::cross_product_3d(v, u1);
        const auto   s_times = [&](const Vector &u) {
          return Vector({d00 * u[0] + d01 * u[1] + d02 * u[2],
                         d01 * u[0] + d11 * u[1] + d12 * u[2],
                         d02 * u[0] + d12 * u[1] + d22 * u[2]});
        };
        const Vector su1 = s_times(u1);
        const double a11 = u1 * su1, a12 = u2 * su1, a22 = u2 * s_times(u2);
        return 0.5 * (a11 + a22) +
               std::sqrt(0.25 * (a11 - a22) * (a11 - a22) + a12 * a12);
      }

      /**
       * Hsieh-Ting-Chen criterion in stress form,
       * A J2/fc^2 + B sqrt(J2)/fc + C sigma_max/fc + D I1/fc = 1
       * (doc/design.md §7): A, B, D as given there; C is re-solved per concrete
       * so that uniaxial tension fails at ft (the given C = 9.1412 fixes
       * ft/fc = 0.1).
       */
      constexpr double htc_A = 2.0108;
      constexpr double htc_B = 0.9714;
      constexpr double htc_D = 0.2312;

      /**
       * Preset for a concrete of mean (measured) cylinder strength @p fc,
       * after the CEB-FIP Model Code 1990 relations; see
       * doc/material-viscous-damage.md for the derivation and citations.
       */
      ViscousDamage::Parameters
      hanchak_parameters(const double fc)
      {
        // CEB-FIP MC 1990, §2.1: reference strengths and the 8 MPa margin
        // between mean and characteristic strength.
        constexpr double f_cm0   = 10e6;   // Pa
        constexpr double f_ck0   = 10e6;   // Pa
        constexpr double delta_f = 8e6;    // Pa, fck = fcm - delta_f
        constexpr double E_c0    = 21.5e9; // Pa, E_ci = E_c0 (fcm/fcm0)^(1/3)
        constexpr double f_ctk0m =
          1.40e6; // Pa, fctm = f_ctk0m (fck/fck0)^(2/3)
        // G_F = G_F0 (fcm/fcm0)^0.7 with G_F0 = 30 J/m^2 for a maximum
        // aggregate size of 16 mm (assumed, see the doc).
        constexpr double G_F0  = 30.;   // J/m^2
        constexpr double d_max = 0.016; // m
        constexpr double nu    = 0.2;   // MC 1990 §2.1.4.3
        constexpr double rho   = 2440.; // kg/m^3, data/hjc_48MPa.csv

        ViscousDamage::Parameters p;
        p.density        = rho;
        p.poissons_ratio = nu;
        p.youngs_modulus = E_c0 * std::cbrt(fc / f_cm0);
        p.tensile_strength =
          f_ctk0m * std::pow((fc - delta_f) / f_ck0, 2. / 3.);
        p.fracture_energy = G_F0 * std::pow(fc / f_cm0, 0.7);

        // Strain form of the HTC surface with kappa normalised to the axial
        // strain of uniaxial tension: sigma_max = 2 mu eps_max + lambda I1,
        // I1(sigma) = 3 K I1(eps), sqrt(J2(sigma)) = 2 mu sqrt(J2(eps)), and
        // the surface kappa = e0 = ft/E passes through uniaxial tension at ft
        // and (to the 1e-4 by which A/3 + B/sqrt(3) - D differs from 1)
        // through uniaxial compression at fc.
        const double r = p.tensile_strength / fc;
        const double htc_C =
          (1. - htc_A * r * r / 3. - htc_B * r / std::sqrt(3.)) / r - htc_D;
        p.c[0] = r * r * htc_A / ((1. + nu) * (1. + nu));
        p.c[1] = r * htc_B / (1. + nu);
        p.c[2] = r * htc_C / (1. + nu);
        p.c[3] = r * (htc_C * nu / ((1. + nu) * (1. - 2. * nu)) +
                      htc_D / (1. - 2. * nu));

        // The classical exponential (seed: "a classical exponential
        // function").
        p.g = 1.;

        // The delay bounds the damage rate by 1/t_c. Take t_c as the time a
        // crack running at the Rayleigh speed (the limiting speed of a mode
        // I crack) needs to cross the largest aggregate, the heterogeneity
        // that a material point must be larger than. Rayleigh speed after
        // Viktorov: c_R = c_s (0.862 + 1.14 nu) / (1 + nu).
        const double c_s = std::sqrt(p.youngs_modulus / (2. * (1. + nu) * rho));
        const double c_R = c_s * (0.862 + 1.14 * nu) / (1. + nu);
        p.t_c            = d_max / c_R;
        return p;
      }
    } // namespace



    void
    ViscousDamage::declare_parameters(dealii::ParameterHandler &prm)
    {
      prm.declare_entry(
        preset_entry,
        "none",
        dealii::Patterns::Selection(std::string("none|") + preset_hanchak_48 +
                                    "|" + preset_hanchak_140),
        "A calibrated parameter set: the concretes of the Hanchak et al. "
        "(1992) slabs, derived from their compressive strength through the "
        "CEB-FIP Model Code 1990 (see doc/material-viscous-damage.md). Every "
        "numeric entry left empty takes the preset's value; an entry given a "
        "value overrides it. With 'none', every numeric entry except "
        "'Reference element size' must be set.");
      prm.declare_entry(
        law_entry,
        law_exponential_stress,
        dealii::Patterns::Selection(std::string(law_exponential_stress) + "|" +
                                    law_seed),
        "Static damage law, x = (kappa_max - e0)/e_d. 'exponential stress': "
        "1 - D_S = (e0/kappa_max) exp(-x^g), the stress falls from the "
        "strength ft at the damage threshold for any element size. 'seed': "
        "1 - D_S = exp(-x^g) (seed eq. 11); with the crack band scaling of "
        "e_d its uniaxial strength exceeds ft for element sizes below "
        "about 0.4 E G_f/ft^2 (see the doc).");

      const auto numeric = [&prm](const char *name, const std::string &help) {
        prm.declare_entry(name,
                          "",
                          dealii::Patterns::Anything(),
                          help + " Empty: the preset's value.");
      };
      numeric(density_entry,
              "Mass density in the reference configuration, > 0. Units: "
              "kg/m^3.");
      numeric(youngs_entry, "Young's modulus, > 0. Units: Pa.");
      numeric(poisson_entry, "Poisson's ratio, in (-1, 0.5). Dimensionless.");
      numeric(tensile_entry,
              "Uniaxial tensile strength ft, > 0: the damage threshold is "
              "e0 = kappa_t ft/E, kappa_t being kappa of the elastic "
              "uniaxial tension strain (1, -nu, -nu). Units: Pa.");
      numeric(fracture_entry,
              "Mode I fracture energy G_f, > 0. e_d is scaled with the "
              "characteristic length h so that uniaxial tension dissipates "
              "G_f per unit crack area; h must be below 2 E G_f/ft^2 (snap "
              "back). Units: J/m^2.");
      numeric(c_entries[0],
              "c1 of the damage surface F = c1 J2 + kappa (c2 sqrt(J2) + c3 "
              "eps_max + c4 I1) - kappa^2 (elastic strain invariants), >= 0. "
              "Dimensionless.");
      numeric(c_entries[1], "c2 of the damage surface. Dimensionless.");
      numeric(c_entries[2], "c3 of the damage surface. Dimensionless.");
      numeric(c_entries[3], "c4 of the damage surface. Dimensionless.");
      numeric(g_entry,
              "Exponent g of the static damage law, > 0. Dimensionless.");
      numeric(t_c_entry,
              "Relaxation time t_c of the damage delay (rate effect), > 0: "
              "dq/dt = dD_S/dt - q/t_c, D_D = -q. Units: s.");
      prm.declare_entry(
        reference_size_entry,
        "",
        dealii::Patterns::Anything(),
        "Characteristic length h used where the caller passes none (the "
        "solver passes each particle's size, so this is for single-point "
        "use); > 0 and below the snap-back limit 2 E G_f/ft^2. Empty: not "
        "set, and a point that starts to damage without a characteristic "
        "length is an error. Not part of a preset. Units: m.");
    }



    ViscousDamage::Parameters
    ViscousDamage::preset_parameters(const Preset preset)
    {
      switch (preset)
        {
          case Preset::hanchak_48MPa:
            return hanchak_parameters(48e6);
          case Preset::hanchak_140MPa:
            return hanchak_parameters(140e6);
          case Preset::none:
            break;
        }
      throw std::invalid_argument(
        "ViscousDamage::preset_parameters: Preset::none has no parameters.");
    }



    void
    ViscousDamage::set_effects(const Effects &effects)
    {
      damage_on   = effects.damage;
      rate_on     = effects.rate_effect;
      pressure_on = effects.pressure_function;
    }



    std::vector<std::string>
    ViscousDamage::supported_effects() const
    {
      return {EffectName::damage,
              EffectName::rate_effect,
              EffectName::pressure_function};
    }



    Warnings
    ViscousDamage::plausibility_warnings() const
    {
      ElasticConstants elastic;
      elastic.density        = params.density;
      elastic.youngs_modulus = params.youngs_modulus;
      elastic.poissons_ratio = params.poissons_ratio;
      Warnings warnings;
      elastic.check_plausibility(warnings,
                                 density_entry,
                                 youngs_entry,
                                 poisson_entry);
      check_usual_range(warnings,
                        tensile_entry,
                        params.tensile_strength,
                        ConcreteRange::tensile_strength[0],
                        ConcreteRange::tensile_strength[1],
                        "Pa",
                        "concrete");
      return warnings;
    }



    void
    ViscousDamage::parse_parameters(dealii::ParameterHandler &prm)
    {
      // Both act on damage; without it they would silently do nothing.
      for (const auto &[on, name] :
           {std::pair<bool, const char *>{rate_on, EffectName::rate_effect},
            {pressure_on, EffectName::pressure_function}})
        if (on && !damage_on)
          throw std::runtime_error(
            "Effects/" + Effects::entry_name(name) +
            " = true requires Effects/Damage = true: the " + name +
            " of model '" + model_name + "' acts on the damage, which is off.");

      const std::string preset_name = prm.get(preset_entry);
      const Preset      preset =
        preset_name == preset_hanchak_48    ? Preset::hanchak_48MPa
             : preset_name == preset_hanchak_140 ? Preset::hanchak_140MPa
                                                 : Preset::none;
      law = prm.get(law_entry) == law_seed ? SofteningLaw::seed
                                           : SofteningLaw::exponential_stress;

      const Parameters base =
        preset == Preset::none ? Parameters() : preset_parameters(preset);
      Parameters               p = base;
      std::vector<std::string> missing;
      const auto               read = [&](const char *entry, double &value) {
        const std::string text = trimmed(prm.get(entry));
        if (!text.empty())
          value = checked_double(entry, text);
        else if (preset == Preset::none)
          missing.emplace_back(entry);
      };
      read(density_entry, p.density);
      read(youngs_entry, p.youngs_modulus);
      read(poisson_entry, p.poissons_ratio);
      read(tensile_entry, p.tensile_strength);
      read(fracture_entry, p.fracture_energy);
      for (unsigned int i = 0; i < 4; ++i)
        read(c_entries[i], p.c[i]);
      read(g_entry, p.g);
      read(t_c_entry, p.t_c);
      if (!missing.empty())
        {
          std::string list;
          for (const std::string &name : missing)
            list += (list.empty() ? "'" : ", '") + name + "'";
          throw InputError(preset_entry,
                           std::string(preset_entry) +
                             ": with 'none' every numeric entry must be set; "
                             "missing: " +
                             list);
        }

      if (!(p.density > 0.))
        refuse(density_entry, "> 0 (kg/m^3)", p.density);
      if (!(p.youngs_modulus > 0.))
        refuse(youngs_entry, "> 0 (Pa)", p.youngs_modulus);
      if (!(p.poissons_ratio > -1. && p.poissons_ratio < 0.5))
        refuse(poisson_entry,
               "in (-1, 0.5) (0.5 would make the bulk modulus and the wave "
               "speed infinite)",
               p.poissons_ratio);
      if (!(p.tensile_strength > 0.))
        refuse(tensile_entry, "> 0 (Pa)", p.tensile_strength);
      if (!(p.fracture_energy > 0.))
        refuse(fracture_entry, "> 0 (J/m^2)", p.fracture_energy);
      if (!(p.c[0] >= 0.))
        refuse(c_entries[0],
               ">= 0 (kappa would be complex under pure shear)",
               p.c[0]);
      if (!(p.g > 0.))
        refuse(g_entry, "> 0", p.g);
      if (!(p.t_c > 0.))
        refuse(t_c_entry, "> 0 (s)", p.t_c);
      params = p;

      const double     E  = p.youngs_modulus;
      const double     nu = p.poissons_ratio;
      ElasticConstants constants;
      constants.density        = p.density;
      constants.youngs_modulus = E;
      constants.poissons_ratio = nu;
      constants.compute_lame_constants();
      mu     = constants.mu;
      lambda = constants.lambda;
      bulk   = E / (3. * (1. - 2. * nu));
      elastic =
        LinearElastic(constants, LinearElastic::Kinematics::corotational);

      // kappa is homogeneous of degree one in the strain, so the threshold
      // follows from kappa of the unit uniaxial-tension strain.
      Tensor2 unit_tension;
      unit_tension[0][0] = 1.;
      unit_tension[1][1] = unit_tension[2][2] = -nu;
      kappa_t                                 = equivalent_strain(unit_tension);
      if (!(kappa_t > 0.))
        throw InputError(c_entries[0],
                         "c1: c1..c4 give kappa = " + std::to_string(kappa_t) +
                           " <= 0 under uniaxial tension, so the material "
                           "could never damage in tension.");
      e0 = kappa_t * p.tensile_strength / E;
      if (!(compressive_onset_strength() > 0.))
        throw InputError(c_entries[0],
                         "c1: c1..c4 give no damage under uniaxial "
                         "compression (kappa <= 0).");

      gamma_1 = std::tgamma(1. + 1. / p.g);
      gamma_2 = std::tgamma(2. / p.g) / p.g;

      const std::string reference = trimmed(prm.get(reference_size_entry));
      has_reference_length        = !reference.empty();
      if (has_reference_length)
        {
          reference_length = checked_double(reference_size_entry, reference);
          if (!(reference_length > 0.))
            refuse(reference_size_entry, "> 0 (m)", reference_length);
          if (damage_on && !(reference_length < snap_back_length()))
            {
              std::ostringstream message;
              message << reference_size_entry << ": must be below the snap-"
                      << "back limit 2 E G_f/ft^2 = " << snap_back_length()
                      << " m, got " << reference_length;
              throw InputError(reference_size_entry, message.str());
            }
        }
    }



    double
    ViscousDamage::reference_density() const
    {
      return params.density;
    }



    unsigned int
    ViscousDamage::n_damage_variables() const
    {
      return damage_on ? (rate_on ? 4 : 3) : 0;
    }



    unsigned int
    ViscousDamage::n_state_variables() const
    {
      return n_damage_variables() + (strength_index >= 0 ? 1 : 0);
    }



    int
    ViscousDamage::dissipated_energy_index() const
    {
      return damage_on ? static_cast<int>(n_damage_variables()) - 1 : -1;
    }



    std::vector<std::string>
    ViscousDamage::point_parameters() const
    {
      if (!damage_on)
        return {};
      return {tensile_entry};
    }



    unsigned int
    ViscousDamage::vary_per_point(const std::string &name)
    {
      if (name != tensile_entry)
        throw InputError(name,
                         std::string("the ") + model_name +
                           " model takes only '" + tensile_entry +
                           "' per point");
      if (!damage_on)
        throw InputError(name,
                         "with Effects/Damage = false the tensile strength "
                         "changes nothing, so a random field of it would "
                         "not either; turn damage on");
      strength_index = n_damage_variables();
      return strength_index;
    }



    std::vector<std::string>
    ViscousDamage::state_variable_names() const
    {
      std::vector<std::string> names;
      if (damage_on)
        names = {"damage strain", "damage"};
      if (rate_on)
        names.emplace_back("damage delay");
      if (damage_on)
        names.emplace_back("dissipated energy");
      if (strength_index >= 0)
        names.emplace_back("tensile strength");
      return names;
    }



    void
    ViscousDamage::initialize_state(double *state) const
    {
      std::fill(state, state + n_state_variables(), 0.);
      if (strength_index >= 0)
        state[strength_index] = params.tensile_strength;
    }



    double
    ViscousDamage::equivalent_strain(const Tensor2 &eps) const
    {
      const double theta = eps[0][0] + eps[1][1] + eps[2][2];
      const double m     = theta / 3.;
      const double d00 = eps[0][0] - m, d11 = eps[1][1] - m,
                   d22 = eps[2][2] - m;
      const double d01 = 0.5 * (eps[0][1] + eps[1][0]);
      const double d02 = 0.5 * (eps[0][2] + eps[2][0]);
      const double d12 = 0.5 * (eps[1][2] + eps[2][1]);
      const double J2  = 0.5 * (d00 * d00 + d11 * d11 + d22 * d22) + d01 * d01 +
                        d02 * d02 + d12 * d12;

      const double s_max = largest_eigenvalue(d00, d11, d22, d01, d02, d12, J2);
      const double eps_max = m + s_max;

      const double sqrt_J2 = std::sqrt(J2);
      const double b =
        params.c[1] * sqrt_J2 + params.c[2] * eps_max + params.c[3] * theta;
      const double a    = params.c[0] * J2;
      const double root = std::sqrt(b * b + 4. * a);
      // Avoid the cancellation of b + root for b < 0.
      return b >= 0. ? 0.5 * (b + root)
                     : (root > 0. ? 2. * a / (root - b) : 0.);
    }



    double
    ViscousDamage::strength_ratio(const Tensor2 &F) const
    {
      check_not_inverted(F, model_name, no_index);
      return equivalent_strain(corotational_strain(F, polar_rotation(F))) / e0;
    }



    double
    ViscousDamage::snap_back_length() const
    {
      const double ft = params.tensile_strength;
      return 2. * params.youngs_modulus * params.fracture_energy / (ft * ft);
    }



    double
    ViscousDamage::softening_strain(const double h) const
    {
      return softening_strain(h, params.tensile_strength);
    }



    double
    ViscousDamage::softening_strain(const double h, const double ft) const
    {
      // Uniaxial tension, in axial strain (kappa = kappa_t eps): the
      // energy per unit volume dissipated to complete failure is
      //   exponential stress: ft e0/2 + ft e_d Gamma(1 + 1/g),
      //   seed:               E [e0^2/2 + e0 e_d Gamma(1 + 1/g)
      //                           + e_d^2 Gamma(2/g)/g],
      // with e0 = ft/E here; it must equal G_f/h.
      const double E      = params.youngs_modulus;
      const double e0_eps = ft / E;
      const double excess = params.fracture_energy / h - 0.5 * ft * e0_eps;
      if (!(h > 0.) || !(excess > 0.))
        {
          std::ostringstream message;
          message << entry_prefix << fracture_entry
                  << ": the characteristic length h = " << h
                  << " m of a damaging point is at or beyond the snap-back "
                     "limit 2 E G_f/ft^2 = "
                  << 2. * E * params.fracture_energy / (ft * ft)
                  << " m: it cannot dissipate only G_f = "
                  << params.fracture_energy
                  << " J/m^2 (refine the discretisation).";
          throw std::runtime_error(message.str());
        }
      double e_d;
      if (law == SofteningLaw::exponential_stress)
        e_d = excess / (ft * gamma_1);
      else
        {
          // gamma_2 e_d^2 + e0 gamma_1 e_d - excess/E = 0, positive root in
          // the cancellation-free form.
          const double b = e0_eps * gamma_1;
          e_d            = 2. * (excess / E) /
                (b + std::sqrt(b * b + 4. * gamma_2 * excess / E));
        }
      return kappa_t * e_d;
    }



    double
    ViscousDamage::compressive_onset_strength() const
    {
      // Elastic strain of a unit uniaxial compressive stress.
      const double E  = params.youngs_modulus;
      const double nu = params.poissons_ratio;
      Tensor2      unit;
      unit[0][0] = -1. / E;
      unit[1][1] = unit[2][2] = nu / E;
      const double kappa      = equivalent_strain(unit);
      return kappa > 0. ? e0 / kappa : 0.;
    }



    double
    ViscousDamage::energy_release_rate(const Tensor2 &eps,
                                       const double   theta) const
    {
      const double m       = theta / 3.;
      double       e_dot_e = 0.;
      for (unsigned int i = 0; i < 3; ++i)
        for (unsigned int j = 0; j < 3; ++j)
          {
            const double e = 0.5 * (eps[i][j] + eps[j][i]) - (i == j ? m : 0.);
            e_dot_e += e * e;
          }
      const bool volumetric_damaged = !(pressure_on && theta < 0.);
      return mu * e_dot_e +
             (volumetric_damaged ? 0.5 * bulk * theta * theta : 0.);
    }



    double
    ViscousDamage::static_damage(const double kappa_max,
                                 const double e_d,
                                 const double threshold) const
    {
      if (!(kappa_max > threshold))
        return 0.;
      const double x = (kappa_max - threshold) / e_d;
      const double p = params.g == 1. ? x : std::pow(x, params.g);
      const double f = std::exp(-p);
      return law == SofteningLaw::exponential_stress
               ? 1. - (threshold / kappa_max) * f
               : 1. - f;
    }



    void
    ViscousDamage::update(const PointBatch &batch) const
    {
      if (!damage_on)
        {
          // Exactly LinearElastic's corotational law, by its own code: the
          // loop below, even with its damage branch skipped, calls the
          // polar decomposition out of line, and made the step loop of
          // benchmarks/effects_overhead.py slower (doc/performance.md).
          try
            {
              elastic.update(batch);
            }
          catch (const std::runtime_error &error)
            {
              throw std::runtime_error(std::string(model_name) +
                                       " with damage off: " + error.what());
            }
          return;
        }

      const double       two_mu       = 2. * mu;
      const unsigned int n_state      = n_state_variables();
      const unsigned int w_index      = n_damage_variables() - 1;
      const bool         own_strength = strength_index >= 0;
      constexpr double   D_max        = 1. - residual_stiffness;

      // Exact integration factors of dq/dt = dD_S/dt - q/t_c over the step,
      // dD_S/dt = Delta D_S/dt constant: q_{n+1} = decay q_n + gain Delta D_S
      // with decay = exp(-dt/t_c), gain = t_c/dt (1 - exp(-dt/t_c)) (-> 1
      // for dt -> 0: a jump of D_S is delayed entirely).
      double decay = 1., gain = 1.;
      if (rate_on && batch.dt > 0.)
        {
          const double x = batch.dt / params.t_c;
          decay          = std::exp(-x);
          gain           = -std::expm1(-x) / x;
        }

      for (std::size_t q = 0; q < batch.n; ++q)
        {
          const Tensor2 &F = batch.F[q];
          Tensor2       &P = batch.P[q];
          check_not_inverted(F, model_name, q);
          const Tensor2 R = polar_rotation(F);
          // tr(U - I) = R : F - 3.
          const double theta = contract(R, F) - 3.;

          double *state = batch.state + q * n_state;

          const Tensor2 eps = corotational_strain(F, R);

          const double kappa_old = state[0];
          const double kappa_max = std::max(kappa_old, equivalent_strain(eps));

          // A random field gives each point its own strength, and with it
          // its own threshold and softening strain.
          const double ft_q =
            own_strength ? state[strength_index] : params.tensile_strength;
          const double e0_q =
            own_strength ? kappa_t * ft_q / params.youngs_modulus : e0;

          double D = state[1];
          if (kappa_max > e0_q)
            {
              double h;
              if (batch.characteristic_length != nullptr)
                h = batch.characteristic_length[q];
              else if (has_reference_length)
                h = reference_length;
              else
                throw std::runtime_error(
                  std::string(entry_prefix) + reference_size_entry +
                  ": a point starts to damage, the caller passes no "
                  "characteristic length and this entry is not set; set it "
                  "to the element size (Units: m).");
              const double e_d     = softening_strain(h, ft_q);
              const double D_S     = static_damage(kappa_max, e_d, e0_q);
              double       D_trial = D_S;
              if (rate_on)
                {
                  const double delta =
                    D_S - (kappa_old > e0_q
                             ? static_damage(kappa_old, e_d, e0_q)
                             : 0.);
                  state[2] = decay * state[2] + gain * delta;
                  D_trial  = D_S - state[2];
                }
              // D_S - q never decreases for the exact integration (dD/dt =
              // q/t_c >= 0); the maximum guards against round-off.
              D = std::min(std::max(D, D_trial), D_max);
            }
          // Below the threshold D_S = 0 has never changed, so q = 0 too.
          state[0] = kappa_max;
          if (D > state[1])
            {
              // Dissipation Y dD, trapezoidal in Y over the step: in a
              // localising point D can rise steeply within a few steps. The
              // second polar decomposition is paid only while D grows.
              const double Y_new = energy_release_rate(eps, theta);
              double       Y_old = Y_new;
              if (batch.F_old != nullptr)
                {
                  const Tensor2 &G = batch.F_old[q];
                  const Tensor2  Q = polar_rotation(G);
                  Y_old = energy_release_rate(corotational_strain(G, Q),
                                              contract(Q, G) - 3.);
                }
              state[w_index] += 0.5 * (Y_old + Y_new) * (D - state[1]);
            }
          state[1] = D;

          // P = R S, S = (1 - D) 2 mu dev(eps) + k_v K theta I, written with
          // R (U - I) = F - R.
          const double a  = (1. - D) * two_mu;
          const double kv = (pressure_on && theta < 0.) ? 1. : 1. - D;
          const double b  = (kv * bulk - a / 3.) * theta;
          for (unsigned int i = 0; i < 3; ++i)
            for (unsigned int j = 0; j < 3; ++j)
              P[i][j] = a * (F[i][j] - R[i][j]) + b * R[i][j];
        }
    }



    double
    ViscousDamage::wave_speed(const Tensor2 &F, const double *) const
    {
      const double modulus = lambda + 2. * mu;
      const double J       = check_not_inverted(F, model_name, no_index);
      // LinearElastic::wave_speed: the p-wave modulus bounds the tangent
      // while g = lambda tr(U - I) - 2 mu <= 0 (always for lambda < 0, as
      // lambda > -2 mu/3 and tr(U - I) > -3). Bound g from above without a
      // polar decomposition by tr U <= sqrt(3 tr C); beyond, every term of
      // LinearElastic's bound is below lambda + 2 mu + 2 g x, x = 1/(2
      // sqrt(c_min)) <= tr C/(2 J) as c_min >= J^2/c_max^2 >= J^2/(tr C)^2.
      // Damage scales both moduli by 1 - D, and the pressure function
      // restores only the bulk modulus under compression (g < 0 there), so
      // the bound holds for every damaged state.
      const double trace_C = contract(F, F);
      const double g =
        lambda > 0. ? lambda * (std::sqrt(3. * trace_C) - 3.) - 2. * mu : -1.;
      if (g <= 0.)
        return std::sqrt(modulus / params.density);
      return std::sqrt((modulus + g * trace_C / J) / params.density);
    }
  } // namespace Material
} // namespace Spall

namespace Spall
{
  namespace Material
  {
    SPALL_REGISTER_MATERIAL_MODEL(
      ViscousDamage,
      "viscous damage",
      "Concrete damage model of the seed paper (plasticity removed): "
      "isotropic damage from a Hsieh-Ting-Chen type surface, crack band "
      "regularised, with a viscous delay of damage (rate effect) and an "
      "undamaged compressive volumetric response (pressure function); "
      "presets for the Hanchak 48 MPa and 140 MPa concretes.")
  }
} // namespace Spall
