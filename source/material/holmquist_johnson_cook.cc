#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/utilities.h>

#include <spall/base/effects.h>
#include <spall/base/input_error.h>
#include <spall/material/holmquist_johnson_cook.h>
#include <spall/material/kinematics.h>
#include <spall/material/linear_elastic.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>

namespace Spall
{
  namespace Material
  {
    namespace
    {
      constexpr char model_name[] = "holmquist johnson cook";

      /** One numeric entry of the subsection and the constant it sets. */
      struct EntryDescription
      {
        const char *name;
        double HJCConstants::*member;
        const char           *help;
      };

      // The LS-DYNA *MAT_111 symbols (as in data/hjc_48MPa.csv), except
      // Density and Shear modulus, which are named as in the other models.
      const EntryDescription entries[] = {
        {"Density",
         &HJCConstants::density,
         "Mass density in the reference configuration (RO); > 0. Units: "
         "kg/m^3."},
        {"Shear modulus",
         &HJCConstants::shear_modulus,
         "Shear modulus G; > 0. Units: Pa."},
        {"A",
         &HJCConstants::A,
         "Normalised cohesive strength A: the strength at zero pressure of "
         "the undamaged material over fc; > 0. Dimensionless."},
        {"B",
         &HJCConstants::B,
         "Normalised pressure hardening coefficient B of B (P/fc)^N; >= 0. "
         "Dimensionless."},
        {"N",
         &HJCConstants::N,
         "Pressure hardening exponent N; > 0. Dimensionless."},
        {"C",
         &HJCConstants::C,
         "Strain rate coefficient C of the factor 1 + C ln(eps_dot/eps0), "
         "used when Effects/Rate effect is on; >= 0. Dimensionless."},
        {"fc",
         &HJCConstants::fc,
         "Quasi-static uniaxial compressive strength fc, which normalises "
         "strength and pressure (P* = P/fc); > 0. Units: Pa."},
        {"T",
         &HJCConstants::T,
         "Maximum tensile hydrostatic pressure T: the pressure is limited "
         "to -T (1 - D); > 0. Units: Pa."},
        {"eps0",
         &HJCConstants::eps0,
         "Reference strain rate eps0 of the rate term (EPS0); > 0. Units: "
         "1/s."},
        {"EFMIN",
         &HJCConstants::EFMIN,
         "Minimum plastic strain to fracture EFMIN (floor of D1 (P* + "
         "T*)^D2); >= 0. Dimensionless."},
        {"SFMAX",
         &HJCConstants::SFMAX,
         "Normalised maximum strength SFMAX: the strength is at most SFMAX "
         "fc; > A. Dimensionless."},
        {"Pcrush",
         &HJCConstants::P_crush,
         "Crushing pressure (PC): end of the linear elastic region of the "
         "equation of state; > 0. Units: Pa."},
        {"mucrush",
         &HJCConstants::mu_crush,
         "Crushing volumetric strain (UC), mu = rho/rho0 - 1; Pcrush/mucrush "
         "is the elastic bulk modulus; > 0. Dimensionless."},
        {"Plock",
         &HJCConstants::P_lock,
         "Locking pressure (PL): end of the compaction (transition) region, "
         "where the fully dense curve takes over; > Pcrush. Units: Pa."},
        {"mulock",
         &HJCConstants::mu_lock,
         "Locking volumetric strain (UL): volumetric strain of the fully "
         "compacted material at zero pressure, where mubar = (mu - mulock) "
         "/ (1 + mulock) of the fully dense curve is zero; > mucrush. "
         "Dimensionless."},
        {"D1",
         &HJCConstants::D1,
         "Damage constant D1 of the fracture strain D1 (P* + T*)^D2; > 0. "
         "Dimensionless."},
        {"D2", &HJCConstants::D2, "Damage exponent D2; >= 0. Dimensionless."},
        {"K1",
         &HJCConstants::K1,
         "Fully dense pressure constant K1 of P = K1 mubar + K2 mubar^2 + K3 "
         "mubar^3; > Pcrush/mucrush (dense material is stiffer than porous). "
         "Units: Pa."},
        {"K2",
         &HJCConstants::K2,
         "Fully dense pressure constant K2; the fully dense curve must rise "
         "for 0 <= mubar <= 1. Units: Pa."},
        {"K3",
         &HJCConstants::K3,
         "Fully dense pressure constant K3; the fully dense curve must rise "
         "for 0 <= mubar <= 1. Units: Pa."}};

      const char preset_none[]   = "none";
      const char preset_48MPa[]  = "hanchak 48 MPa";
      const char preset_140MPa[] = "hanchak 140 MPa";

      /**
       * @p value with 6 significant digits and a plain exponent, as people
       * write it in an input file: 1.6e7, 0.001, -1.71e11.
       */
      std::string
      format_number(const double value)
      {
        char buffer[32];
        std::snprintf(buffer, sizeof(buffer), "%.6g", value);
        std::string       text = buffer;
        const std::size_t e    = text.find('e');
        if (e == std::string::npos)
          return text;
        const std::string exponent = text.substr(e + 1);
        const bool        negative = !exponent.empty() && exponent[0] == '-';
        const std::size_t first    = exponent.find_first_not_of("+-0");
        return text.substr(0, e) + "e" + (negative ? "-" : "") +
               (first == std::string::npos ? "0" : exponent.substr(first));
      }

      /** "@p entry: must be @p requirement, got @p value". */
      [[noreturn]] void
      refuse(const std::string &entry,
             const std::string &requirement,
             const double       value)
      {
        throw InputError(entry,
                         entry + ": must be " + requirement + ", got " +
                           format_number(value));
      }

      /**
       * The number in @p text (already trimmed) or an InputError naming
       * @p entry: the whole text must be one finite floating-point number.
       */
      double
      checked_double(const std::string &entry, const std::string &text)
      {
        const char *begin  = text.c_str();
        char       *end    = nullptr;
        errno              = 0;
        const double value = std::strtod(begin, &end);
        if (end == begin || *end != '\0' || errno == ERANGE ||
            !std::isfinite(value))
          throw InputError(entry,
                           entry + ": must be a finite number, got '" + text +
                             "'");
        return value;
      }

      /** Symmetric 3x3 tensor in Voigt order xx, yy, zz, yz, xz, xy. */
      struct Voigt
      {
        double v[6] = {0., 0., 0., 0., 0., 0.};
      };

      /** a : b of two symmetric tensors. */
      inline double
      contract(const Voigt &a, const Voigt &b)
      {
        return a.v[0] * b.v[0] + a.v[1] * b.v[1] + a.v[2] * b.v[2] +
               2. * (a.v[3] * b.v[3] + a.v[4] * b.v[4] + a.v[5] * b.v[5]);
      }

      /** Deviatoric part of sym(@p A), in Voigt order. */
      inline Voigt
      deviator(const Tensor2 &A)
      {
        const double mean = (A[0][0] + A[1][1] + A[2][2]) / 3.;
        Voigt        d;
        d.v[0] = A[0][0] - mean;
        d.v[1] = A[1][1] - mean;
        d.v[2] = A[2][2] - mean;
        d.v[3] = 0.5 * (A[1][2] + A[2][1]);
        d.v[4] = 0.5 * (A[0][2] + A[2][0]);
        d.v[5] = 0.5 * (A[0][1] + A[1][0]);
        return d;
      }

      /** The polar stretch U = R^T F for the rotation R of F. */
      inline Tensor2
      stretch(const Tensor2 &R, const Tensor2 &F)
      {
        return dealii::transpose(R) * F;
      }

      /** R s R^T - p I for the symmetric s given in Voigt order. */
      inline Tensor2
      rotated_stress(const Tensor2 &R, const Voigt &s, const double p)
      {
        Tensor2 S;
        S[0][0] = s.v[0];
        S[1][1] = s.v[1];
        S[2][2] = s.v[2];
        S[1][2] = S[2][1] = s.v[3];
        S[0][2] = S[2][0] = s.v[4];
        S[0][1] = S[1][0] = s.v[5];
        Tensor2 sigma     = R * S * dealii::transpose(R);
        for (unsigned int d = 0; d < 3; ++d)
          sigma[d][d] -= p;
        return sigma;
      }
    } // namespace



    HJCConstants
    HJCConstants::hanchak_48MPa()
    {
      // Exactly the values of data/hjc_48MPa.csv (Holmquist,
      // Johnson & Cook 1993, the 48 MPa concrete of Hanchak et al. 1992),
      // in the order of that file; tests/material/holmquist_johnson_cook.cc
      // compares them with the file.
      HJCConstants c;
      c.density       = 2440.;
      c.shear_modulus = 14.86e9;
      c.A             = 0.79;
      c.B             = 1.60;
      c.N             = 0.61;
      c.C             = 0.007;
      c.fc            = 48e6;
      c.T             = 4e6;
      c.eps0          = 1.0;
      c.EFMIN         = 0.01;
      c.SFMAX         = 7.0;
      c.P_crush       = 16e6;
      c.mu_crush      = 0.001;
      c.P_lock        = 0.80e9;
      c.mu_lock       = 0.10;
      c.D1            = 0.04;
      c.D2            = 1.0;
      c.K1            = 85e9;
      c.K2            = -171e9;
      c.K3            = 208e9;
      return c;
    }



    HJCConstants
    HJCConstants::hanchak_140MPa()
    {
      // No HJC constants of the 140 MPa concrete are available to the
      // project; this is the calibration of doc/material-hjc.md §6, not a
      // fit. The normalised strength (A, B, N, C, SFMAX), damage (D1, D2,
      // EFMIN), eps0, the compaction end point (Plock, mulock), the fully
      // dense curve (K1, K2, K3) and the density are those of the 48 MPa
      // concrete.
      HJCConstants c = hanchak_48MPa();
      c.fc           = 140e6;
      // fib Model Code 2010 eq. 5.1-21 (as CEB-FIP MC90 eq. 2.1-16),
      // quartzite aggregate: E_ci = 21.5 GPa (fcm / 10 MPa)^(1/3), with the
      // measured strength taken as fcm; nu = 0.2 (MC2010 5.1.7.3).
      const double E  = 21.5e9 * std::cbrt(c.fc / 10e6);
      const double nu = 0.2;
      c.shear_modulus = E / (2. * (1. + nu));
      const double K  = E / (3. * (1. - 2. * nu));
      // fib MC2010 eq. 5.1-3b (concrete grades above C50): f_ctm = 2.12 MPa
      // ln(1 + fcm / 10 MPa); T is set to the mean tensile strength, as the
      // 48 MPa constants (T = 4 MPa) are for their concrete.
      c.T = 2.12e6 * std::log(1. + c.fc / 10e6);
      // Crushing where the uniaxial compression path reaches fc (P = fc/3),
      // as Pcrush = fc/3 in the 48 MPa constants, on the elastic line.
      c.P_crush  = c.fc / 3.;
      c.mu_crush = c.P_crush / K;
      return c;
    }



    void
    HolmquistJohnsonCook::declare_parameters(dealii::ParameterHandler &prm)
    {
      prm.declare_entry(
        "Preset",
        preset_48MPa,
        dealii::Patterns::Selection(std::string(preset_none) + "|" +
                                    preset_48MPa + "|" + preset_140MPa),
        "Where the constants come from. 'hanchak 48 MPa': the HJC constants "
        "of the 48 MPa concrete of Hanchak et al. (1992) (Holmquist, "
        "Johnson & Cook 1993; data/hjc_48MPa.csv). 'hanchak 140 MPa': "
        "derived from them for fc = 140 MPa by the calibration of "
        "doc/material-hjc.md (CEB-FIP/fib relations, not measured). "
        "'none': every entry below must be set. An entry that is set "
        "overrides the preset.");
      for (const EntryDescription &entry : entries)
        prm.declare_entry(entry.name,
                          "",
                          dealii::Patterns::Anything(),
                          std::string(entry.help) +
                            " Empty (the default): the value of the Preset.");
    }



    void
    HolmquistJohnsonCook::parse_parameters(dealii::ParameterHandler &prm)
    {
      const std::string preset = prm.get("Preset");
      if (preset == preset_48MPa)
        c = HJCConstants::hanchak_48MPa();
      else if (preset == preset_140MPa)
        c = HJCConstants::hanchak_140MPa();
      else if (preset == preset_none)
        c = HJCConstants();
      else
        throw InputError("Preset",
                         "Preset: must be one of 'none', 'hanchak 48 MPa', "
                         "'hanchak 140 MPa', got '" +
                           preset + "'");

      std::vector<std::string> missing;
      for (const EntryDescription &entry : entries)
        {
          const std::string text = dealii::Utilities::trim(prm.get(entry.name));
          if (!text.empty())
            c.*entry.member = checked_double(entry.name, text);
          else if (preset == preset_none)
            missing.push_back(entry.name);
        }
      if (!missing.empty())
        {
          std::string list;
          for (const std::string &name : missing)
            list += (list.empty() ? "" : ", ") + name;
          throw InputError("Preset",
                           "Preset = none, but these entries are not set: " +
                             list +
                             ". Without a preset every entry must be given; "
                             "or choose Preset = hanchak 48 MPa or hanchak "
                             "140 MPa and set only what differs.");
        }

      // Each constant on its own, in the order of the entries.
      if (!(c.density > 0.))
        refuse("Density", "positive (kg/m^3)", c.density);
      if (!(c.shear_modulus > 0.))
        refuse("Shear modulus", "positive (Pa)", c.shear_modulus);
      if (!(c.A > 0.))
        refuse("A", "positive", c.A);
      if (!(c.B >= 0.))
        refuse("B", "non-negative", c.B);
      if (!(c.N > 0.))
        refuse("N", "positive", c.N);
      if (!(c.C >= 0.))
        refuse("C", "non-negative", c.C);
      if (!(c.fc > 0.))
        refuse("fc", "positive (Pa)", c.fc);
      if (!(c.T > 0.))
        refuse("T", "positive (Pa)", c.T);
      if (!(c.eps0 > 0.))
        refuse("eps0", "positive (1/s)", c.eps0);
      if (!(c.EFMIN >= 0.))
        refuse("EFMIN", "non-negative", c.EFMIN);
      if (!(c.SFMAX > c.A))
        refuse("SFMAX", "greater than A = " + format_number(c.A), c.SFMAX);
      if (!(c.P_crush > 0.))
        refuse("Pcrush", "positive (Pa)", c.P_crush);
      if (!(c.mu_crush > 0.))
        refuse("mucrush", "positive", c.mu_crush);
      if (!(c.P_lock > c.P_crush))
        refuse("Plock",
               "greater than Pcrush = " + format_number(c.P_crush) + " Pa",
               c.P_lock);
      if (!(c.mu_lock > c.mu_crush))
        refuse("mulock",
               "greater than mucrush = " + format_number(c.mu_crush),
               c.mu_lock);
      if (!(c.D1 > 0.))
        refuse("D1", "positive", c.D1);
      if (!(c.D2 >= 0.))
        refuse("D2", "non-negative", c.D2);
      if (!(c.K1 > 0.))
        refuse("K1", "positive (Pa)", c.K1);

      // Relations between them.
      K_elastic = c.P_crush / c.mu_crush;
      if (!(c.K1 > K_elastic))
        refuse("K1",
               "greater than the elastic bulk modulus Pcrush/mucrush = " +
                 format_number(K_elastic) +
                 " Pa (fully dense material is stiffer than porous)",
               c.K1);

      // The fully dense curve must rise: its slope K1 + 2 K2 x + 3 K3 x^2,
      // a quadratic, is smallest at an end of [0, 1] or at its vertex.
      {
        const auto slope = [this](const double x) {
          return c.K1 + 2. * c.K2 * x + 3. * c.K3 * x * x;
        };
        double x_min = slope(1.) < slope(0.) ? 1. : 0.;
        if (c.K3 > 0.)
          {
            const double vertex = -c.K2 / (3. * c.K3);
            if (vertex > 0. && vertex < 1. && slope(vertex) < slope(x_min))
              x_min = vertex;
          }
        if (!(slope(x_min) > 0.))
          {
            const std::string entry =
              x_min == 0. ? "K1" : (x_min == 1. ? "K3" : "K2");
            throw InputError(
              entry,
              entry +
                ": the fully dense pressure K1 mubar + K2 mubar^2 + K3 "
                "mubar^3 must rise for 0 <= mubar <= 1, but its slope is " +
                format_number(slope(x_min)) + " Pa at mubar = " +
                format_number(x_min) + " (K1 = " + format_number(c.K1) +
                ", K2 = " + format_number(c.K2) +
                ", K3 = " + format_number(c.K3) + ")");
          }

        // mubar at Plock on the rising dense curve, by bisection.
        const auto dense = [this](const double x) {
          return x * (c.K1 + x * (c.K2 + x * c.K3));
        };
        if (!(dense(1.) > c.P_lock))
          refuse("Plock",
                 "reached by the fully dense curve for mubar <= 1, i.e. "
                 "below " +
                   format_number(dense(1.)) + " Pa",
                 c.P_lock);
        double lo = 0., hi = 1.;
        for (unsigned int i = 0; i < 200 && hi - lo > 1e-17; ++i)
          {
            const double mid                  = 0.5 * (lo + hi);
            (dense(mid) < c.P_lock ? lo : hi) = mid;
          }
        const double mubar_lock = 0.5 * (lo + hi);
        mu_plock                = c.mu_lock + (1. + c.mu_lock) * mubar_lock;
      }

      K_transition = (c.P_lock - c.P_crush) / (mu_plock - c.mu_crush);
      if (!(K_transition < K_elastic))
        refuse("Plock",
               "such that the compaction line from (mucrush, Pcrush) to (" +
                 format_number(mu_plock) +
                 ", Plock) is softer than the elastic bulk modulus " +
                 format_number(K_elastic) + " Pa (its slope is " +
                 format_number(K_transition) + " Pa)",
               c.P_lock);
      compaction_at_lock = mu_plock - c.P_lock / c.K1;
    }



    double
    HolmquistJohnsonCook::reference_density() const
    {
      return c.density;
    }



    std::vector<std::string>
    HolmquistJohnsonCook::supported_effects() const
    {
      return {EffectName::damage,
              EffectName::rate_effect,
              EffectName::pressure_function};
    }



    Warnings
    HolmquistJohnsonCook::plausibility_warnings() const
    {
      namespace R = ConcreteRange;
      Warnings                                      warnings;
      const std::pair<const char *, const double *> checks[] = {
        {"Density", R::density},
        {"Shear modulus", R::shear_modulus},
        {"fc", R::compressive_strength},
        {"T", R::tensile_strength}};
      const double values[] = {c.density, c.shear_modulus, c.fc, c.T};
      for (unsigned int i = 0; i < 4; ++i)
        check_usual_range(warnings,
                          checks[i].first,
                          values[i],
                          checks[i].second[0],
                          checks[i].second[1],
                          i == 0 ? "kg/m^3" : "Pa",
                          "concrete");
      return warnings;
    }



    void
    HolmquistJohnsonCook::set_effects(const Effects &effects)
    {
      damage_on   = effects.damage;
      rate_on     = effects.rate_effect;
      pressure_on = effects.pressure_function;
      if (rate_on && !damage_on)
        throw InputError(
          "Effects/" + Effects::entry_name(EffectName::rate_effect),
          "Effects/Rate effect = true, but material model '" +
            std::string(model_name) +
            "' applies the rate effect to its strength, which is simulated "
            "only with Effects/Damage = true (without damage the response is "
            "elastic). Set Damage = true, or Rate effect = false.");

      n_state    = 0;
      i_mu_max   = no_entry;
      i_damage   = no_entry;
      i_eps_p    = no_entry;
      i_deviator = no_entry;
      if (pressure_on)
        i_mu_max = n_state++;
      if (damage_on)
        {
          i_damage   = n_state++;
          i_eps_p    = n_state++;
          i_deviator = n_state;
          n_state += 6;
        }
    }



    unsigned int
    HolmquistJohnsonCook::n_state_variables() const
    {
      return n_state;
    }



    std::vector<std::string>
    HolmquistJohnsonCook::state_variable_names() const
    {
      std::vector<std::string> names;
      if (pressure_on)
        names.emplace_back("mu max");
      if (damage_on)
        for (const char *name : {"damage",
                                 "plastic strain",
                                 "rotated deviatoric stress xx",
                                 "rotated deviatoric stress yy",
                                 "rotated deviatoric stress zz",
                                 "rotated deviatoric stress yz",
                                 "rotated deviatoric stress xz",
                                 "rotated deviatoric stress xy"})
          names.emplace_back(name);
      return names;
    }



    void
    HolmquistJohnsonCook::initialize_state(double *state) const
    {
      std::fill(state, state + n_state, 0.);
    }



    double
    HolmquistJohnsonCook::unloading_modulus(const double mu_max) const
    {
      if (mu_max <= c.mu_crush)
        return K_elastic;
      if (mu_max >= mu_plock)
        return c.K1;
      return K_elastic + (c.K1 - K_elastic) * (mu_max - c.mu_crush) /
                           (mu_plock - c.mu_crush);
    }



    double
    HolmquistJohnsonCook::compaction(const double mu_max) const
    {
      if (mu_max <= c.mu_crush)
        return 0.;
      if (mu_max >= mu_plock)
        return compaction_at_lock;
      const double P_max = c.P_crush + K_transition * (mu_max - c.mu_crush);
      return mu_max - P_max / unloading_modulus(mu_max);
    }



    double
    HolmquistJohnsonCook::pressure(const double mu, const double mu_max) const
    {
      if (!pressure_on || mu_max <= c.mu_crush)
        return K_elastic * mu;
      if (mu_max < mu_plock)
        {
          const double P_max = c.P_crush + K_transition * (mu_max - c.mu_crush);
          return P_max - unloading_modulus(mu_max) * (mu_max - mu);
        }
      const double mubar = (mu - c.mu_lock) / (1. + c.mu_lock);
      if (mubar <= 0.)
        return c.K1 * mubar;
      return mubar * (c.K1 + mubar * (c.K2 + mubar * c.K3));
    }



    double
    HolmquistJohnsonCook::max_tangent_modulus(const double mu_max) const
    {
      if (!pressure_on || mu_max <= c.mu_crush)
        return K_elastic;
      if (mu_max < mu_plock)
        return std::max(K_elastic, unloading_modulus(mu_max));
      const double x = (mu_max - c.mu_lock) / (1. + c.mu_lock);
      const double dense_tangent =
        (c.K1 + 2. * c.K2 * x + 3. * c.K3 * x * x) / (1. + c.mu_lock);
      return std::max({K_elastic, c.K1, dense_tangent});
    }



    void
    HolmquistJohnsonCook::update(const PointBatch &batch) const
    {
      const double G = c.shear_modulus;

      for (std::size_t q = 0; q < batch.n; ++q)
        {
          const Tensor2 &F  = batch.F[q];
          const double   J  = check_not_inverted(F, model_name, q);
          const Tensor2  R  = polar_rotation(F);
          const Tensor2  U  = stretch(R, F);
          const double   mu = 1. / J - 1.;
          double *const  s  = batch.state + q * n_state;

          double mu_max_old = 0., mu_max = 0.;
          if (pressure_on)
            {
              mu_max_old  = s[i_mu_max];
              mu_max      = std::max(mu_max_old, mu);
              s[i_mu_max] = mu_max;
            }
          double p = pressure(mu, mu_max);

          Voigt deviatoric;
          if (!damage_on)
            {
              // Elastic: the total Biot strain U - I, whose deviator is that
              // of U.
              deviatoric = deviator(U);
              for (double &v : deviatoric.v)
                v *= 2. * G;
            }
          else
            {
              // Hypoelastic in the frame of R: the rotated deviator R^T s R
              // grows with the increment of U, so a superposed rigid
              // rotation (U unchanged) leaves it unchanged.
              const Tensor2 U_old =
                stretch(polar_rotation(batch.F_old[q]), batch.F_old[q]);
              const Voigt de    = deviator(U - U_old);
              double     *s_dev = s + i_deviator;
              for (unsigned int k = 0; k < 6; ++k)
                deviatoric.v[k] = s_dev[k] + 2. * G * de.v[k];

              // Strength and tension limit from the damage at t_n (explicit,
              // as LS-DYNA), the pressure of t_{n+1}.
              const double D      = s[i_damage];
              p                   = std::max(p, -c.T * (1. - D));
              const double p_star = p / c.fc;

              double rate_factor = 1.;
              if (rate_on && batch.dt > 0.)
                {
                  const double rate =
                    std::sqrt(2. / 3. * contract(de, de)) / batch.dt;
                  const double rate_star = rate / c.eps0;
                  if (rate_star > 1.)
                    rate_factor = 1. + c.C * std::log(rate_star);
                }
              const double normalised =
                p_star >= 0. ? c.A * (1. - D) + c.B * std::pow(p_star, c.N)
                             : c.A * (1. - D) * std::max(0., 1. + p / c.T);
              const double strength =
                c.fc * std::min(c.SFMAX, normalised * rate_factor);

              const double equivalent =
                std::sqrt(1.5 * contract(deviatoric, deviatoric));
              double d_eps_p = 0.;
              if (equivalent > strength)
                {
                  const double scale = strength / equivalent;
                  for (double &v : deviatoric.v)
                    v *= scale;
                  d_eps_p = (equivalent - strength) / (3. * G);
                }
              const double d_mu_p =
                pressure_on ? compaction(mu_max) - compaction(mu_max_old) : 0.;

              const double increment = d_eps_p + d_mu_p;
              if (increment > 0.)
                {
                  const double base = p_star + c.T / c.fc;
                  const double fracture_strain =
                    std::max(c.EFMIN,
                             base > 0. ? c.D1 * std::pow(base, c.D2) : 0.);
                  s[i_damage] =
                    fracture_strain > 0.
                      ? std::min(1., D + increment / fracture_strain)
                      : 1.;
                }
              s[i_eps_p] += d_eps_p;
              for (unsigned int k = 0; k < 6; ++k)
                s_dev[k] = deviatoric.v[k];
            }

          // P = J sigma F^{-T} = sigma cof(F).
          batch.P[q] = rotated_stress(R, deviatoric, p) * cofactor(F);
        }
    }



    double
    HolmquistJohnsonCook::wave_speed(const Tensor2 &F,
                                     const double  *state) const
    {
      const double J      = check_not_inverted(F, model_name, no_index);
      const double mu     = 1. / J - 1.;
      const double mu_max = pressure_on ? std::max(state[i_mu_max], mu) : 0.;
      double       p      = pressure(mu, mu_max);

      double deviator_norm = 0.;
      if (damage_on)
        {
          p = std::max(p, -c.T * (1. - state[i_damage]));
          Voigt s;
          for (unsigned int k = 0; k < 6; ++k)
            s.v[k] = state[i_deviator + k];
          deviator_norm = std::sqrt(contract(s, s));
        }
      else
        {
          const Voigt e = deviator(stretch(polar_rotation(F), F));
          deviator_norm = 2. * c.shear_modulus * std::sqrt(contract(e, e));
        }

      // Smallest eigenvalue of C = F^T F from below: trace and deviator
      // bound the extreme eigenvalues, and c_min >= det C / c_max^2.
      const Tensor2 C       = dealii::transpose(F) * F;
      const double  mean    = (C[0][0] + C[1][1] + C[2][2]) / 3.;
      double        dev_sqr = 0.;
      for (unsigned int i = 0; i < 3; ++i)
        for (unsigned int j = 0; j < 3; ++j)
          {
            const double d = C[i][j] - (i == j ? mean : 0.);
            dev_sqr += d * d;
          }
      const double spread = std::sqrt(2. / 3. * dev_sqr);
      const double c_max  = mean + spread;
      const double c_min  = std::max(mean - spread, J * J / (c_max * c_max));

      const double modulus =
        (max_tangent_modulus(mu_max) + 4. / 3. * c.shear_modulus) *
          std::max(1., J) +
        2. * deviator_norm + std::max(0., -p);
      return std::sqrt(modulus / (c_min * c.density));
    }
  } // namespace Material
} // namespace Spall

namespace Spall
{
  namespace Material
  {
    SPALL_REGISTER_MATERIAL_MODEL(
      HolmquistJohnsonCook,
      "holmquist johnson cook",
      "Holmquist-Johnson-Cook concrete (LS-DYNA *MAT_111): three-region "
      "equation of state with compaction (Effects/Pressure function), "
      "pressure-dependent strength with damage and tension limit "
      "(Effects/Damage) and a logarithmic rate term (Effects/Rate effect); "
      "presets for the Hanchak 48 and 140 MPa concretes.")
  }
} // namespace Spall
