// Single-point tests of the "viscous damage" model: strength in uniaxial
// tension and compression, the rate effect (dynamic increase factor),
// irreversibility, objectivity, what each effect changes, the crack band
// regularisation, and the refusal of nonsense input. Each tolerance says why
// it has its size; the measured numbers are printed and recorded in
// doc/material-viscous-damage.md.
#include <deal.II/base/numbers.h>
#include <deal.II/base/parameter_handler.h>

#include <spall/base/effects.h>
#include <spall/base/input_error.h>
#include <spall/material/linear_elastic.h>
#include <spall/material/point_driver.h>
#include <spall/material/viscous_damage.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <random>
#include <string>
#include <vector>

namespace
{
  using Spall::Effects;
  using Spall::Material::Interface;
  using Spall::Material::LinearElastic;
  using Spall::Material::PointBatch;
  using Spall::Material::PointDriver;
  using Spall::Material::PointLoading;
  using Spall::Material::Tensor2;
  using Spall::Material::ViscousDamage;
  using Preset = ViscousDamage::Preset;

  /** Typical particle spacing of an impact model. Units: m. */
  constexpr double particle_size = 0.01;

  Effects
  effects(const bool damage, const bool rate, const bool pressure)
  {
    Effects e;
    e.damage            = damage;
    e.rate_effect       = rate;
    e.pressure_function = pressure;
    return e;
  }

  const Effects all_on = effects(true, true, true);

  std::string
  preset_line(const Preset preset)
  {
    return preset == Preset::hanchak_48MPa    ? "set Preset = hanchak 48 MPa\n"
           : preset == Preset::hanchak_140MPa ? "set Preset = hanchak 140 MPa\n"
                                              : "set Preset = none\n";
  }

  const char *
  preset_name(const Preset preset)
  {
    return preset == Preset::hanchak_48MPa ? "48 MPa" : "140 MPa";
  }

  double
  compressive_strength(const Preset preset)
  {
    return preset == Preset::hanchak_48MPa ? 48e6 : 140e6;
  }

  /** A model read directly from @p input (the subsection's lines). */
  std::shared_ptr<ViscousDamage>
  make(const std::string &input, const Effects &e)
  {
    dealii::ParameterHandler prm;
    ViscousDamage::declare_parameters(prm);
    prm.parse_input_from_string(input);
    auto model = std::make_shared<ViscousDamage>();
    model->set_effects(e);
    model->parse_parameters(prm);
    return model;
  }

  std::shared_ptr<ViscousDamage>
  make(const Preset preset, const Effects &e, const std::string &extra = "")
  {
    return make(preset_line(preset) + extra, e);
  }

  /** LinearElastic (corotational) with the elastic constants of @p p. */
  LinearElastic
  linear_elastic(const ViscousDamage::Parameters &p)
  {
    char lines[256];
    std::snprintf(lines,
                  sizeof lines,
                  "set Density = %.17g\nset Young's modulus = %.17g\n"
                  "set Poisson's ratio = %.17g\n",
                  p.density,
                  p.youngs_modulus,
                  p.poissons_ratio);
    dealii::ParameterHandler prm;
    LinearElastic::declare_parameters(prm);
    prm.parse_input_from_string(lines);
    LinearElastic elastic;
    elastic.parse_parameters(prm);
    return elastic;
  }

  /**
   * The message (prefixed with the subsection path, as the front end
   * shows it) and the entry of the error that creating the model through
   * the registry with subsection lines @p lines throws; {"", ""} if none.
   */
  std::pair<std::string, std::string>
  registry_error(const std::string &lines, const Effects &e = all_on)
  {
    dealii::ParameterHandler prm;
    Spall::Material::declare_parameters(prm);
    prm.parse_input_from_string("subsection Material\n"
                                "  set Model name = viscous damage\n"
                                "  subsection Viscous damage\n" +
                                lines +
                                "  end\n"
                                "end\n");
    try
      {
        Spall::Material::create_material_model(prm, e);
      }
    catch (const Spall::InputError &error)
      {
        return {error.what(), error.entry()};
      }
    return {"", ""};
  }

  bool
  contains(const std::string &text, const std::string &part)
  {
    return text.find(part) != std::string::npos;
  }

  Tensor2
  identity()
  {
    Tensor2 I;
    for (unsigned int d = 0; d < 3; ++d)
      I[d][d] = 1.;
    return I;
  }

  double
  norm(const Tensor2 &A)
  {
    return A.norm();
  }

  /** Rotation by @p angle about the unit vector along @p axis. */
  Tensor2
  rotation(const dealii::Tensor<1, 3> &axis, const double angle)
  {
    const dealii::Tensor<1, 3> n = axis / axis.norm();
    Tensor2                    K;
    K[0][1] = -n[2], K[0][2] = n[1], K[1][2] = -n[0];
    K[1][0] = n[2], K[2][0] = -n[1], K[2][1] = n[0];
    return identity() + std::sin(angle) * K + (1. - std::cos(angle)) * (K * K);
  }

  Tensor2
  cauchy(const Tensor2 &P, const Tensor2 &F)
  {
    return P * dealii::transpose(F) / dealii::determinant(F);
  }

  /**
   * Uniaxial stress along x: the axial strain grows at @p rate (1/s, signed),
   * the lateral Cauchy stresses are held at zero, the shear strains at zero.
   */
  PointLoading
  uniaxial_stress(const double rate)
  {
    PointLoading loading;
    loading.strain_rate[0]       = rate;
    loading.stress_controlled[1] = true;
    loading.stress_controlled[2] = true;
    return loading;
  }

  /**
   * Nominal (first Piola-Kirchhoff) axial stress of a point in uniaxial
   * stress, the work conjugate of the axial strain F_xx - 1: with F
   * diagonal, P_xx = det F sigma_xx / F_xx = F_yy F_zz sigma_xx.
   */
  double
  nominal_axial_stress(const PointDriver &point)
  {
    const Tensor2 &F = point.deformation_gradient();
    return point.cauchy_stress()[0][0] * F[1][1] * F[2][2];
  }

  double
  axial_strain(const PointDriver &point)
  {
    return point.strain()[0][0];
  }

  /**
   * A point advanced by direct update() calls, for what the PointDriver
   * (symmetric F) cannot impose: rigid rotations and jumps to a given F.
   */
  struct RawPoint
  {
    RawPoint(const Interface           &model,
             const double               h,
             const Tensor2             &F,
             const std::vector<double> &state)
      : model(&model)
      , h(h)
      , F(F)
      , state(state)
    {}

    /** Advance to @p F_new in @p dt. */
    void
    step(const Tensor2 &F_new, const double dt)
    {
      PointBatch batch;
      batch.n                     = 1;
      batch.F                     = &F_new;
      batch.F_old                 = &F;
      batch.dt                    = dt;
      batch.characteristic_length = &h;
      batch.state                 = state.empty() ? nullptr : state.data();
      batch.P                     = &P;
      model->update(batch);
      F = F_new;
    }

    /** A pointer, not a reference, so that points can be assigned. */
    const Interface    *model;
    double              h;
    Tensor2             F;
    Tensor2             P;
    std::vector<double> state;
  };

  /**
   * A point in uniaxial stress along x advanced by direct update() calls:
   * the axial strain F_xx - 1 grows by a given step, the lateral strains
   * (equal, by isotropy) are solved so that P_yy = P_zz = 0 by Newton's
   * method and, where it stalls, by bisection of a bracket.
   *
   * Used for the strength, DIF and energy curves instead of PointDriver:
   * at the compressive peak the lateral stress is not monotone in the
   * lateral strain (damage grows with the lateral expansion through c3
   * eps_max), the equilibrium jumps to a far branch (D from 0 to ~0.8 in
   * one step), and PointDriver's descent-only line search stops at the
   * local extremum of the residual.
   */
  class UniaxialStressPoint
  {
  public:
    UniaxialStressPoint(const Interface &model, const double h)
      : point(model,
              h,
              identity(),
              std::vector<double>(model.n_state_variables()))
    {
      if (!point.state.empty())
        model.initialize_state(point.state.data());
    }

    /** Advance the axial strain by @p d_eps in @p dt. Throws on failure. */
    void
    step(const double d_eps, const double dt)
    {
      Tensor2 F_new = point.F;
      F_new[0][0] += d_eps;
      RawPoint   trial    = point;
      const auto residual = [&](const double e) {
        Tensor2 G = F_new;
        G[1][1] = G[2][2] = 1. + e;
        trial             = point;
        trial.step(G, dt);
        return trial.P[1][1];
      };
      // Pa: P = 2 mu (F - R) + ... carries a round-off of ~1e-16 E ~ 1e-5
      // Pa; 1e-3 Pa is 3e-10 ft.
      const double tolerance = 1e-3;
      // Elastic guess with nu = 0.2.
      double lateral = point.F[1][1] - 1. - 0.2 * d_eps;
      double r       = residual(lateral);
      for (unsigned int i = 0; i < 8 && std::abs(r) > tolerance; ++i)
        {
          const double delta = 1e-10 + 1e-7 * std::abs(lateral);
          const double slope = (residual(lateral + delta) - r) / delta;
          lateral -= r / slope;
          r = residual(lateral);
        }
      if (std::abs(r) > tolerance)
        {
          // The lateral stress rises with the lateral strain away from the
          // unstable part: bracket by doubling a step against the sign of
          // r, then bisect.
          double       a = lateral, ra = r, b = lateral, rb = r;
          double       step_size = 1e-3 * std::abs(d_eps) + 1e-12;
          unsigned int n         = 0;
          for (; ra * rb > 0. && n < 200; ++n, step_size *= 2.)
            {
              b  = a - (ra > 0. ? step_size : -step_size);
              rb = residual(b);
            }
          lateral = b, r = rb;
          for (n = 0; n < 200 && std::abs(r) > tolerance; ++n)
            {
              lateral = 0.5 * (a + b);
              r       = residual(lateral);
              if ((r > 0.) == (ra > 0.))
                a = lateral, ra = r;
              else
                b = lateral;
            }
        }
      if (!(std::abs(r) <= tolerance))
        throw std::runtime_error(
          "uniaxial stress: lateral stress not zeroed (" + std::to_string(r) +
          " Pa at axial strain " + std::to_string(F_new[0][0] - 1.) + ")");
      residual(lateral);
      point = trial;
    }

    /** P_xx, the work conjugate of the axial strain. Units: Pa. */
    double
    nominal_stress() const
    {
      return point.P[0][0];
    }

    double
    strain() const
    {
      return point.F[0][0] - 1.;
    }

    /** The model's dissipated energy density, its last state variable. */
    double
    dissipated_energy() const
    {
      return point.state.empty() ? 0. : point.state.back();
    }

  private:
    RawPoint point;
  };

  /** Result of a monotonic uniaxial-stress test. */
  struct Curve
  {
    /** Largest |P_xx|. Units: Pa. */
    double peak = 0.;
    /** Work per unit reference volume minus the recoverable part at the
     * end. Units: J/m^3. */
    double dissipated = 0.;
    /** The model's own dissipated energy density at the end. Units:
     * J/m^3. */
    double model_dissipated = 0.;
  };

  /**
   * Uniaxial stress along x at strain rate @p rate (1/s), tension for
   * @p sign = +1 and compression for -1, in steps @p d_eps of the axial
   * strain; after the peak, runs until |P_xx| falls below
   * @p end_fraction of it (or the strain reaches @p max_strain).
   */
  Curve
  uniaxial(const Interface &model,
           const double     h,
           const double     sign,
           const double     rate,
           const double     d_eps,
           const double     end_fraction,
           const double     max_strain)
  {
    UniaxialStressPoint point(model, h);
    Curve               curve;
    const double        dt = d_eps / rate;
    while (std::abs(point.strain()) < max_strain)
      {
        const double stress_old = point.nominal_stress();
        point.step(sign * d_eps, dt);
        const double stress = point.nominal_stress();
        curve.dissipated += 0.5 * (stress_old + stress) * sign * d_eps;
        curve.peak = std::max(curve.peak, std::abs(stress));
        if (std::abs(stress) < end_fraction * curve.peak)
          break;
      }
    curve.dissipated -= 0.5 * point.nominal_stress() * point.strain();
    curve.model_dissipated = point.dissipated_energy();
    return curve;
  }

  /** Axial strain of the damage threshold in tension (kappa_t = 1). */
  double
  tension_threshold(const ViscousDamage &model)
  {
    return model.parameters().tensile_strength /
           model.parameters().youngs_modulus;
  }

  /** Peak stress at @p rate; steps resolve the threshold in 400. */
  double
  peak(const ViscousDamage &model, const double sign, const double rate)
  {
    const double scale = sign > 0. ? tension_threshold(model)
                                   : model.compressive_onset_strength() /
                                       model.parameters().youngs_modulus;
    // 50 threshold strains: far beyond any peak (DIF < 25 in the table).
    return uniaxial(
             model, particle_size, sign, rate, scale / 400., 0.5, 50. * scale)
      .peak;
  }

  /** CEB-FIP Model Code 1990 DIF (data/README.md), fc in Pa. */
  double
  ceb_fip_dif(const double fc, const bool tension, const double rate)
  {
    const double ratio = fc / 10e6;
    if (tension)
      {
        const double d = 1. / (10. + 6. * ratio);
        const double r = rate / 3e-6;
        return rate <= 30. ? std::pow(r, 1.016 * d)
                           : std::pow(10., 7.11 * d - 2.33) * std::cbrt(r);
      }
    const double a = 1. / (5. + 9. * ratio);
    const double r = rate / 30e-6;
    return rate <= 30. ? std::pow(r, 1.026 * a)
                       : std::pow(10., 6.156 * a - 2.) * std::cbrt(r);
  }
} // namespace



// The presets follow from fc by the cited relations (recomputed here
// independently of the source), and their surface passes through uniaxial
// tension at ft (kappa_t = 1) and uniaxial compression at fc.
TEST(ViscousDamage, PresetsFollowTheirCalibration)
{
  for (const Preset preset : {Preset::hanchak_48MPa, Preset::hanchak_140MPa})
    {
      const double fc    = compressive_strength(preset);
      const auto   model = make(preset, all_on);
      const auto  &p     = model->parameters();
      EXPECT_DOUBLE_EQ(p.density, 2440.);
      EXPECT_DOUBLE_EQ(p.poissons_ratio, 0.2);
      EXPECT_NEAR(p.youngs_modulus, 21.5e9 * std::cbrt(fc / 10e6), 1.);
      EXPECT_NEAR(p.tensile_strength,
                  1.4e6 * std::pow((fc - 8e6) / 10e6, 2. / 3.),
                  1e-6);
      EXPECT_NEAR(p.fracture_energy, 30. * std::pow(fc / 10e6, 0.7), 1e-12);
      EXPECT_EQ(p.g, 1.);
      // Round-off only: kappa of the unit tension strain is 1.
      EXPECT_NEAR(model->damage_threshold(),
                  p.tensile_strength / p.youngs_modulus,
                  1e-12 * model->damage_threshold());
      // A/3 + B/sqrt(3) - D = 0.99990 for the HTC constants of doc/design.md
      // §7, so compression passes at fc to 1e-4.
      EXPECT_NEAR(model->compressive_onset_strength(), fc, 2e-4 * fc);
      const double c_R =
        std::sqrt(p.youngs_modulus / (2.4 * 2440.)) * (0.862 + 0.228) / 1.2;
      EXPECT_NEAR(p.t_c, 0.016 / c_R, 1e-15);
      std::printf("%-8s E = %.4g Pa, ft = %.4g Pa, G_f = %.4g J/m^2, "
                  "c = {%.5g, %.5g, %.5g, %.5g}, t_c = %.4g s, "
                  "2 E G_f/ft^2 = %.4g m, fc onset = %.6g Pa\n",
                  preset_name(preset),
                  p.youngs_modulus,
                  p.tensile_strength,
                  p.fracture_energy,
                  p.c[0],
                  p.c[1],
                  p.c[2],
                  p.c[3],
                  p.t_c,
                  model->snap_back_length(),
                  model->compressive_onset_strength());
    }
}



// kappa is an isotropic function of the strain, accurate to round-off also
// where the largest principal strain is double (uniaxial compression), where
// the trigonometric eigenvalue formula alone loses half the digits: checked
// against the closed-form invariants, in random frames.
TEST(ViscousDamage, EquivalentStrainIsAccurateAndIsotropic)
{
  const auto   model = make(Preset::hanchak_48MPa, all_on);
  const auto  &p     = model->parameters();
  const double E = p.youngs_modulus, nu = p.poissons_ratio;
  const auto   kappa =
    [&](const double J2, const double eps_max, const double I1) {
      const double b = p.c[1] * std::sqrt(J2) + p.c[2] * eps_max + p.c[3] * I1;
      return 0.5 * (b + std::sqrt(b * b + 4. * p.c[0] * J2));
    };
  std::mt19937                           random(3);
  std::uniform_real_distribution<double> uniform(-1., 1.);
  for (const double sign : {-1., 1.})
    for (int sample = 0; sample < 50; ++sample)
      {
        // Elastic strain of a uniaxial stress sign * fc.
        const double x = sign * 48e6 / E;
        Tensor2      eps;
        eps[0][0] = x;
        eps[1][1] = eps[2][2] = -nu * x;
        const Tensor2 Q =
          rotation(dealii::Tensor<1, 3>(
                     {uniform(random), uniform(random), uniform(random)}),
                   3. * uniform(random));
        const double expected = kappa((1. + nu) * (1. + nu) * x * x / 3.,
                                      sign > 0. ? x : -nu * x,
                                      (1. - 2. * nu) * x);
        const double measured =
          model->equivalent_strain(Q * eps * dealii::transpose(Q));
        EXPECT_NEAR(measured / expected, 1., 1e-13) << sign;
      }
  // A general strain: the same kappa in every frame.
  Tensor2 eps;
  for (unsigned int i = 0; i < 3; ++i)
    for (unsigned int j = 0; j <= i; ++j)
      eps[i][j] = eps[j][i] = 1e-4 * uniform(random);
  const double reference = model->equivalent_strain(eps);
  for (int sample = 0; sample < 20; ++sample)
    {
      const Tensor2 Q =
        rotation(dealii::Tensor<1, 3>({uniform(random), 1., uniform(random)}),
                 3. * uniform(random));
      EXPECT_NEAR(model->equivalent_strain(Q * eps * dealii::transpose(Q)) /
                    reference,
                  1.,
                  1e-13);
    }
}



// Quasi-static (1e-5 /s) uniaxial stress, all effects on, particle size
// 10 mm: the tension peak within 5 % of ft and the compression peak within
// 10 % of fc (the brief's tolerances).
TEST(ViscousDamage, QuasiStaticStrength)
{
  for (const Preset preset : {Preset::hanchak_48MPa, Preset::hanchak_140MPa})
    {
      const auto   model       = make(preset, all_on);
      const double ft          = model->parameters().tensile_strength;
      const double fc          = compressive_strength(preset);
      const double tension     = peak(*model, 1., 1e-5);
      const double compression = peak(*model, -1., 1e-5);
      std::printf("%-8s quasi-static peaks: tension %.6g Pa = %.4f ft, "
                  "compression %.6g Pa = %.4f fc\n",
                  preset_name(preset),
                  tension,
                  tension / ft,
                  compression,
                  compression / fc);
      EXPECT_NEAR(tension / ft, 1., 0.05);
      EXPECT_NEAR(compression / fc, 1., 0.10);
    }
}



// The seed's own law (1 - D_S = exp(-x), g = 1) under the crack band: its
// peak is ft only while e_d <= e0 (h >= 0.4 E G_f/ft^2); for smaller h it is
// E e_d exp(e0/e_d - 1) > ft. Checks the implementation against both
// closed forms, and prints what that means at particle sizes.
TEST(ViscousDamage, SeedLawStrengthDependsOnElementSize)
{
  const auto model =
    make(Preset::hanchak_48MPa, all_on, "set Softening law = seed\n");
  const double ft   = model->parameters().tensile_strength;
  const double E    = model->parameters().youngs_modulus;
  const double e0   = tension_threshold(*model);
  const double l_ch = 0.5 * model->snap_back_length();
  for (const double h : {0.005, 0.01, 0.02, 0.5 * l_ch})
    {
      const double e_d = model->softening_strain(h);
      const double expected =
        e_d <= e0 ? ft : E * e_d * std::exp(e0 / e_d - 1.);
      const double measured =
        uniaxial(*model, h, 1., 1e-5, e0 / 400., 0.5, 1.).peak;
      std::printf("seed law, 48 MPa, h = %.4g m: e_d/e0 = %.3f, tension peak "
                  "= %.4f ft (closed form %.4f ft)\n",
                  h,
                  e_d / e0,
                  measured / ft,
                  expected / ft);
      // Strain steps of e0/400 resolve the peak to ~1e-5 relative.
      EXPECT_NEAR(measured / expected, 1., 1e-3) << "h = " << h;
    }
}



// The rate effect, for both presets: tensile DIF > 1.5 at 100 /s, DIF 1
// within 5 % at the quasi-static rates (1e-5 to 1e-3 /s, and 1e-5 /s against
// 1e-7 /s), DIF non-decreasing with the rate; the table is printed beside
// the CEB-FIP MC 1990 formula.
TEST(ViscousDamage, DynamicIncreaseFactor)
{
  const std::vector<double> rates = {
    1e-5, 1e-4, 1e-3, 1e-2, 1e-1, 1., 10., 100., 1000.};
  for (const Preset preset : {Preset::hanchak_48MPa, Preset::hanchak_140MPa})
    {
      const auto   model = make(preset, all_on);
      const double fc    = compressive_strength(preset);
      std::printf("%-8s rate [1/s]  DIF tension (CEB-FIP)   DIF compression "
                  "(CEB-FIP)\n",
                  preset_name(preset));
      std::vector<double> dif_t, dif_c;
      const double        static_t = peak(*model, 1., 1e-5);
      const double        static_c = peak(*model, -1., 1e-5);
      for (const double rate : rates)
        {
          dif_t.push_back(peak(*model, 1., rate) / static_t);
          dif_c.push_back(peak(*model, -1., rate) / static_c);
          std::printf("         %8.0e   %8.4f (%6.3f)        %8.4f (%6.3f)\n",
                      rate,
                      dif_t.back(),
                      ceb_fip_dif(fc, true, rate),
                      dif_c.back(),
                      ceb_fip_dif(fc, false, rate));
        }
      // A slower rate changes nothing at 1e-5 /s.
      const double slow_t = static_t / peak(*model, 1., 1e-7);
      const double slow_c = static_c / peak(*model, -1., 1e-7);
      std::printf("         peak(1e-5)/peak(1e-7): tension %.8f, compression "
                  "%.8f\n",
                  slow_t,
                  slow_c);
      EXPECT_NEAR(slow_t, 1., 0.05);
      EXPECT_NEAR(slow_c, 1., 0.05);
      EXPECT_GT(dif_t[7], 1.5) << preset_name(preset) << " at 100 /s";
      // DIF 1 within 5 % over the quasi-static rates, 1e-5 to 1e-3 /s
      // (loading to the tensile peak takes 0.1 s or more there, 10^4 t_c).
      for (unsigned int i = 0; i < 3; ++i)
        {
          ASSERT_LE(rates[i], 1e-3);
          EXPECT_NEAR(dif_t[i], 1., 0.05) << rates[i];
          EXPECT_NEAR(dif_c[i], 1., 0.05) << rates[i];
        }
      for (unsigned int i = 1; i < rates.size(); ++i)
        {
          // 1e-6: the resolution of the peak with 400 steps to the threshold.
          EXPECT_GE(dif_t[i], dif_t[i - 1] - 1e-6) << rates[i];
          EXPECT_GE(dif_c[i], dif_c[i - 1] - 1e-6) << rates[i];
        }
    }
}



// The compressive peak is a snap: the lateral stress has a local extremum
// in the lateral strain and the equilibrium jumps to a far branch (D from 0
// to about 0.8 in one step). PointDriver's Newton stalls there; its
// bracketing fallback must find the branch, so that spall material-point
// runs compression paths of this model (the DIF figures of the doc). The
// loading is that of the "uniaxial compression" path: every stress but
// sigma_xx held at zero.
TEST(ViscousDamage, PointDriverPassesTheCompressivePeak)
{
  for (const Preset preset : {Preset::hanchak_48MPa, Preset::hanchak_140MPa})
    {
      const auto   model = make(preset, all_on);
      const double onset = model->compressive_onset_strength() /
                           model->parameters().youngs_modulus;
      PointLoading loading;
      loading.stress_controlled.fill(true);
      loading.stress_controlled[0] = false;
      loading.strain_rate[0]       = -1e-5;
      PointDriver  point(*model, particle_size);
      const double dt   = onset / 400. / 1e-5;
      double       peak = 0., lateral = 0.;
      for (int i = 0; i < 800; ++i)
        {
          ASSERT_NO_THROW(point.step(loading, dt)) << "step " << i;
          const Tensor2 sigma = point.cauchy_stress();
          peak                = std::max(peak, -sigma[0][0]);
          lateral =
            std::max({lateral, std::abs(sigma[1][1]), std::abs(sigma[2][2])});
        }
      const double fc = compressive_strength(preset);
      std::printf("%s: compressive peak %.6g MPa, largest lateral stress "
                  "%.3g Pa, final D %.4f\n",
                  preset_name(preset),
                  peak / 1e6,
                  lateral,
                  point.state()[1]);
      // Steps of 1/400 of the onset strain resolve the peak to 0.25 %.
      EXPECT_NEAR(peak / fc, 1., 0.01);
      // The driver's tolerance: 1e-10 of the stress level plus 0.004 Pa.
      EXPECT_LT(lateral, 0.1);
      EXPECT_GT(point.state()[1], 0.5);
    }
}



// Rate effect off: the response depends on the strain path only, so the
// same strain steps at 100 /s and 1e-5 /s give the same peak to round-off.
// On, the state carries the delay q.
TEST(ViscousDamage, RateEffectOffMeansNoRateDependence)
{
  const auto model = make(Preset::hanchak_48MPa, effects(true, false, true));
  EXPECT_EQ(model->n_state_variables(), 3u);
  EXPECT_EQ(make(Preset::hanchak_48MPa, all_on)->n_state_variables(), 4u);
  const double fast = peak(*model, 1., 100.);
  const double slow = peak(*model, 1., 1e-5);
  EXPECT_NEAR(fast / slow, 1., 1e-12);
  EXPECT_NEAR(peak(*model, -1., 100.) / peak(*model, -1., 1e-5), 1., 1e-12);
}



// Load in tension past the peak, unload, compress, reload past the
// previous strain: kappa_max and D never decrease. Rate effect off, the
// unloading is secant (sigma = (1 - D) E eps in uniaxial tension); on, the
// delayed damage keeps growing while the strain falls.
TEST(ViscousDamage, DamageNeverDecreases)
{
  for (const bool rate : {false, true})
    {
      const auto model = make(Preset::hanchak_48MPa, effects(true, rate, true));
      const double e0  = tension_threshold(*model);
      const double E   = model->parameters().youngs_modulus;
      PointDriver  point(*model, particle_size);
      // 10 /s: the rate effect is active (t_c = 7 us, the threshold is
      // reached in 10 us).
      const double        d_eps = e0 / 100.;
      const double        dt    = d_eps / 10.;
      std::vector<double> path;
      for (int i = 0; i < 300; ++i) // to 3 e0
        path.push_back(d_eps);
      for (int i = 0; i < 400; ++i) // to -e0
        path.push_back(-d_eps);
      for (int i = 0; i < 600; ++i) // to 5 e0
        path.push_back(d_eps);
      double kappa_old = 0., D_old = 0., D_at_turn = 0., D_unloaded = 0.;
      for (unsigned int i = 0; i < path.size(); ++i)
        {
          point.step(uniaxial_stress(path[i] / dt), dt);
          const double kappa = point.state()[0], D = point.state()[1];
          ASSERT_GE(kappa, kappa_old) << "step " << i;
          ASSERT_GE(D, D_old) << "step " << i;
          kappa_old = kappa, D_old = D;
          if (i == 299)
            D_at_turn = D;
          if (i == 599) // back at zero strain
            {
              D_unloaded = D;
              EXPECT_NEAR(nominal_axial_stress(point), 0., 1e-6 * E * e0);
            }
          if (!rate && i > 299 && i < 599)
            {
              EXPECT_NEAR(nominal_axial_stress(point),
                          (1. - D) * E * axial_strain(point),
                          1e-9 * E * e0)
                << "step " << i;
            }
        }
      std::printf("rate effect %s: D at the turn %.6f, after unloading %.6f, "
                  "at the end %.6f\n",
                  rate ? "on " : "off",
                  D_at_turn,
                  D_unloaded,
                  D_old);
      EXPECT_GT(D_at_turn, 0.1);
      if (rate)
        {
          EXPECT_GT(D_unloaded, D_at_turn);
        }
      else
        {
          EXPECT_EQ(D_unloaded, D_at_turn);
        }
      EXPECT_GT(D_old, D_unloaded);
    }
}



// A damaged point rotated rigidly (F = Q(t) F0, Q growing to 90 degrees
// about an oblique axis) has the rotated Cauchy stress of the unrotated
// point on the same time steps, and the same state; with the rate effect
// off the stress is constant.
TEST(ViscousDamage, ObjectivityOfADamagedPoint)
{
  for (const bool rate : {false, true})
    {
      const auto model = make(Preset::hanchak_48MPa, effects(true, rate, true));
      const double e0  = tension_threshold(*model);
      PointDriver  point(*model, particle_size);
      for (int i = 0; i < 200; ++i) // past the peak, damaging, at 10 /s
        point.step(uniaxial_stress(10.), e0 / 100. / 10.);
      // Add a shear so that F0 is not diagonal.
      Tensor2 F0 = point.deformation_gradient();
      F0[0][1] += 0.3 * e0;
      RawPoint reference(*model,
                         particle_size,
                         point.deformation_gradient(),
                         point.state());
      RawPoint rotated = reference;
      reference.step(F0, 1e-6);
      rotated.step(F0, 1e-6);
      const Tensor2 sigma0 = cauchy(reference.P, reference.F);
      ASSERT_GT(reference.state[1], 0.1);

      const dealii::Tensor<1, 3> axis({1., 2., 3.});
      double                     error = 0.;
      const int                  n     = 90;
      for (int k = 1; k <= n; ++k)
        {
          const Tensor2 Q = rotation(axis, 0.5 * dealii::numbers::PI * k / n);
          reference.step(F0, 1e-6);
          rotated.step(Q * F0, 1e-6);
          const Tensor2 expected =
            Q * cauchy(reference.P, reference.F) * dealii::transpose(Q);
          error = std::max(error,
                           norm(cauchy(rotated.P, rotated.F) - expected) /
                             norm(expected));
          for (unsigned int s = 0; s < rotated.state.size(); ++s)
            // kappa ~ 1e-4, D and q <= 1: the round-off of U = R^T F
            // (~1e-15) times dD/dkappa ~ 1/e_d ~ 1e3, over 90 steps; the
            // dissipated energy (~200 J/m^3) to the same relative accuracy.
            ASSERT_NEAR(rotated.state[s],
                        reference.state[s],
                        1e-10 * std::max(1., std::abs(reference.state[s])));
          if (!rate)
            {
              ASSERT_LT(norm(cauchy(reference.P, reference.F) - sigma0) /
                          norm(sigma0),
                        1e-14);
            }
        }
      std::printf("rate effect %s: max relative deviation of the rotated "
                  "Cauchy stress %.3g\n",
                  rate ? "on " : "off",
                  error);
      EXPECT_LT(error, 1e-8);
    }
}



// With all effects off the model is LinearElastic (corotational): no state,
// the same P for small and large strains and rotations, and the same wave
// speed for strains concrete survives.
TEST(ViscousDamage, AllEffectsOffIsLinearElastic)
{
  const auto model = make(Preset::hanchak_48MPa, effects(false, false, false));
  EXPECT_EQ(model->n_state_variables(), 0u);
  EXPECT_TRUE(model->state_variable_names().empty());

  const LinearElastic elastic = linear_elastic(model->parameters());
  ASSERT_EQ(elastic.elastic_constants().youngs_modulus,
            model->parameters().youngs_modulus);

  std::mt19937                           random(7);
  std::uniform_real_distribution<double> uniform(-1., 1.);
  for (const double size : {1e-5, 1e-3, 0.05})
    for (int sample = 0; sample < 20; ++sample)
      {
        Tensor2 G = identity();
        for (unsigned int i = 0; i < 3; ++i)
          for (unsigned int j = 0; j < 3; ++j)
            G[i][j] += size * uniform(random);
        const Tensor2 F =
          rotation(dealii::Tensor<1, 3>({uniform(random), 1., 0.5}),
                   3. * uniform(random)) *
          G;
        Tensor2    P_model, P_elastic;
        PointBatch batch;
        batch.n  = 1;
        batch.F  = &F;
        batch.dt = 1e-6;
        batch.P  = &P_model;
        model->update(batch);
        batch.P = &P_elastic;
        elastic.update(batch);
        EXPECT_LE(norm(P_model - P_elastic), 1e-13 * norm(P_elastic))
          << "size " << size;
        EXPECT_DOUBLE_EQ(model->wave_speed(F, nullptr),
                         elastic.wave_speed(F, nullptr));
      }
}



// Damage off alone is refused together with the rate effect or the
// pressure function (they act on damage); with damage on, the wave speed
// stays the undamaged p-wave speed and bounds LinearElastic's under huge
// volumetric stretch.
TEST(ViscousDamage, EffectsThatNeedDamage)
{
  for (const Effects &e :
       {effects(false, true, false), effects(false, false, true)})
    {
      const auto error = registry_error("set Preset = hanchak 48 MPa\n", e);
      const std::string effect =
        e.rate_effect ? "Effects/Rate effect" : "Effects/Pressure function";
      EXPECT_TRUE(contains(error.first,
                           effect + " = true requires "
                                    "Effects/Damage = true"))
        << error.first;
    }
  const auto   model = make(Preset::hanchak_48MPa, all_on);
  const auto  &p     = model->parameters();
  const double c_p =
    std::sqrt((p.youngs_modulus * 0.8 / (1.2 * 0.6)) / p.density);
  EXPECT_NEAR(model->reference_wave_speed(), c_p, 1e-12 * c_p);

  const LinearElastic elastic = linear_elastic(p);
  for (const double k : {2., 3., 5.})
    {
      const Tensor2 F = k * rotation(dealii::Tensor<1, 3>({0., 1., 1.}), 0.7);
      EXPECT_GE(model->wave_speed(F, nullptr), elastic.wave_speed(F, nullptr))
        << k;
    }
}



// Pressure function: a point damaged in tension and unloaded carries
// hydrostatic compression with the undamaged bulk modulus when the effect
// is on, and softened by 1 - D when it is off; hydrostatic tension is
// softened either way. Hydrostatic strain does not damage (kappa = 0).
TEST(ViscousDamage, PressureFunction)
{
  for (const bool pressure : {true, false})
    {
      const auto model =
        make(Preset::hanchak_48MPa, effects(true, false, pressure));
      const double e0 = tension_threshold(*model);
      const double E  = model->parameters().youngs_modulus;
      const double K  = E / (3. * (1. - 2. * 0.2));
      PointDriver  point(*model, particle_size);
      for (int i = 0; i < 300; ++i) // to 3 e0, quasi-static
        point.step(uniaxial_stress(e0 / 100.), 1.);
      const double D = point.state()[1];
      ASSERT_GT(D, 0.5);

      for (const double sign : {-1., 1.})
        {
          const double delta = 3e-5;
          RawPoint     probe(*model,
                         particle_size,
                         point.deformation_gradient(),
                         point.state());
          probe.step(identity() * (1. + sign * delta), 1.);
          EXPECT_EQ(probe.state[1], D);
          const double pressure_stress = probe.P[0][0];
          const double expected =
            (sign < 0. && pressure ? 1. : 1. - D) * K * 3. * sign * delta;
          EXPECT_NEAR(pressure_stress, expected, 1e-10 * K * delta)
            << "pressure function " << pressure << ", sign " << sign;
          if (sign < 0. && pressure)
            std::printf("D = %.4f: hydrostatic compression carries %.4f of "
                        "the undamaged pressure with the pressure function, "
                        "%.4f without\n",
                        D,
                        pressure_stress / (K * 3. * sign * delta),
                        1. - D);
        }
    }
}



// Crack band: in uniaxial tension to failure the dissipated energy per
// unit volume times h equals G_f for h = 5, 10, 20 mm (the brief allows
// 10 %; with steps of e_d/200 the trapezoidal rule and the cut-off at
// 1e-3 of the peak leave < 1 %), for both softening laws.
TEST(ViscousDamage, CrackBandRegularisation)
{
  for (const std::string law : {"exponential stress", "seed"})
    for (const Preset preset : {Preset::hanchak_48MPa, Preset::hanchak_140MPa})
      {
        const auto model =
          make(preset, all_on, "set Softening law = " + law + "\n");
        const double        G_f = model->parameters().fracture_energy;
        std::vector<double> energies;
        for (const double h : {0.005, 0.01, 0.02})
          {
            const double e_d = model->softening_strain(h);
            const Curve  result =
              uniaxial(*model, h, 1., 1e-5, e_d / 200., 1e-3, 1.);
            const double curve = result.dissipated;
            // The state variable "dissipated energy" (sum of Y dD) against
            // the work minus the stored energy: both trapezoidal over the
            // same 200 steps per e_d, so they agree to O(1/200^2).
            EXPECT_NEAR(result.model_dissipated / curve, 1., 1e-3);
            energies.push_back(curve * h);
            std::printf("%-18s %-8s h = %5.3f m: dissipated x h = %.5g J/m^2 "
                        "(G_f = %.5g)\n",
                        law.c_str(),
                        preset_name(preset),
                        h,
                        curve * h,
                        G_f);
            EXPECT_NEAR(curve * h / G_f, 1., 0.01);
          }
        const auto [low, high] =
          std::minmax_element(energies.begin(), energies.end());
        EXPECT_LT((*high - *low) / G_f, 0.1);
      }
}



// A point larger than the snap-back limit 2 E G_f/ft^2 is refused when it
// starts to damage (naming Fracture energy), and so is a Reference element
// size beyond it; a damaging point with no length at all is refused too.
TEST(ViscousDamage, SnapBackAndMissingLengthAreRefused)
{
  const auto   model = make(Preset::hanchak_48MPa, all_on);
  const double limit = model->snap_back_length();
  const double e0    = tension_threshold(*model);

  PointDriver too_big(*model, 1.01 * limit);
  too_big.step(uniaxial_stress(0.5 * e0), 1.); // elastic: fine
  try
    {
      too_big.step(uniaxial_stress(e0), 1.);
      ADD_FAILURE() << "snap-back size accepted";
    }
  catch (const std::runtime_error &error)
    {
      EXPECT_TRUE(
        contains(error.what(), "Material/Viscous damage/Fracture energy"))
        << error.what();
      EXPECT_TRUE(contains(error.what(), "snap-back")) << error.what();
    }
  PointDriver just_below(*model, 0.99 * limit);
  just_below.step(uniaxial_stress(0.5 * e0), 1.);
  EXPECT_NO_THROW(just_below.step(uniaxial_stress(e0), 1.));

  Tensor2 F = identity();
  F[0][0] += 1.5 * e0;
  const auto error = registry_error(
    "set Preset = hanchak 48 MPa\nset Reference element size = 1\n");
  EXPECT_EQ(error.second, "Material/Viscous damage/Reference element size");
  EXPECT_TRUE(contains(error.first, "snap-back")) << error.first;

  PointBatch batch;
  Tensor2    P;
  double     state[4] = {0., 0., 0., 0.};
  batch.n             = 1;
  batch.F             = &F;
  batch.dt            = 1.;
  batch.state         = state;
  batch.P             = &P;
  try
    {
      model->update(batch);
      ADD_FAILURE() << "damage without a characteristic length";
    }
  catch (const std::runtime_error &error)
    {
      EXPECT_TRUE(contains(error.what(),
                           "Material/Viscous damage/Reference element size"))
        << error.what();
    }
  // With the reference size set, the same call works.
  EXPECT_NO_THROW(
    make(Preset::hanchak_48MPa, all_on, "set Reference element size = 0.01\n")
      ->update(batch));
}



// Nonsense is refused through the registry with the path of the entry in
// the message and as InputError::entry().
TEST(ViscousDamage, NonsenseParametersAreRefused)
{
  struct Case
  {
    std::string line;
    std::string entry;
    std::string message;
  };
  const std::vector<Case> cases = {
    {"set Fracture energy = -1",
     "Fracture energy",
     "must be > 0 (J/m^2), got -1"},
    {"set c1 = -0.5", "c1", "must be >= 0"},
    {"set g = 0", "g", "must be > 0, got 0"},
    {"set t_c = 0", "t_c", "must be > 0 (s), got 0"},
    {"set Poisson's ratio = 0.5", "Poisson's ratio", "in (-1, 0.5)"},
    {"set Poisson's ratio = -1", "Poisson's ratio", "in (-1, 0.5)"},
    {"set Young's modulus = 30 GPa",
     "Young's modulus",
     "expected a finite number, got '30 GPa'"},
    {"set Density = nan", "Density", "expected a finite number"},
    {"set Tensile strength = inf",
     "Tensile strength",
     "expected a finite number"},
    {"set Tensile strength = 0", "Tensile strength", "must be > 0 (Pa), got 0"},
    {"set Reference element size = -0.01",
     "Reference element size",
     "must be > 0 (m)"},
    {"set c2 = -1\nset c3 = 0\nset c4 = 0\nset c1 = 0",
     "c1",
     "uniaxial tension"}};
  for (const Case &c : cases)
    {
      const auto error =
        registry_error("set Preset = hanchak 48 MPa\n" + c.line + "\n");
      EXPECT_EQ(error.second, "Material/Viscous damage/" + c.entry) << c.line;
      EXPECT_TRUE(
        contains(error.first, "Material/Viscous damage/" + c.entry + ": "))
        << error.first;
      EXPECT_TRUE(contains(error.first, c.message)) << error.first;
    }

  // Preset none lists every missing entry.
  const auto missing = registry_error("set Density = 2400\n"
                                      "set Young's modulus = 30e9\n");
  EXPECT_EQ(missing.second, "Material/Viscous damage/Preset");
  for (const std::string entry : {"Poisson's ratio",
                                  "Tensile strength",
                                  "Fracture energy",
                                  "c1",
                                  "c4",
                                  "g",
                                  "t_c"})
    EXPECT_TRUE(contains(missing.first, "'" + entry + "'")) << missing.first;
  EXPECT_FALSE(contains(missing.first, "'Density'")) << missing.first;
  EXPECT_FALSE(contains(missing.first, "Reference element size"))
    << missing.first;
}



// An entry given a value overrides the preset, the rest stays; Preset =
// none with every entry set reproduces the preset exactly.
TEST(ViscousDamage, EntriesOverrideThePreset)
{
  const auto base       = make(Preset::hanchak_48MPa, all_on);
  const auto overridden = make(Preset::hanchak_48MPa,
                               all_on,
                               "set Tensile strength = 4e6\nset t_c = 1e-6\n");
  EXPECT_EQ(overridden->parameters().tensile_strength, 4e6);
  EXPECT_EQ(overridden->parameters().t_c, 1e-6);
  EXPECT_EQ(overridden->parameters().youngs_modulus,
            base->parameters().youngs_modulus);
  EXPECT_EQ(overridden->parameters().c, base->parameters().c);
  EXPECT_NEAR(peak(*overridden, 1., 1e-5) / 4e6, 1., 0.05);

  const auto &p = base->parameters();
  char        lines[1024];
  std::snprintf(lines,
                sizeof lines,
                "set Density = %.17g\nset Young's modulus = %.17g\n"
                "set Poisson's ratio = %.17g\nset Tensile strength = %.17g\n"
                "set Fracture energy = %.17g\nset c1 = %.17g\nset c2 = %.17g\n"
                "set c3 = %.17g\nset c4 = %.17g\nset g = %.17g\n"
                "set t_c = %.17g\n",
                p.density,
                p.youngs_modulus,
                p.poissons_ratio,
                p.tensile_strength,
                p.fracture_energy,
                p.c[0],
                p.c[1],
                p.c[2],
                p.c[3],
                p.g,
                p.t_c);
  const auto explicit_model =
    make(std::string("set Preset = none\n") + lines, all_on);
  EXPECT_EQ(peak(*explicit_model, 1., 100.), peak(*base, 1., 100.));
}



TEST(ViscousDamage, RegisteredWithItsEffects)
{
  const auto names = Spall::Material::registered_model_names();
  EXPECT_NE(std::find(names.begin(), names.end(), "viscous damage"),
            names.end());
  EXPECT_EQ(registry_error("set Preset = hanchak 140 MPa\n").first, "");
  const ViscousDamage model;
  const auto          supported = model.supported_effects();
  for (const std::string effect : {Spall::EffectName::damage,
                                   Spall::EffectName::rate_effect,
                                   Spall::EffectName::pressure_function})
    EXPECT_NE(std::find(supported.begin(), supported.end(), effect),
              supported.end())
      << effect;
  EXPECT_EQ(make(Preset::hanchak_48MPa, all_on)->state_variable_names(),
            (std::vector<std::string>{
              "damage strain", "damage", "damage delay", "dissipated energy"}));
  EXPECT_EQ(make(Preset::hanchak_48MPa, all_on)->dissipated_energy_index(), 3);
  EXPECT_EQ(make(Preset::hanchak_48MPa, effects(true, false, false))
              ->dissipated_energy_index(),
            2);
  EXPECT_EQ(make(Preset::hanchak_48MPa, effects(false, false, false))
              ->dissipated_energy_index(),
            -1);
}



namespace
{
  /**
   * Damage and axial stress of one point of @p model along uniaxial strain
   * to 10 times the tensile threshold of @p ft_reference (h = 5 mm), with
   * the per-point strength, if the model keeps one, set to @p ft_point.
   */
  std::vector<double>
  uniaxial_strain_history(const ViscousDamage &model,
                          const double         ft_reference,
                          const double         ft_point)
  {
    const unsigned int  n = model.n_state_variables();
    std::vector<double> state(n);
    model.initialize_state(state.data());
    const auto names = model.state_variable_names();
    for (unsigned int k = 0; k < n; ++k)
      if (names[k] == "tensile strength")
        state[k] = ft_point;
    const double e0 = ft_reference / model.parameters().youngs_modulus;
    const double h  = 0.005;
    Tensor2      F_old;
    for (unsigned int d = 0; d < 3; ++d)
      F_old[d][d] = 1;
    std::vector<double> history;
    for (unsigned int step = 1; step <= 400; ++step)
      {
        Tensor2 F = F_old;
        F[0][0]   = 1 + step * e0 / 40;
        Tensor2    P;
        PointBatch batch;
        batch.n                     = 1;
        batch.F                     = &F;
        batch.F_old                 = &F_old;
        batch.dt                    = 1e-7;
        batch.characteristic_length = &h;
        batch.state                 = state.data();
        batch.P                     = &P;
        model.update(batch);
        history.push_back(P[0][0]);
        history.push_back(state[1]);
        F_old = F;
      }
    return history;
  }
} // namespace



// A random field of the tensile strength (Stochastic/Random fields): the
// model keeps it per point. A point whose strength is the scene's behaves
// exactly as without the field (bit for bit), and a point 30 % stronger
// exactly as a model whose scene strength is 30 % higher (its threshold
// and softening strain follow the point's strength).
TEST(ViscousDamage, TensileStrengthPerPoint)
{
  const auto         plain = make(Preset::hanchak_48MPa, all_on);
  const double       ft    = plain->parameters().tensile_strength;
  auto               field = make(Preset::hanchak_48MPa, all_on);
  const unsigned int index = field->vary_per_point("Tensile strength");
  EXPECT_EQ(index, plain->n_state_variables());
  EXPECT_EQ(field->n_state_variables(), plain->n_state_variables() + 1);
  EXPECT_EQ(field->dissipated_energy_index(), plain->dissipated_energy_index());
  EXPECT_EQ(field->state_variable_names().back(), "tensile strength");

  const auto reference = uniaxial_strain_history(*plain, ft, ft);
  EXPECT_EQ(uniaxial_strain_history(*field, ft, ft), reference);
  // The path damages: the test compares softening, not elasticity.
  EXPECT_GT(reference.back(), 0.5);

  char line[80];
  std::snprintf(line, sizeof line, "set Tensile strength = %.17g\n", 1.3 * ft);
  const auto stronger = make(Preset::hanchak_48MPa, all_on, line);
  const auto expected = uniaxial_strain_history(*stronger, ft, 1.3 * ft);
  EXPECT_EQ(uniaxial_strain_history(*field, ft, 1.3 * ft), expected);
  EXPECT_NE(expected, reference);

  // Only the tensile strength, and only with damage on.
  EXPECT_THROW(field->vary_per_point("Density"), Spall::InputError);
  const auto elastic_only =
    make(Preset::hanchak_48MPa, effects(false, false, false));
  EXPECT_TRUE(elastic_only->point_parameters().empty());
  EXPECT_THROW(elastic_only->vary_per_point("Tensile strength"),
               Spall::InputError);
}



// The strength ratio a coupled run asks of the zone's material about the far
// field: kappa/e0 of the corotational strain, 1 at a uniaxial stress ft and
// proportional to the strain (kappa is homogeneous of degree one), in any
// rotated frame; and NaN for a material without a threshold.
TEST(ViscousDamage, StrengthRatioIsOneAtTheTensileStrength)
{
  const auto   model = make(Preset::hanchak_48MPa, all_on);
  const auto  &p     = model->parameters();
  const double x     = p.tensile_strength / p.youngs_modulus;
  std::mt19937 random(11);
  std::uniform_real_distribution<double> uniform(-1., 1.);
  for (const double scale : {1., 0.5, 3.})
    for (int sample = 0; sample < 10; ++sample)
      {
        Tensor2 U;
        U[0][0] = 1. + scale * x;
        U[1][1] = U[2][2] = 1. - p.poissons_ratio * scale * x;
        const Tensor2 Q =
          rotation(dealii::Tensor<1, 3>(
                     {uniform(random), uniform(random), uniform(random)}),
                   3. * uniform(random));
        EXPECT_NEAR(model->strength_ratio(Q * U), scale, 1e-9 * scale)
          << "scale " << scale;
      }
  Tensor2 I;
  for (unsigned int d = 0; d < 3; ++d)
    I[d][d] = 1.;
  EXPECT_EQ(model->strength_ratio(I), 0.);
  const LinearElastic elastic;
  EXPECT_TRUE(std::isnan(elastic.strength_ratio(I)));
}
