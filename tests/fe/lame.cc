// The FE far field on the axisymmetric Lamé cylinder (issue 15): the scene
// of tests/time/lame.cc (parameter_files/lame-cylinder-axisymmetric.prm,
// dynamic relaxation to the static state) run as Discretization = fe and
// as coupled with an EFG zone at the loaded inner surface, against Lamé's
// solution. The hoop term of the FE internal force (-int P_tt N / r dV)
// and the axisymmetric pressure load (2 pi r on the faces) both enter.
// Then the same tube driven by a prescribed radial velocity on r = a
// (ramped to the displacement U, then held): Lamé's solution for the
// pressure p_U that gives u_r(a) = U, as fe, efg and coupled.
#include <gtest/gtest.h>

#include "../test_utilities.h"

#include <cmath>
#include <iostream>

namespace
{
  const double a = 0.1, b = 0.2, E = 35.7e9, nu = 0.2;

  /** Lamé's u_r(r) per unit internal pressure. Units: m/Pa. */
  double
  unit_displacement(const double r)
  {
    return a * a / (b * b - a * a) / E *
           ((1 + nu) * (1 - 2 * nu) * r + (1 + nu) * b * b / r);
  }

  // Probes at cell centres of the 0.005 m cells (r, z = 0.0075): an FE
  // probe reports the mean stress of its cell, which differs from the
  // point value at the centre by O(h^2) (6e-4 relative at r = a) but from
  // the value at a cell face by O(h) (6 % of p at r = a).
  const double radii[] = {0.1025, 0.1275, 0.1525, 0.1775, 0.1975};

  /** Run the Lamé scene with @p overrides; p is the (equivalent) pressure. */
  void
  check_lame(const std::string       &name,
             std::vector<std::string> overrides,
             const double             p = 10e6)
  {
    const double k = p * a * a / (b * b - a * a);
    std::string  points;
    for (const double r : radii)
      points += (points.empty() ? "" : "; ") + std::to_string(r) + ", 0.0075";
    overrides.push_back("Output/Probe points=" + points);
    Spall::RunResult  result;
    const std::string dir = SpallTest::run_scene(
      "lame-cylinder-axisymmetric.prm", name, overrides, &result);
    ASSERT_EQ(result.status, "completed") << result.message;
    const auto probes = SpallTest::read_csv(dir + "/probes.csv");
    double     worst  = 0;
    for (unsigned int i = 0; i < std::size(radii); ++i)
      {
        const double      r   = radii[i];
        const std::string pre = "p" + std::to_string(i) + "_";
        const double      e_u =
          probes.at(pre + "ux").back() / (p * unit_displacement(r)) - 1;
        const double e_rr =
          (probes.at(pre + "sxx").back() - k * (1 - b * b / (r * r))) / p;
        const double e_tt =
          probes.at(pre + "szz").back() / (k * (1 + b * b / (r * r))) - 1;
        std::cout << name << " r = " << r << ": u_r " << e_u << ", sigma_rr "
                  << e_rr << " p, sigma_tt " << e_tt << "\n";
        // The 2 %: Q1 at 20 cells across the wall stays below
        // 0.25 %, the particles below 1.2 % (measured, velocity-driven
        // efg the largest); a halved hoop force moves u_r(a) by 80 %.
        // sigma_rr (zero at r = b) relative to p.
        EXPECT_LT(std::abs(e_u), 0.02);
        EXPECT_LT(std::abs(e_rr), 0.02);
        EXPECT_LT(std::abs(e_tt), 0.02);
        worst =
          std::max({worst, std::abs(e_u), std::abs(e_rr), std::abs(e_tt)});
      }
    std::cout << name << ": largest error " << worst << "\n";
    // Dynamic relaxation has converged: the tube is at rest.
    const auto s = SpallTest::read_csv(dir + "/statistics.csv");
    EXPECT_LT(s.at("kinetic_energy").back(),
              1e-6 * s.at("internal_energy").back());
  }
} // namespace



TEST(FeLame, FiniteElements)
{
  check_lame("fe-lame-fe", {"Discretization=fe"});
}

namespace
{
  // EFG zone at the loaded inner surface (the impact side of a Hanchak
  // slab is particles too), its band reaching r = 0.14 + 2 support radii.
  const std::vector<std::string> coupled_zone = {
    "Discretization=coupled",
    "Coupling/Zone shape=box",
    "Coupling/Zone lower corner=0.05, -1",
    "Coupling/Zone upper corner=0.14, 1"};
} // namespace

TEST(FeLame, Coupled)
{
  check_lame("fe-lame-coupled", coupled_zone);
}

namespace
{
  // u_r(a) = U: the velocity U / T over the scene's ramp time T = 2e-4 s.
  const double                   U               = 5e-5;
  const std::vector<std::string> velocity_driven = {
    "Boundary conditions/Pressure boundaries=",
    "Boundary conditions/Velocity boundaries=0",
    "Boundary conditions/Prescribed velocity/Function constants=U=5e-5, "
    "T=2e-4",
    "Boundary conditions/Prescribed velocity/Function expression=if(t < T, "
    "U/T, 0); 0",
    "Boundary conditions/Prescribed velocity/Components=x"};

  std::vector<std::string>
  with(std::vector<std::string> a, const std::vector<std::string> &b)
  {
    a.insert(a.end(), b.begin(), b.end());
    return a;
  }
} // namespace

TEST(FeLame, VelocityDrivenFiniteElements)
{
  check_lame("fe-lame-velocity-fe",
             with({"Discretization=fe"}, velocity_driven),
             U / unit_displacement(a));
}

TEST(FeLame, VelocityDrivenParticles)
{
  check_lame("fe-lame-velocity-efg",
             with({"Discretization=efg"}, velocity_driven),
             U / unit_displacement(a));
}

TEST(FeLame, VelocityDrivenCoupled)
{
  check_lame("fe-lame-velocity-coupled",
             with(coupled_zone, velocity_driven),
             U / unit_displacement(a));
}
