// Single-point tests of the Holmquist-Johnson-Cook concrete model
// ("holmquist johnson cook"): equation of state, strength surface, uniaxial
// peaks, rate term, damage, objectivity, effects, wave speed and parameter
// checks. The expected values are computed here from the equations of
// doc/material-hjc.md, independently of the model's code. Each tolerance says
// why it has its size. Lines starting with "[ measured ]" are the numbers
// quoted in doc/material-hjc.md §8.
//
// Uniaxial stress needs the lateral stresses held at zero; the general
// driver (include/spall/material/point_driver.h, branch material-point) was
// not available when this was written, so MaterialPoint and step_axial()
// below are a minimal local version for axisymmetric loadings.
#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/symmetric_tensor.h>

#include <spall/base/effects.h>
#include <spall/base/input_error.h>
#include <spall/material/holmquist_johnson_cook.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <random>
#include <sstream>
#include <string>
#include <vector>

namespace
{
  using Spall::Effects;
  using Spall::Material::HJCConstants;
  using Spall::Material::HolmquistJohnsonCook;
  using Spall::Material::Interface;
  using Spall::Material::PointBatch;
  using Spall::Material::Tensor2;

  Tensor2
  identity()
  {
    Tensor2 I;
    for (unsigned int d = 0; d < 3; ++d)
      I[d][d] = 1.;
    return I;
  }

  Tensor2
  diagonal(const double a, const double b, const double c)
  {
    Tensor2 F;
    F[0][0] = a;
    F[1][1] = b;
    F[2][2] = c;
    return F;
  }

  /** Rotation by @p angle about the unit vector @p axis (Rodrigues). */
  Tensor2
  rotation(const dealii::Tensor<1, 3> &axis, const double angle)
  {
    Tensor2 K;
    K[0][1] = -axis[2];
    K[0][2] = axis[1];
    K[1][0] = axis[2];
    K[1][2] = -axis[0];
    K[2][0] = -axis[1];
    K[2][1] = axis[0];
    return identity() + std::sin(angle) * K + (1. - std::cos(angle)) * (K * K);
  }

  struct EffectsOn
  {
    bool damage   = true;
    bool rate     = false;
    bool pressure = true;
  };

  /** The model with @p preset, @p overrides (prm lines) and @p on. */
  std::unique_ptr<HolmquistJohnsonCook>
  make_model(const std::string &preset,
             const EffectsOn   &on,
             const std::string &overrides = "")
  {
    dealii::ParameterHandler prm;
    HolmquistJohnsonCook::declare_parameters(prm);
    prm.parse_input_from_string("set Preset = " + preset + "\n" + overrides);
    Effects effects;
    effects.damage            = on.damage;
    effects.rate_effect       = on.rate;
    effects.pressure_function = on.pressure;
    auto model                = std::make_unique<HolmquistJohnsonCook>();
    model->set_effects(effects);
    model->parse_parameters(prm);
    return model;
  }

  /** A material point stepped through a deformation history. */
  struct MaterialPoint
  {
    explicit MaterialPoint(const Interface &model)
      : model(model)
      , state(model.n_state_variables())
    {
      if (!state.empty())
        model.initialize_state(state.data());
    }

    /** First Piola-Kirchhoff stress after a step to @p F_new, into @p s. */
    Tensor2
    trial(const Tensor2 &F_new, const double dt, std::vector<double> &s) const
    {
      s = state;
      Tensor2    P_new;
      PointBatch batch;
      batch.n     = 1;
      batch.F     = &F_new;
      batch.F_old = &F;
      batch.dt    = dt;
      batch.state = s.empty() ? nullptr : s.data();
      batch.P     = &P_new;
      model.update(batch);
      return P_new;
    }

    void
    step(const Tensor2 &F_new, const double dt)
    {
      std::vector<double> s;
      P     = trial(F_new, dt, s);
      state = s;
      F     = F_new;
    }

    Tensor2
    cauchy() const
    {
      return P * dealii::transpose(F) / dealii::determinant(F);
    }

    double
    pressure() const
    {
      const Tensor2 sigma = cauchy();
      return -(sigma[0][0] + sigma[1][1] + sigma[2][2]) / 3.;
    }

    const Interface    &model;
    std::vector<double> state;
    Tensor2             F = identity();
    Tensor2             P;
  };

  /** Cauchy stress of F and first Piola-Kirchhoff stress P. */
  Tensor2
  cauchy_of(const Tensor2 &F, const Tensor2 &P)
  {
    return P * dealii::transpose(F) / dealii::determinant(F);
  }

  /**
   * One step of an axisymmetric loading: F = diag(@p axial, l, l), with the
   * lateral stretch l found such that sigma_yy = sigma_zz = @p lateral
   * (Cauchy), by the Illinois variant of false position. sigma_yy rises
   * with l (lateral extension), so a bracket is found by doubling steps.
   */
  void
  step_axial(MaterialPoint &point,
             const double   axial,
             const double   lateral,
             const double   dt)
  {
    std::vector<double> s;
    const auto          residual = [&](const double l) {
      const Tensor2 F_new = diagonal(axial, l, l);
      return cauchy_of(F_new, point.trial(F_new, dt, s))[1][1] - lateral;
    };
    double a = point.F[1][1], fa = residual(a);
    double b = a, fb = fa;
    for (double h = 1e-7; fa * fb > 0. && h < 1.; h *= 2.)
      {
        b  = a + (fa > 0. ? -h : h);
        fb = residual(b);
      }
    ASSERT_LE(fa * fb, 0.) << "no bracket for the lateral stretch";

    double l    = std::abs(fa) < std::abs(fb) ? a : b;
    int    side = 0;
    for (unsigned int it = 0; it < 200 && fa != 0. && fb != 0.; ++it)
      {
        l              = (fa * b - fb * a) / (fa - fb);
        const double f = residual(l);
        // The stress is known to round-off of ~1e-16 of the moduli times
        // the strain; 1e-4 Pa is far below any stress compared here.
        if (std::abs(f) < 1e-4 || std::abs(b - a) < 1e-15)
          break;
        if (f * fb > 0.)
          {
            b  = l;
            fb = f;
            if (side == -1)
              fa *= 0.5;
            side = -1;
          }
        else
          {
            a  = l;
            fa = f;
            if (side == 1)
              fb *= 0.5;
            side = 1;
          }
      }
    if (fa == 0.)
      l = a;
    else if (fb == 0.)
      l = b;
    point.step(diagonal(axial, l, l), dt);
  }

  /** Summary of a uniaxial stress run. */
  struct UniaxialResult
  {
    /** Largest |sigma_xx|. Units: Pa. */
    double peak = 0.;
    /** Damage at the peak. */
    double damage_at_peak = 0.;
    /** Whether the damage never decreased from step to step. */
    bool damage_monotone = true;
  };

  /**
   * Uniaxial stress along x at axial log strain rate @p rate (< 0:
   * compression) in log strain steps of @p step, lateral stresses zero,
   * until the stress has fallen to 70% of its peak or 500 steps have
   * passed since the peak.
   */
  UniaxialResult
  uniaxial(const HolmquistJohnsonCook &model,
           const double                rate,
           const double                step)
  {
    MaterialPoint  point(model);
    UniaxialResult result;
    const double   dt   = step / std::abs(rate);
    const double   sign = rate < 0. ? -1. : 1.;
    // "damage" is the first of the 8 entries that damage adds.
    const unsigned int i_damage = model.n_state_variables() - 8;
    double             eps      = 0.;
    unsigned int       n_peak   = 0;
    for (unsigned int n = 0; n < 50000 && n < n_peak + 500; ++n)
      {
        const double damage_before = point.state[i_damage];
        eps += sign * step;
        step_axial(point, std::exp(eps), 0., dt);
        const double sigma  = std::abs(point.cauchy()[0][0]);
        const double damage = point.state[i_damage];
        if (damage < damage_before)
          result.damage_monotone = false;
        if (sigma > result.peak)
          {
            result.peak           = sigma;
            result.damage_at_peak = damage;
            n_peak                = n;
          }
        else if (sigma < 0.7 * result.peak)
          break;
      }
    return result;
  }

  /** mubar where K1 mubar + K2 mubar^2 + K3 mubar^3 = p, by bisection. */
  double
  dense_strain(const HJCConstants &c, const double p)
  {
    double lo = 0., hi = 1.;
    for (unsigned int i = 0; i < 200; ++i)
      {
        const double x                                     = 0.5 * (lo + hi);
        (x * (c.K1 + x * (c.K2 + x * c.K3)) < p ? lo : hi) = x;
      }
    return 0.5 * (lo + hi);
  }

  /** The EOS of doc/material-hjc.md §2, written out again for the tests. */
  struct ReferenceEOS
  {
    explicit ReferenceEOS(const HJCConstants &c)
      : c(c)
      , K(c.P_crush / c.mu_crush)
      , mu_plock(c.mu_lock + (1. + c.mu_lock) * dense_strain(c, c.P_lock))
      , K_transition((c.P_lock - c.P_crush) / (mu_plock - c.mu_crush))
    {}

    double
    loading(const double mu) const
    {
      if (mu <= c.mu_crush)
        return K * mu;
      if (mu <= mu_plock)
        return c.P_crush + K_transition * (mu - c.mu_crush);
      const double x = (mu - c.mu_lock) / (1. + c.mu_lock);
      return c.K1 * x + c.K2 * x * x + c.K3 * x * x * x;
    }

    double
    unloading_modulus(const double mu_max) const
    {
      return K + (c.K1 - K) * (mu_max - c.mu_crush) / (mu_plock - c.mu_crush);
    }

    HJCConstants c;
    double       K, mu_plock, K_transition;
  };

  /** F = diag(s, s, s) with 1/det F - 1 = @p mu. */
  Tensor2
  hydrostatic(const double mu)
  {
    const double s = std::cbrt(1. / (1. + mu));
    return diagonal(s, s, s);
  }

  /**
   * Unconfined compressive strength that the HJC equations imply (doc
   * §7): on the uniaxial path sigma_eq = 3 P; before yield, damage grows
   * only by compaction, D(P) = int dmu_p / eps_f over the transition line;
   * the peak is where 3 P = fc [A (1 - D(P)) + B (P/fc)^N]. Midpoint
   * quadrature with 1 kPa steps (D is smooth; its error is ~1e-9).
   */
  double
  implied_compressive_strength(const HJCConstants &c, const bool compaction)
  {
    const ReferenceEOS eos(c);
    const auto         mu_p = [&](const double p) {
      if (!compaction || p <= c.P_crush)
        return 0.;
      const double mu_max = c.mu_crush + (p - c.P_crush) / eos.K_transition;
      return mu_max - p / eos.unloading_modulus(mu_max);
    };
    const double dp = 1e3;
    double       D  = 0.;
    for (double p = 0.; p < c.P_lock; p += dp)
      {
        const double excess =
          3. * p - c.fc * (c.A * (1. - D) + c.B * std::pow(p / c.fc, c.N));
        if (excess >= 0.)
          return 3. * p;
        const double mid = p + 0.5 * dp;
        const double eps_f =
          std::max(c.EFMIN, c.D1 * std::pow(mid / c.fc + c.T / c.fc, c.D2));
        D += (mu_p(p + dp) - mu_p(p)) / eps_f;
      }
    return 0.;
  }

  /**
   * Uniaxial tensile strength that the HJC equations imply (doc §7): on the
   * path sigma_eq = sigma, P = -sigma/3 the tensile branch sigma_y = A fc
   * (1 + P/T) is met at ft = 3 A fc T / (3 T + A fc), before the pressure
   * limit -T (ft/3 < T always).
   */
  double
  implied_tensile_strength(const HJCConstants &c)
  {
    return 3. * c.A * c.fc * c.T / (3. * c.T + c.A * c.fc);
  }

  bool
  contains(const std::string &text, const std::string &part)
  {
    return text.find(part) != std::string::npos;
  }

  /** Declare Material and Effects, parse @p input, create the model. */
  std::unique_ptr<Interface>
  create(const std::string &input)
  {
    dealii::ParameterHandler prm;
    Spall::Material::declare_parameters(prm);
    Effects::declare_parameters(prm);
    prm.parse_input_from_string(input);
    Effects effects;
    effects.parse_parameters(prm);
    return Spall::Material::create_material_model(prm, effects);
  }

  /** An HJC input with all three effects and the lines @p entries. */
  std::string
  hjc_input(const std::string &entries)
  {
    return "subsection Effects\n"
           "  set Damage = true\n"
           "  set Rate effect = true\n"
           "  set Pressure function = true\n"
           "end\n"
           "subsection Material\n"
           "  set Model name = holmquist johnson cook\n"
           "  subsection Holmquist johnson cook\n" +
           entries +
           "  end\n"
           "end\n";
  }

  /** Message and entry of the Spall::InputError that @p f throws. */
  template <typename Function>
  std::pair<std::string, std::string>
  input_error(const Function &f)
  {
    try
      {
        f();
      }
    catch (const Spall::InputError &error)
      {
        return {error.what(), error.entry()};
      }
    catch (const std::exception &error)
      {
        return {std::string("not an InputError: ") + error.what(), ""};
      }
    return {"<nothing thrown>", ""};
  }

  /**
   * Largest eigenvalue of the acoustic tensor of the incremental tangent
   * dP/dF at the point's state, over the coordinate directions and 300
   * random ones, by central differences (h = 1e-7) of P.
   */
  double
  max_acoustic_eigenvalue(const MaterialPoint &point, std::mt19937 &rng)
  {
    const double        h = 1e-7;
    double              A[3][3][3][3];
    std::vector<double> s;
    for (unsigned int k = 0; k < 3; ++k)
      for (unsigned int l = 0; l < 3; ++l)
        {
          Tensor2 Fp = point.F, Fm = point.F;
          Fp[k][l] += h;
          Fm[k][l] -= h;
          const Tensor2 dP =
            (point.trial(Fp, 1e-6, s) - point.trial(Fm, 1e-6, s)) / (2. * h);
          for (unsigned int i = 0; i < 3; ++i)
            for (unsigned int j = 0; j < 3; ++j)
              A[i][j][k][l] = dP[i][j];
        }
    std::normal_distribution<double> normal;
    double                           max_eigenvalue = 0.;
    for (unsigned int sample = 0; sample < 303; ++sample)
      {
        dealii::Tensor<1, 3> n;
        if (sample < 3)
          n[sample] = 1.;
        else
          for (unsigned int d = 0; d < 3; ++d)
            n[d] = normal(rng);
        n /= n.norm();
        dealii::SymmetricTensor<2, 3> Q;
        for (unsigned int i = 0; i < 3; ++i)
          for (unsigned int k = i; k < 3; ++k)
            {
              double q = 0.;
              for (unsigned int j = 0; j < 3; ++j)
                for (unsigned int l = 0; l < 3; ++l)
                  q += 0.5 * (A[i][j][k][l] + A[k][j][i][l]) * n[j] * n[l];
              Q[i][k] = q;
            }
        max_eigenvalue = std::max(max_eigenvalue, dealii::eigenvalues(Q)[0]);
      }
    return max_eigenvalue;
  }
} // namespace



// The 48 MPa preset is the reference file, value for value. The file is part
// of the repository (data/hjc_48MPa.csv, provenance in data/README.md) and is
// read from the source tree CMake configured; without it the test fails.
TEST(HolmquistJohnsonCook, Preset48MPaIsTheReferenceFile)
{
  const std::string filename =
    std::string(SPALL_SOURCE_DIR) + "/data/hjc_48MPa.csv";
  std::ifstream in(filename);
  ASSERT_TRUE(in) << "cannot open the reference data " << filename;

  std::map<std::string, double> csv;
  std::string                   line;
  while (std::getline(in, line))
    {
      if (line.empty() || line[0] == '#' || line.rfind("name,", 0) == 0)
        continue;
      std::istringstream fields(line);
      std::string        name, value;
      std::getline(fields, name, ',');
      std::getline(fields, value, ',');
      csv[name] = std::stod(value);
    }

  const HJCConstants                  c      = HJCConstants::hanchak_48MPa();
  const std::map<std::string, double> preset = {{"rho", c.density},
                                                {"G", c.shear_modulus},
                                                {"A", c.A},
                                                {"B", c.B},
                                                {"N", c.N},
                                                {"C", c.C},
                                                {"fc", c.fc},
                                                {"T", c.T},
                                                {"eps0", c.eps0},
                                                {"EFMIN", c.EFMIN},
                                                {"SFMAX", c.SFMAX},
                                                {"Pcrush", c.P_crush},
                                                {"mucrush", c.mu_crush},
                                                {"Plock", c.P_lock},
                                                {"mulock", c.mu_lock},
                                                {"D1", c.D1},
                                                {"D2", c.D2},
                                                {"K1", c.K1},
                                                {"K2", c.K2},
                                                {"K3", c.K3}};
  // Both sides are the same decimal strings converted to double: equal.
  EXPECT_EQ(csv.size(), preset.size());
  for (const auto &[name, value] : csv)
    {
      ASSERT_EQ(preset.count(name), 1u) << "the preset has no " << name;
      EXPECT_EQ(preset.at(name), value) << name;
    }
}



// The 140 MPa preset follows the written calibration (doc §6) and keeps
// every normalised and EOS constant of the 48 MPa one.
TEST(HolmquistJohnsonCook, Preset140MPaFollowsTheCalibration)
{
  const HJCConstants c48 = HJCConstants::hanchak_48MPa();
  const HJCConstants c   = HJCConstants::hanchak_140MPa();
  EXPECT_EQ(c.fc, 140e6);
  const double E = 21.5e9 * std::pow(14., 1. / 3.);
  EXPECT_NEAR(c.shear_modulus, E / 2.4, 1e-12 * E);
  EXPECT_NEAR(c.T, 2.12e6 * std::log(15.), 1e-9);
  EXPECT_NEAR(c.P_crush, 140e6 / 3., 1e-6);
  EXPECT_NEAR(c.mu_crush, c.P_crush / (E / 1.8), 1e-15);
  for (const auto member : {&HJCConstants::density,
                            &HJCConstants::A,
                            &HJCConstants::B,
                            &HJCConstants::N,
                            &HJCConstants::C,
                            &HJCConstants::eps0,
                            &HJCConstants::EFMIN,
                            &HJCConstants::SFMAX,
                            &HJCConstants::P_lock,
                            &HJCConstants::mu_lock,
                            &HJCConstants::D1,
                            &HJCConstants::D2,
                            &HJCConstants::K1,
                            &HJCConstants::K2,
                            &HJCConstants::K3})
    EXPECT_EQ(c.*member, c48.*member);
  std::cout << "[ measured ] 140 MPa preset: G = " << c.shear_modulus
            << " Pa, K = " << c.P_crush / c.mu_crush << " Pa, T = " << c.T
            << " Pa, Pcrush = " << c.P_crush << " Pa, mucrush = " << c.mu_crush
            << "\n";
}



// Hydrostatic compression F = diag(s, s, s): the pressure follows the
// elastic line to (mucrush, Pcrush), the transition line to (mu_plock,
// Plock) on the fully dense curve, then the fully dense curve K1 mubar +
// K2 mubar^2 + K3 mubar^3, all to 1e-6 relative (the model evaluates the
// same closed forms; the residue is round-off of mu = 1/J - 1, ~1e-13).
// Unloading from the fully dense region reaches zero pressure at mulock.
// With damage on, no deviatoric stress and pure compaction the pressure is
// never limited. Both presets.
TEST(HolmquistJohnsonCook, HydrostaticCompressionFollowsTheEquationOfState)
{
  for (const std::string preset : {"hanchak 48 MPa", "hanchak 140 MPa"})
    {
      const auto         model = make_model(preset, {true, true, true});
      const ReferenceEOS eos(model->constants());
      const HJCConstants c = model->constants();
      EXPECT_NEAR(model->lock_volumetric_strain(),
                  eos.mu_plock,
                  1e-12 * eos.mu_plock);

      std::vector<double> mus;
      for (double mu = 1e-4; mu < 0.2; mu += 1e-4)
        mus.push_back(mu);
      mus.push_back(c.mu_crush);
      mus.push_back(eos.mu_plock);
      std::sort(mus.begin(), mus.end());

      MaterialPoint point(*model);
      double        worst   = 0.;
      double        D_prev  = 0.;
      bool          crossed = false, locked = false;
      for (const double mu : mus)
        {
          point.step(hydrostatic(mu), 1e-6);
          const double expected = eos.loading(mu);
          const double error =
            std::abs(point.pressure() - expected) / std::abs(expected);
          worst = std::max(worst, error);
          EXPECT_LE(error, 1e-6) << preset << ", mu = " << mu;
          if (mu == c.mu_crush)
            {
              crossed = true;
              EXPECT_NEAR(point.pressure(), c.P_crush, 1e-6 * c.P_crush);
            }
          if (mu == eos.mu_plock)
            {
              locked = true;
              EXPECT_NEAR(point.pressure(), c.P_lock, 1e-6 * c.P_lock);
            }
          // Compaction damages; it never heals.
          EXPECT_GE(point.state[1], D_prev);
          D_prev = point.state[1];
          // No deviatoric stress appears.
          EXPECT_LE(std::abs(point.cauchy()[0][1]), 1e-9 * c.P_lock);
        }
      EXPECT_TRUE(crossed && locked);
      std::cout << "[ measured ] " << preset
                << ": hydrostatic loading, largest relative pressure error "
                << worst << ", mu_plock = " << eos.mu_plock
                << ", damage from compaction to mu = 0.2: " << D_prev << "\n";

      // Unloading on the fully dense curve: zero pressure at mulock.
      point.step(hydrostatic(c.mu_lock), 1e-6);
      EXPECT_NEAR(point.pressure(), 0., 1e-9 * c.P_lock);
    }
}



// Unloading from the transition region follows the bulk modulus
// interpolated between Pcrush/mucrush and K1 at mu_max, leaves the permanent
// compaction mu_max - P_max / K_unload, and reloading retraces the
// unloading line to (mu_max, P_max) before the transition line continues.
// Tension is limited to -T (1 - D). Tolerances 1e-6 as above.
TEST(HolmquistJohnsonCook, UnloadingFromTheTransitionLeavesCompaction)
{
  const auto         model = make_model("hanchak 48 MPa", {true, false, true});
  const HJCConstants c     = model->constants();
  const ReferenceEOS eos(c);
  const double       mu_max = 0.5 * (c.mu_crush + eos.mu_plock);
  const double       P_max  = eos.loading(mu_max);
  const double       K_u    = eos.unloading_modulus(mu_max);

  MaterialPoint point(*model);
  for (unsigned int i = 1; i <= 100; ++i)
    point.step(hydrostatic(mu_max * i / 100.), 1e-6);
  EXPECT_NEAR(point.pressure(), P_max, 1e-6 * P_max);
  const double D = point.state[1];
  EXPECT_GT(D, 0.);

  // Two unloading points measure the slope.
  point.step(hydrostatic(mu_max - 1e-3), 1e-6);
  const double p1 = point.pressure();
  point.step(hydrostatic(mu_max - 2e-3), 1e-6);
  const double p2 = point.pressure();
  EXPECT_NEAR((p1 - p2) / 1e-3, K_u, 1e-6 * K_u);

  const double mu_permanent = mu_max - P_max / K_u;
  EXPECT_GT(mu_permanent, 0.5 * mu_max);
  point.step(hydrostatic(mu_permanent), 1e-6);
  EXPECT_NEAR(point.pressure(), 0., 1e-6 * P_max);

  // Tension: limited to -T (1 - D) (D unchanged: unloading is elastic).
  point.step(hydrostatic(mu_permanent - 10. * c.T / K_u), 1e-6);
  EXPECT_EQ(point.state[1], D);
  EXPECT_NEAR(point.pressure(), -c.T * (1. - D), 1e-9 * c.T);

  // Reloading: the unloading line back to (mu_max, P_max), then loading.
  point.step(hydrostatic(mu_max - 1e-3), 1e-6);
  EXPECT_NEAR(point.pressure(), p1, 1e-6 * P_max);
  point.step(hydrostatic(mu_max), 1e-6);
  EXPECT_NEAR(point.pressure(), P_max, 1e-6 * P_max);
  point.step(hydrostatic(mu_max + 1e-3), 1e-6);
  EXPECT_NEAR(point.pressure(), eos.loading(mu_max + 1e-3), 1e-6 * P_max);
  std::cout << "[ measured ] unloading from mu_max = " << mu_max
            << " (P = " << P_max << " Pa): modulus " << (p1 - p2) / 1e-3
            << " Pa (expected " << K_u << "), permanent compaction "
            << mu_permanent << ", damage " << D << "\n";
}



// Triaxial compression: hydrostatic pressure to the confinement p_c, then
// axial shortening at constant lateral stress -p_c. The deviatoric stress q
// at the first plastic step lies on the undamaged surface fc (A + B
// P*^N) (damage is zero up to that step: linear EOS, no compaction) and on
// SFMAX fc once that is lower. The return is exact; the 1e-6 tolerance
// covers the lateral stress control (1e-4 Pa).
TEST(HolmquistJohnsonCook, TriaxialStrengthRisesWithPressureUpToSFMAX)
{
  const auto         model = make_model("hanchak 48 MPa", {true, false, false});
  const HJCConstants c     = model->constants();
  const double       K     = c.P_crush / c.mu_crush;
  double             q_previous = 0.;
  for (const double confinement : {0., 0.5, 1., 2., 4., 6., 10., 12.})
    {
      const double  p_c = confinement * c.fc;
      MaterialPoint point(*model);
      point.step(hydrostatic(p_c / K), 1e-6);
      ASSERT_NEAR(point.pressure(), p_c, 1e-9 * c.fc);

      double axial = std::log(point.F[0][0]);
      double q = 0., p = 0.;
      for (unsigned int n = 0; n < 100000; ++n)
        {
          axial -= 1e-5;
          step_axial(point, std::exp(axial), -p_c, 1e-6);
          if (point.state[1] > 0.) // plastic strain
            {
              const Tensor2 sigma = point.cauchy();
              q                   = sigma[1][1] - sigma[0][0];
              p                   = point.pressure();
              break;
            }
        }
      ASSERT_GT(q, 0.);
      const double expected =
        std::min(c.SFMAX, c.A + c.B * std::pow(p / c.fc, c.N));
      EXPECT_NEAR(q / c.fc, expected, 1e-6 * expected)
        << "confinement " << confinement << " fc";
      if (confinement >= 10.)
        EXPECT_NEAR(q / c.fc, c.SFMAX, 1e-6 * c.SFMAX);
      else
        EXPECT_GT(q, q_previous);
      q_previous = q;
      std::cout << "[ measured ] triaxial p_c = " << confinement
                << " fc: yield at P* = " << p / c.fc << ", q/fc = " << q / c.fc
                << " (A + B P*^N capped: " << expected << ")\n";
    }
}



// Uniaxial compression, quasi-static (1e-3 /s, below eps0 so the rate term
// is 1), lateral stresses zero. The peak is where the uniaxial path sigma_eq
// = 3 P meets the strength surface with the compaction damage accumulated
// on the way (implied_compressive_strength). The HJC constants put that
// near 2 fc, not at fc: A + B (1/3)^N = 1.61 already at P* = 1/3 (doc §7).
// Tolerance 1%: the step (log strain 2e-6, ~70 kPa of stress) and the
// one-step lag of the explicit damage update are both below 0.2%.
TEST(HolmquistJohnsonCook, UniaxialCompressionPeakIsTheImpliedStrength)
{
  for (const std::string preset : {"hanchak 48 MPa", "hanchak 140 MPa"})
    {
      const auto           model    = make_model(preset, {true, true, true});
      const HJCConstants   c        = model->constants();
      const UniaxialResult result   = uniaxial(*model, -1e-3, 2e-6);
      const double         expected = implied_compressive_strength(c, true);
      EXPECT_NEAR(result.peak, expected, 0.01 * expected) << preset;
      EXPECT_TRUE(result.damage_monotone) << preset;
      // Damage has started (compaction) but is far from complete at the
      // peak.
      EXPECT_GT(result.damage_at_peak, 0.) << preset;
      EXPECT_LT(result.damage_at_peak, 0.5) << preset;
      std::cout << "[ measured ] " << preset << ": uniaxial compression peak "
                << result.peak << " Pa = " << result.peak / c.fc
                << " fc (implied " << expected / c.fc
                << " fc; without compaction damage "
                << implied_compressive_strength(c, false) / c.fc
                << " fc), damage at peak " << result.damage_at_peak << "\n";
    }
}



// Uniaxial tension, quasi-static: the peak is the model's tensile strength
// ft = 3 A fc T / (3 T + A fc), where the uniaxial path (sigma_eq = sigma,
// P = -sigma/3) meets the tensile branch A fc (1 + P/T) of the strength
// surface. It is reached before the pressure limit -T, since ft/3 < T
// always. The brief's tolerance is 5%; the step (log strain 2e-7, ~7 kPa)
// allows 0.5%.
TEST(HolmquistJohnsonCook, UniaxialTensionPeakIsTheImpliedTensileStrength)
{
  for (const std::string preset : {"hanchak 48 MPa", "hanchak 140 MPa"})
    {
      const auto           model    = make_model(preset, {true, true, true});
      const HJCConstants   c        = model->constants();
      const UniaxialResult result   = uniaxial(*model, 1e-3, 2e-7);
      const double         expected = implied_tensile_strength(c);
      EXPECT_NEAR(result.peak, expected, 0.005 * expected) << preset;
      EXPECT_LT(expected / 3., c.T);
      EXPECT_TRUE(result.damage_monotone) << preset;
      std::cout << "[ measured ] " << preset << ": uniaxial tension peak "
                << result.peak
                << " Pa (ft = 3 A fc T/(3T + A fc) = " << expected
                << " Pa = " << expected / c.T << " T)\n";
    }
}



// Rate term. (1) Isochoric extension F = diag(e^x, e^-x/2, e^-x/2) keeps
// P = 0, where the strength is A fc (1 + C ln(eps_dot/eps0)): the yield
// stress at 100 /s over the one at 1e-2 /s is 1 + C ln 100 (to 1e-4: the
// Biot rate differs from the log rate by O(strain) ~ 1e-3 inside the log).
// (2) Uniaxial compression: the peak ratio 100 /s over 1 /s is within 2% of
// 1 + C ln 100 (it is larger, because P = sigma/3 rises with the strength
// and B P*^N with it), and 1 /s over 1e-3 /s is exactly 1 (both below
// eps0).
TEST(HolmquistJohnsonCook, RateTermScalesTheStrength)
{
  const auto         model = make_model("hanchak 48 MPa", {true, true, false});
  const HJCConstants c     = model->constants();
  const auto         yield_in_extension = [&](const double rate) {
    MaterialPoint point(*model);
    const double  step = 1e-6;
    for (double x = step; x < 0.1; x += step)
      {
        point.step(diagonal(std::exp(x), std::exp(-x / 2), std::exp(-x / 2)),
                   step / rate);
        if (point.state[1] > 0.)
          {
            const Tensor2 s = point.cauchy();
            return s[0][0] - s[1][1];
          }
      }
    ADD_FAILURE() << "no yield in isochoric extension";
    return 0.;
  };
  const double ratio_shear =
    yield_in_extension(100.) / yield_in_extension(1e-2);
  EXPECT_NEAR(ratio_shear, 1. + c.C * std::log(100.), 1e-4);
  EXPECT_NEAR(yield_in_extension(1e-2), c.A * c.fc, 1e-6 * c.A * c.fc);

  const auto   full         = make_model("hanchak 48 MPa", {true, true, true});
  const double peak_100     = uniaxial(*full, -100., 2e-6).peak;
  const double peak_1       = uniaxial(*full, -1., 2e-6).peak;
  const double peak_0001    = uniaxial(*full, -1e-3, 2e-6).peak;
  const double ratio_100    = peak_100 / peak_1;
  const double expected_100 = 1. + c.C * std::log(100.);
  EXPECT_NEAR(ratio_100, expected_100, 0.02 * expected_100);
  EXPECT_NEAR(peak_1 / peak_0001, 1., 1e-12);
  std::cout << "[ measured ] strength ratio 100/s : 1e-2/s at P = 0: "
            << ratio_shear
            << "; uniaxial compression peak ratio 100/s : 1/s: " << ratio_100
            << " (1 + C ln 100 = " << expected_100
            << "); 1/s : 1e-3/s: " << peak_1 / peak_0001 << "\n";
}



// Damage, plastic strain and mu_max never decrease along a random walk of
// the deformation gradient that crushes, shears and stretches the point
// (steps of 1e-4, drifting into compression and back to tension), and the
// damage reaches 1 and stays there.
TEST(HolmquistJohnsonCook, DamageNeverDecreases)
{
  const auto    model = make_model("hanchak 48 MPa", {true, true, true});
  MaterialPoint point(*model);
  std::mt19937  rng(7);
  std::uniform_real_distribution<double> u(-1e-4, 1e-4);
  Tensor2                                F = identity();
  double                                 D = 0., eps_p = 0., mu_max = 0.;
  for (unsigned int n = 0; n < 20000; ++n)
    {
      // Compression drift for the first half, tension drift after.
      const double drift = n < 10000 ? -5e-6 : 1e-5;
      for (unsigned int i = 0; i < 3; ++i)
        for (unsigned int j = 0; j < 3; ++j)
          F[i][j] += u(rng) + (i == j ? drift : 0.);
      point.step(F, 1e-6);
      ASSERT_GE(point.state[0], mu_max);
      ASSERT_GE(point.state[1], D);
      ASSERT_GE(point.state[2], eps_p);
      ASSERT_LE(point.state[1], 1.);
      mu_max = point.state[0];
      D      = point.state[1];
      eps_p  = point.state[2];
    }
  EXPECT_EQ(D, 1.);
  // Fully damaged: no tensile pressure left.
  EXPECT_GE(point.pressure(), 0.);
  std::cout << "[ measured ] random walk: mu_max " << mu_max
            << ", plastic strain " << eps_p << ", damage " << D << "\n";
}



// Objectivity: a damaged, stressed point (compressed and sheared until
// D > 0.05, then unloaded a little so that it is inside its yield surface)
// under a superposed rigid rotation Q(t) in 20 steps up to 90 degrees about
// an oblique axis keeps sigma = Q sigma_0 Q^T and its state. Tolerance 1e-8
// of |sigma| (observed: round-off of the polar decomposition, ~1e-15).
TEST(HolmquistJohnsonCook, RigidRotationRotatesTheStress)
{
  const auto    model = make_model("hanchak 48 MPa", {true, true, true});
  MaterialPoint point(*model);
  Tensor2       H;
  H[0][0]  = -1.;
  H[1][1]  = 0.3;
  H[2][2]  = 0.2;
  H[0][1]  = 0.6;
  H[1][2]  = -0.2;
  double t = 0.;
  while (point.state[1] < 0.05 && t < 0.2)
    {
      t += 1e-5;
      // dt = 1 s: quasi-static (rate factor 1), so that the rotation steps,
      // which have zero strain rate, see the same strength.
      point.step(identity() + t * H, 1.);
    }
  ASSERT_GT(point.state[1], 0.05);
  const double eps_p = point.state[2];
  point.step(identity() + (t - 2e-5) * H, 1.);
  ASSERT_EQ(point.state[2], eps_p) << "the unloading step was plastic";

  const Tensor2             sigma_0 = point.cauchy();
  const std::vector<double> state_0 = point.state;
  const Tensor2             F_0     = point.F;
  dealii::Tensor<1, 3>      axis({1., 2., -0.5});
  axis /= axis.norm();
  for (unsigned int k = 1; k <= 20; ++k)
    {
      const Tensor2 Q = rotation(axis, 0.5 * M_PI * k / 20.);
      point.step(Q * F_0, 1e-6);
      const Tensor2 expected = Q * sigma_0 * dealii::transpose(Q);
      EXPECT_LE((point.cauchy() - expected).norm(), 1e-8 * sigma_0.norm())
        << "step " << k;
    }
  for (unsigned int i = 0; i < 3; ++i)
    EXPECT_NEAR(point.state[i], state_0[i], 1e-14) << i;
  std::cout << "[ measured ] rotation: damage " << state_0[1]
            << ", |sigma| = " << sigma_0.norm() << " Pa, error after 90 deg "
            << (point.cauchy() -
                rotation(axis, 0.5 * M_PI) * sigma_0 *
                  dealii::transpose(rotation(axis, 0.5 * M_PI)))
                   .norm() /
                 sigma_0.norm()
            << "\n";
}



// With every effect off the model has no state and is linear elastic with
// K = Pcrush/mucrush and G: Hooke's law at small strain (to the O(strain)
// of the finite-strain measures, tolerance 1e-5), P = K mu exactly far
// beyond crush and in tension beyond T, and sigma_xx - sigma_yy = 2 G e
// for F = diag(1 + e, 1, 1), far beyond SFMAX fc. The state grows only with
// the effects that need it.
TEST(HolmquistJohnsonCook, EffectsOffIsLinearElastic)
{
  const auto model     = make_model("hanchak 48 MPa", {false, false, false});
  const HJCConstants c = model->constants();
  const double       K = c.P_crush / c.mu_crush, G = c.shear_modulus;
  EXPECT_EQ(model->n_state_variables(), 0u);
  EXPECT_TRUE(model->state_variable_names().empty());

  std::mt19937                           rng(3);
  std::uniform_real_distribution<double> u(-1e-6, 1e-6);
  for (unsigned int sample = 0; sample < 10; ++sample)
    {
      Tensor2 F = identity();
      for (unsigned int i = 0; i < 3; ++i)
        for (unsigned int j = 0; j < 3; ++j)
          F[i][j] += u(rng);
      MaterialPoint point(*model);
      point.step(F, 1e-6);
      const Tensor2 eps = 0.5 * (F + dealii::transpose(F)) - identity();
      const double  tr  = eps[0][0] + eps[1][1] + eps[2][2];
      Tensor2       hooke;
      for (unsigned int i = 0; i < 3; ++i)
        for (unsigned int j = 0; j < 3; ++j)
          hooke[i][j] = 2. * G * (eps[i][j] - (i == j ? tr / 3. : 0.)) +
                        (i == j ? K * tr : 0.);
      EXPECT_LE((point.cauchy() - hooke).norm(), 1e-5 * hooke.norm());
    }

  for (const double mu : {0.3, -0.01})
    {
      MaterialPoint point(*model);
      point.step(hydrostatic(mu), 1e-6);
      EXPECT_NEAR(point.pressure(), K * mu, 1e-12 * K * std::abs(mu));
    }
  for (const double e : {0.05, -0.05})
    {
      MaterialPoint point(*model);
      point.step(diagonal(1. + e, 1., 1.), 1e-6);
      const Tensor2 sigma = point.cauchy();
      EXPECT_NEAR(sigma[0][0] - sigma[1][1], 2. * G * e, 1e-12 * G);
      EXPECT_GT(std::abs(sigma[0][0] - sigma[1][1]), 2. * c.SFMAX * c.fc);
    }

  EXPECT_EQ(
    make_model("hanchak 48 MPa", {false, false, true})->n_state_variables(),
    1u);
  EXPECT_EQ(
    make_model("hanchak 48 MPa", {true, false, false})->n_state_variables(),
    8u);
  for (const EffectsOn on : {EffectsOn{true, true, true},
                             EffectsOn{false, false, true},
                             EffectsOn{true, false, false}})
    {
      const auto m = make_model("hanchak 48 MPa", on);
      EXPECT_EQ(m->state_variable_names().size(), m->n_state_variables());
    }
  EXPECT_EQ(
    make_model("hanchak 48 MPa", {true, true, true})->state_variable_names()[1],
    "damage");

  // Pressure function off with damage on: the pressure stays linear
  // through crush (up to the tension limit).
  const auto    linear = make_model("hanchak 48 MPa", {true, false, false});
  MaterialPoint point(*linear);
  point.step(hydrostatic(0.05), 1e-6);
  EXPECT_NEAR(point.pressure(), K * 0.05, 1e-12 * K * 0.05);
}



// wave_speed() bounds the largest eigenvalue of the acoustic tensor of the
// incremental tangent (central differences, accurate to ~1e-6) in the
// virgin state (where it is exact), after compaction in the transition
// region and in the fully dense region, and when sheared to damage, each
// unloaded slightly so that the tangent is the elastic (unloading) one; and
// it is not uselessly loose (within a factor 2 in c^2). On the yield
// surface the return map's tangent can exceed K + 4/3 G near P = 0, where
// d sigma_y / dP = B N P*^(N-1) fc is unbounded: the stress then follows the
// falling surface, which dissipates and does not limit the stable step
// (doc §5), so plastic states are not compared here.
TEST(HolmquistJohnsonCook, WaveSpeedBoundsTheAcousticTensor)
{
  const auto         model = make_model("hanchak 48 MPa", {true, true, true});
  const HJCConstants c     = model->constants();
  const double       K     = c.P_crush / c.mu_crush;
  std::mt19937       rng(11);

  MaterialPoint virgin(*model);
  EXPECT_NEAR(model->reference_wave_speed(),
              std::sqrt((K + 4. / 3. * c.shear_modulus) / c.density),
              1e-12 * 4000.);

  std::vector<MaterialPoint> points(4, MaterialPoint(*model));
  for (unsigned int i = 1; i <= 50; ++i)
    {
      points[1].step(hydrostatic(0.05 * i / 50.), 1e-6);
      points[2].step(hydrostatic(0.15 * i / 50.), 1e-6);
      if (i <= 20)
        points[3].step(identity() + 2e-4 * i * diagonal(-1., 0.5, 0.5), 1e-6);
    }
  points[1].step(hydrostatic(0.0495), 1e-6);
  points[2].step(hydrostatic(0.1495), 1e-6);
  const double eps_p = points[3].state[2];
  EXPECT_GT(points[3].state[1], 0.);
  points[3].step(identity() + 2e-4 * 19 * diagonal(-1., 0.5, 0.5), 1e-6);
  ASSERT_EQ(points[3].state[2], eps_p) << "unloading was plastic";
  for (unsigned int k = 0; k < points.size(); ++k)
    {
      const double eigenvalue = max_acoustic_eigenvalue(points[k], rng);
      const double bound =
        c.density *
        std::pow(model->wave_speed(points[k].F, points[k].state.data()), 2);
      EXPECT_GE(bound, eigenvalue * (1. - 1e-6)) << "state " << k;
      EXPECT_LE(bound, 2. * eigenvalue) << "state " << k;
      std::cout << "[ measured ] wave speed bound / acoustic eigenvalue, state "
                << k << ": " << bound / eigenvalue << "\n";
    }
}



// Parameters: a preset entry is overridden by a value, Preset = none needs
// every entry, and nonsense is refused with a message that names the entry
// (the front end points at its line).
TEST(HolmquistJohnsonCook, ParametersAreCheckedAndNamed)
{
  const auto  model = create(hjc_input("    set fc = 50e6\n"));
  const auto &hjc   = dynamic_cast<const HolmquistJohnsonCook &>(*model);
  EXPECT_EQ(hjc.constants().fc, 50e6);
  EXPECT_EQ(hjc.constants().K3, 208e9);
  EXPECT_EQ(model->reference_density(), 2440.);

  const std::string path = "Material/Holmquist johnson cook/";
  const struct
  {
    std::string lines, entry, message;
  } cases[] = {
    {"set Plock = 1e7",
     "Plock",
     "Material/Holmquist johnson cook/Plock: must be greater than Pcrush = "
     "1.6e7 Pa, got 1e7"},
    {"set mulock = 0.001",
     "mulock",
     "mulock: must be greater than mucrush = 0.001, got 0.001"},
    {"set K1 = 0", "K1", "K1: must be positive (Pa), got 0"},
    {"set K1 = 1e10",
     "K1",
     "K1: must be greater than the elastic bulk modulus Pcrush/mucrush = "
     "1.6e10 Pa"},
    {"set EFMIN = -0.01", "EFMIN", "EFMIN: must be non-negative, got -0.01"},
    {"set SFMAX = 0.79",
     "SFMAX",
     "SFMAX: must be greater than A = 0.79, got "
     "0.79"},
    {"set T = 0", "T", "T: must be positive (Pa), got 0"},
    {"set D1 = -1", "D1", "D1: must be positive, got -1"},
    {"set Shear modulus = -3e9", "Shear modulus", "must be positive (Pa)"},
    {"set fc = 48 MPa", "fc", "fc: must be a finite number, got '48 MPa'"},
    {"set A = nan", "A", "A: must be a finite number, got 'nan'"},
    {"set K3 = -208e9", "K3", "must rise for 0 <= mubar <= 1"},
    {"set Plock = 1e12", "Plock", "reached by the fully dense curve"},
    {"set mulock = 0.002", "Plock", "softer than the elastic bulk modulus"},
    {"set Preset = none\nset Density = 2440\nset Shear modulus = 1e10",
     "Preset",
     "Preset = none, but these entries are not set: A, B, N, C, fc, T, eps0, "
     "EFMIN, SFMAX, Pcrush, mucrush, Plock, mulock, D1, D2, K1, K2, K3."}};
  for (const auto &c : cases)
    {
      const auto [message, entry] =
        input_error([&] { create(hjc_input(c.lines + "\n")); });
      EXPECT_EQ(entry, path + c.entry) << c.lines << ": " << message;
      EXPECT_TRUE(contains(message, c.message)) << c.lines << ": " << message;
    }

  // Preset = none with every entry given is the same model as the preset.
  std::string all = "set Preset = none\n";
  for (const auto &[name, value] :
       std::vector<std::pair<std::string, std::string>>{
         {"Density", "2440"},  {"Shear modulus", "14.86e9"},
         {"A", "0.79"},        {"B", "1.60"},
         {"N", "0.61"},        {"C", "0.007"},
         {"fc", "48e6"},       {"T", "4e6"},
         {"eps0", "1.0"},      {"EFMIN", "0.01"},
         {"SFMAX", "7.0"},     {"Pcrush", "16e6"},
         {"mucrush", "0.001"}, {"Plock", "0.80e9"},
         {"mulock", "0.10"},   {"D1", "0.04"},
         {"D2", "1.0"},        {"K1", "85e9"},
         {"K2", "-171e9"},     {"K3", "208e9"}})
    all += "set " + name + " = " + value + "\n";
  const auto none = create(hjc_input(all));
  EXPECT_EQ(
    dynamic_cast<const HolmquistJohnsonCook &>(*none).lock_volumetric_strain(),
    make_model("hanchak 48 MPa", {true, true, true})->lock_volumetric_strain());
}



// The model claims exactly the effects it simulates: damage, rate effect and
// pressure function (cracking is the particles', not the model's), and the
// rate term without damage (which has no strength to scale) is refused.
TEST(HolmquistJohnsonCook, EffectsAreExactlyTheSupportedOnes)
{
  const auto model = make_model("hanchak 48 MPa", {true, true, true});
  EXPECT_EQ(
    model->supported_effects(),
    (std::vector<std::string>{"damage", "rate effect", "pressure function"}));
  const auto [rate, rate_entry] = input_error([] {
    create("subsection Effects\n  set Rate effect = true\nend\n"
           "subsection Material\n  set Model name = holmquist johnson cook\n"
           "end\n");
  });
  EXPECT_EQ(rate_entry, "Effects/Rate effect");
  EXPECT_TRUE(contains(rate, "Set Damage = true")) << rate;
}



// An inverted point (det F <= 0) is an error, not a stress.
TEST(HolmquistJohnsonCook, InvertedPointIsRefused)
{
  const auto    model = make_model("hanchak 48 MPa", {true, true, true});
  MaterialPoint point(*model);
  EXPECT_THROW(point.step(diagonal(-1., 1., 1.), 1e-6), std::runtime_error);
  EXPECT_THROW(model->wave_speed(diagonal(1., 0., 1.), point.state.data()),
               std::runtime_error);
}
