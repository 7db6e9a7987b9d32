// Single-point tests of the elastic material models: "linear elastic" with
// small-strain and corotational kinematics, and "neo-Hookean". Each test
// states the property it checks; tolerances say why they have their size.
#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/symmetric_tensor.h>

#include <spall/material/linear_elastic.h>
#include <spall/material/neo_hookean.h>

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <memory>
#include <random>
#include <string>
#include <vector>

namespace
{
  using Spall::Material::Interface;
  using Spall::Material::LinearElastic;
  using Spall::Material::NeoHookean;
  using Spall::Material::PointBatch;
  using Spall::Material::Tensor2;

  // Normal-strength concrete.
  constexpr double density = 2400.;
  constexpr double E       = 30.e9;
  constexpr double nu      = 0.2;
  const double     lambda  = E * nu / ((1. + nu) * (1. - 2. * nu));
  const double     mu      = E / (2. * (1. + nu));

  std::string
  elastic_prm()
  {
    return "set Density = 2400\n"
           "set Young's modulus = 30e9\n"
           "set Poisson's ratio = 0.2\n";
  }

  /** One model under test with its strain energy density. */
  struct Case
  {
    std::string                            name;
    std::shared_ptr<Interface>             model;
    std::function<double(const Tensor2 &)> energy;
    bool                                   objective;
  };

  std::shared_ptr<LinearElastic>
  make_linear_elastic(const std::string &kinematics)
  {
    dealii::ParameterHandler prm;
    LinearElastic::declare_parameters(prm);
    prm.parse_input_from_string(elastic_prm() +
                                "set Kinematics = " + kinematics + "\n");
    auto model = std::make_shared<LinearElastic>();
    model->parse_parameters(prm);
    return model;
  }

  std::shared_ptr<NeoHookean>
  make_neo_hookean()
  {
    dealii::ParameterHandler prm;
    NeoHookean::declare_parameters(prm);
    prm.parse_input_from_string(elastic_prm());
    auto model = std::make_shared<NeoHookean>();
    model->parse_parameters(prm);
    return model;
  }

  std::vector<Case>
  all_cases()
  {
    std::vector<Case> cases;
    for (const std::string kinematics : {"small strain", "corotational"})
      {
        const auto model = make_linear_elastic(kinematics);
        cases.push_back({"linear elastic, " + kinematics,
                         model,
                         [model](const Tensor2 &F) {
                           return model->strain_energy_density(F);
                         },
                         kinematics == "corotational"});
      }
    const auto model = make_neo_hookean();
    cases.push_back(
      {"neo-Hookean",
       model,
       [model](const Tensor2 &F) { return model->strain_energy_density(F); },
       true});
    return cases;
  }

  Tensor2
  identity()
  {
    Tensor2 I;
    for (unsigned int d = 0; d < 3; ++d)
      I[d][d] = 1.;
    return I;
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

  Tensor2
  random_rotation(std::mt19937 &rng)
  {
    std::normal_distribution<double> normal;
    dealii::Tensor<1, 3>             axis;
    for (unsigned int d = 0; d < 3; ++d)
      axis[d] = normal(rng);
    std::uniform_real_distribution<double> angle(-M_PI, M_PI);
    return rotation(axis / axis.norm(), angle(rng));
  }

  /** I + a random matrix of entries in [-amplitude, amplitude], det > 0. */
  Tensor2
  random_deformation(std::mt19937 &rng, const double amplitude)
  {
    std::uniform_real_distribution<double> u(-amplitude, amplitude);
    while (true)
      {
        Tensor2 F = identity();
        for (unsigned int i = 0; i < 3; ++i)
          for (unsigned int j = 0; j < 3; ++j)
            F[i][j] += u(rng);
        if (dealii::determinant(F) > 0.2)
          return F;
      }
  }

  Tensor2
  stress(const Interface &model, const Tensor2 &F)
  {
    Tensor2    P;
    PointBatch batch;
    batch.n     = 1;
    batch.F     = &F;
    batch.F_old = &F;
    batch.dt    = 1e-7;
    batch.P     = &P;
    model.update(batch);
    return P;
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

  const dealii::Tensor<1, 3> e_z({0., 0., 1.});

  /**
   * Largest eigenvalue of the acoustic tensor Q_ik(n) = A_iJkL n_J n_L of
   * A = dP/dF over the coordinate directions and 300 random ones, A by
   * central differences of P.
   */
  double
  max_acoustic_eigenvalue(const Interface &model,
                          const Tensor2   &F,
                          std::mt19937    &rng)
  {
    const double h = 1e-6;
    double       A[3][3][3][3];
    for (unsigned int k = 0; k < 3; ++k)
      for (unsigned int l = 0; l < 3; ++l)
        {
          Tensor2 Fp = F, Fm = F;
          Fp[k][l] += h;
          Fm[k][l] -= h;
          const Tensor2 dP = (stress(model, Fp) - stress(model, Fm)) / (2. * h);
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



// A stress-free reference configuration: P(I) = 0 for every model. The
// tolerance is round-off of stresses of order E.
TEST(ElasticModels, ZeroStressAtIdentity)
{
  for (const Case &c : all_cases())
    {
      const Tensor2 P = stress(*c.model, identity());
      EXPECT_LE(P.norm(), 1e-15 * E) << c.name;
    }
}



// Small uniaxial strain eps: sigma_xx = (lambda + 2 mu) eps and sigma_yy =
// sigma_zz = lambda eps; small shear gamma: sigma_xy = mu gamma. The models
// differ from this at second order, i.e. by a relative O(eps) = 1e-6; the
// tolerance 1e-5 allows a coefficient of 10 and is far above the round-off
// (1e-16 / eps = 1e-10).
TEST(ElasticModels, SmallStrainMatchesHookesLaw)
{
  const double eps = 1e-6;
  const double tol = 1e-5;
  for (const Case &c : all_cases())
    {
      const Tensor2 P = stress(*c.model, diagonal(1. + eps, 1., 1.));
      EXPECT_NEAR(P[0][0], (lambda + 2. * mu) * eps, tol * mu * eps) << c.name;
      EXPECT_NEAR(P[1][1], lambda * eps, tol * mu * eps) << c.name;
      EXPECT_NEAR(P[2][2], lambda * eps, tol * mu * eps) << c.name;
      for (unsigned int i = 0; i < 3; ++i)
        for (unsigned int j = 0; j < 3; ++j)
          if (i != j)
            {
              EXPECT_NEAR(P[i][j], 0., tol * mu * eps) << c.name;
            }

      // Simple shear F = I + gamma e_x (x) e_y.
      Tensor2 F       = identity();
      F[0][1]         = eps;
      const Tensor2 S = stress(*c.model, F);
      EXPECT_NEAR(S[0][1], mu * eps, tol * mu * eps) << c.name;
      EXPECT_NEAR(S[1][0], mu * eps, tol * mu * eps) << c.name;
      EXPECT_NEAR(S[0][0], 0., tol * mu * eps) << c.name;
    }
}



// Corotational uniaxial stretch has R = I and U = F, so Hooke's law holds
// exactly at any strain: a check of the polar decomposition's accuracy.
// Tolerance: round-off of the iteration, relative 1e-12.
TEST(ElasticModels, CorotationalUniaxialIsExactlyLinear)
{
  const auto model = make_linear_elastic("corotational");
  for (const double eps : {1e-8, 1e-4, 0.1, -0.3})
    {
      const Tensor2 P = stress(*model, diagonal(1. + eps, 1., 1.));
      EXPECT_NEAR(P[0][0],
                  (lambda + 2. * mu) * eps,
                  1e-12 * (lambda + 2. * mu) * std::abs(eps) + 1e-15 * E);
      EXPECT_NEAR(P[1][1],
                  lambda * eps,
                  1e-12 * (lambda + 2. * mu) * std::abs(eps) + 1e-15 * E);
    }
}



// Objectivity: superposing a rigid rotation Q rotates the first Piola-
// Kirchhoff stress, P(Q F) = Q P(F), for small and large deformations and
// for rotations up to and including 90 degrees. Tolerance: round-off
// relative to |P|.
TEST(ElasticModels, ObjectiveModelsRotateTheStress)
{
  std::mt19937 rng(1);
  for (const Case &c : all_cases())
    {
      if (!c.objective)
        continue;
      for (unsigned int sample = 0; sample < 20; ++sample)
        {
          const Tensor2 F = random_deformation(rng, sample < 10 ? 1e-3 : 0.3);
          const Tensor2 Q =
            sample % 2 == 0 ? rotation(e_z, M_PI / 2.) : random_rotation(rng);
          const Tensor2 P   = stress(*c.model, F);
          const Tensor2 PQ  = stress(*c.model, Q * F);
          const Tensor2 err = PQ - Q * P;
          EXPECT_LE(err.norm(), 1e-12 * P.norm() + 1e-15 * E)
            << c.name << ", sample " << sample;
        }
      // A pure rotation is stress free.
      EXPECT_LE(stress(*c.model, rotation(e_z, M_PI / 2.)).norm(), 1e-14 * E)
        << c.name;
    }
}



// Why "corotational" is the default: small strain is not objective. A rigid
// rotation by 90 degrees gives eps = sym(Q - I) = diag(-1, -1, 0), i.e. a
// stress of the order of the moduli instead of zero, and P(Q F) != Q P(F).
TEST(ElasticModels, SmallStrainIsNotObjective)
{
  const auto    model = make_linear_elastic("small strain");
  const Tensor2 Q     = rotation(e_z, M_PI / 2.);
  EXPECT_GT(stress(*model, Q).norm(), mu);

  const Tensor2 F   = diagonal(1.001, 1., 1.);
  const Tensor2 P   = stress(*model, F);
  const Tensor2 err = stress(*model, Q * F) - Q * P;
  EXPECT_GT(err.norm(), 10. * P.norm());
}



// Hyperelasticity: P = dW/dF, checked by central differences of the strain
// energy density, also under a 90 degree rotation. With step h = 1e-6 the
// truncation error is O(h^2 W''') ~ 1e-12 |P| and the round-off
// O(eps_mach W / h); observed errors are ~5e-10 |P|, the tolerance is
// 1e-8 |P|.
TEST(ElasticModels, StressIsTheDerivativeOfTheEnergy)
{
  std::mt19937 rng(2);
  const double h = 1e-6;
  for (const Case &c : all_cases())
    for (unsigned int sample = 0; sample < 10; ++sample)
      {
        Tensor2 F = random_deformation(rng, sample < 5 ? 1e-3 : 0.3);
        if (sample % 3 == 0)
          F = rotation(e_z, M_PI / 2.) * F;
        const Tensor2 P = stress(*c.model, F);
        Tensor2       P_fd;
        for (unsigned int i = 0; i < 3; ++i)
          for (unsigned int j = 0; j < 3; ++j)
            {
              Tensor2 Fp = F, Fm = F;
              Fp[i][j] += h;
              Fm[i][j] -= h;
              P_fd[i][j] = (c.energy(Fp) - c.energy(Fm)) / (2. * h);
            }
        EXPECT_LE((P - P_fd).norm(), 1e-8 * P.norm())
          << c.name << ", sample " << sample;
      }
}



// The time step uses reference_wave_speed() at start-up: the P-wave speed
// sqrt((lambda + 2 mu) / rho) of the undeformed material, to round-off.
TEST(ElasticModels, ReferenceWaveSpeed)
{
  const double c = std::sqrt((lambda + 2. * mu) / density);
  for (const Case &c_ : all_cases())
    EXPECT_NEAR(c_.model->reference_wave_speed(), c, 1e-14 * c) << c_.name;
}



// wave_speed(F) bounds the largest eigenvalue of the acoustic tensor
// Q_ik(n) = A_iJkL n_J n_L of A = dP/dF (the reference-configuration
// tangent, as the total Lagrangian step needs), for deformed states from
// small strain to large tension (where the corotational correction is
// active) and compression. A is formed by central differences of P with
// h = 1e-6, accurate to ~1e-9 relative; the tolerance 1e-6 covers that.
TEST(ElasticModels, WaveSpeedBoundsTheAcousticTensor)
{
  std::mt19937         rng(3);
  std::vector<Tensor2> states = {identity(),
                                 diagonal(0.7, 1., 1.),
                                 diagonal(1.5, 1., 1.),
                                 diagonal(3., 3., 3.),
                                 diagonal(2.5, 0.6, 1.2),
                                 rotation(e_z, 1.) * diagonal(4., 2., 2.5)};
  for (unsigned int s = 0; s < 4; ++s)
    states.push_back(random_deformation(rng, 0.4));

  for (const Case &c : all_cases())
    for (const Tensor2 &F : states)
      {
        const double max_eigenvalue = max_acoustic_eigenvalue(*c.model, F, rng);
        const double bound =
          density * std::pow(c.model->wave_speed(F, nullptr), 2);
        EXPECT_GE(bound, max_eigenvalue * (1. - 1e-6))
          << c.name << ", F = " << F;
        // Not uselessly loose: within a factor 2 in c^2 (observed: exact
        // at F = I and for small strain, at most 1.35 in these states).
        EXPECT_LE(bound, 2. * max_eigenvalue) << c.name << ", F = " << F;
      }
}



// The corotational tangent can exceed lambda + 2 mu: under strong
// volumetric tension the shear terms grow with lambda tr(U - I). With
// nu = 0.45 (lambda = 9 mu) and F = 4 Q the largest acoustic eigenvalue is
// 11.875 mu > lambda + 2 mu = 11 mu, and wave_speed() must cover it; its
// bound is exact for F = k Q.
TEST(ElasticModels, CorotationalWaveSpeedUnderStrongTension)
{
  dealii::ParameterHandler prm;
  LinearElastic::declare_parameters(prm);
  prm.parse_input_from_string("set Density = 1000\n"
                              "set Young's modulus = 1e9\n"
                              "set Poisson's ratio = 0.45\n");
  LinearElastic model;
  model.parse_parameters(prm);
  const double modulus = model.elastic_constants().p_wave_modulus();

  std::mt19937  rng(5);
  const Tensor2 F              = rotation(e_z, 0.5) * (4. * identity());
  const double  max_eigenvalue = max_acoustic_eigenvalue(model, F, rng);
  EXPECT_GT(max_eigenvalue, 1.05 * modulus);
  const double bound = 1000. * std::pow(model.wave_speed(F, nullptr), 2);
  EXPECT_GE(bound, max_eigenvalue * (1. - 1e-6));
  EXPECT_LE(bound, max_eigenvalue * (1. + 1e-6));
}



// Polar decomposition: R is a proper rotation and U = R^T F is symmetric
// positive definite, from small strain to stretches of 100 and near-singular
// F. Tolerances: round-off.
TEST(ElasticModels, PolarRotation)
{
  std::mt19937         rng(4);
  std::vector<Tensor2> states = {identity(),
                                 rotation(e_z, M_PI / 2.),
                                 diagonal(100., 0.01, 1.),
                                 diagonal(1e-3, 1., 1.),
                                 random_rotation(rng) * diagonal(5., 0.2, 1.) *
                                   random_rotation(rng)};
  for (unsigned int s = 0; s < 20; ++s)
    states.push_back(random_deformation(rng, s < 10 ? 1e-4 : 0.8));

  for (const Tensor2 &F : states)
    {
      const Tensor2 R = Spall::Material::polar_rotation(F);
      EXPECT_LE((dealii::transpose(R) * R - identity()).norm(), 1e-14)
        << "F = " << F;
      EXPECT_NEAR(dealii::determinant(R), 1., 1e-14);
      const Tensor2 U = dealii::transpose(R) * F;
      EXPECT_LE((U - dealii::transpose(U)).norm(), 1e-13 * U.norm())
        << "F = " << F;
      const auto lambdas = dealii::eigenvalues(dealii::symmetrize(U));
      EXPECT_GT(lambdas[2], 0.) << "F = " << F;
    }
}



// An inverted point (det F <= 0) is an error that names itself.
TEST(ElasticModels, InvertedPointThrows)
{
  const Tensor2 F = diagonal(-0.1, 1., 1.);
  for (const Case &c : all_cases())
    {
      try
        {
          stress(*c.model, F);
          ADD_FAILURE() << c.name << " accepted det F < 0";
        }
      catch (const std::runtime_error &error)
        {
          EXPECT_NE(std::string(error.what()).find("inverted material point"),
                    std::string::npos)
            << error.what();
        }
    }
}
