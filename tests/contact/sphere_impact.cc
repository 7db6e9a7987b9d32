// Contact (issue 9): a rigid sphere strikes a free elastic block along its
// axis (parameter_files/sphere-rebound-axisymmetric.prm, frictionless).
// - Momentum: the contact forces act on the block and on the sphere in
//   equal and opposite measure, so the total momentum is the sphere's
//   initial one to round-off at every step.
// - Rebound: after separation, the kinetic energy of the sphere and of the
//   block's rigid motion is within 3 % of the initial one (what stays
//   behind is the block's vibration), and the sphere moves backwards.
// - Hertz: the contact is quasi-static, so the peak force and the contact
//   time are Hertz's for a rigid sphere on an elastic half-space with the
//   reduced mass m* = m M / (m + M), within 10 %.
// - The same scene with Discretization = fe gives the same rebound and
//   Hertz figures within 5 % of the EFG run.
#include <gtest/gtest.h>

#include "../test_utilities.h"

#include <algorithm>
#include <cmath>
#include <iostream>

namespace
{
  const std::string scene = "sphere-rebound-axisymmetric.prm";

  // The scene's data.
  constexpr double rho_block = 1000, E = 1e9, nu = 0.3, side = 0.012;
  constexpr double radius = 0.005, rho_sphere = 7850, v0 = 5;

  struct Impact
  {
    double max_momentum_error = 0;
    double recovered          = 0;
    double rebound_velocity   = 0;
    double peak_force         = 0;
    double contact_time       = 0;
    double energy_error       = 0;
  };

  Impact
  run(const std::string &discretization)
  {
    Spall::RunResult  result;
    const std::string dir =
      SpallTest::run_scene(scene,
                           "sphere-" + discretization,
                           {"Discretization=" + discretization},
                           &result);
    EXPECT_EQ(result.status, "completed") << result.message;
    const auto s = SpallTest::read_csv(dir + "/statistics.csv");

    const double m = rho_sphere * 4.0 / 3.0 * M_PI * std::pow(radius, 3);
    const double M = rho_block * M_PI * side * side * side;
    Impact       r;
    const auto  &p = s.at("momentum_y");
    // statistics.csv has ten significant digits: relative to its own first
    // row, momentum is conserved to that precision or better.
    const double p0 = p.front();
    EXPECT_LT(std::abs(p0 / (m * v0) - 1), 1e-9);
    for (const double pk : p)
      r.max_momentum_error =
        std::max(r.max_momentum_error, std::abs(pk - p0) / p0);
    const auto &n_contacts = s.at("n_contacts");
    const auto &force      = s.at("contact_force");
    const auto &time       = s.at("time");
    double      first = -1, last = -1;
    for (unsigned int k = 0; k < time.size(); ++k)
      if (n_contacts[k] > 0)
        {
          if (first < 0)
            first = time[k];
          last         = time[k];
          r.peak_force = std::max(r.peak_force, force[k]);
        }
    r.contact_time = last - first;
    EXPECT_EQ(n_contacts.back(), 0) << "still in contact at the end";
    const double v_end   = s.at("projectile_velocity").back();
    const double P_block = p.back() - m * v_end;
    r.recovered = (0.5 * m * v_end * v_end + 0.5 * P_block * P_block / M) /
                  (0.5 * m * v0 * v0);
    r.rebound_velocity = v_end;
    r.energy_error     = *std::max_element(s.at("energy_balance_error").begin(),
                                       s.at("energy_balance_error").end());
    std::cout << discretization << ": momentum error " << r.max_momentum_error
              << ", recovered kinetic energy " << r.recovered
              << ", rebound velocity " << v_end << " m/s, peak force "
              << r.peak_force << " N, contact time " << r.contact_time
              << " s, max energy balance error " << r.energy_error << "\n";
    return r;
  }

  /** Hertz: rigid sphere of radius R on a half-space, reduced mass. */
  struct Hertz
  {
    double peak_force, contact_time, rebound_velocity;
  };

  Hertz
  hertz()
  {
    const double m      = rho_sphere * 4.0 / 3.0 * M_PI * std::pow(radius, 3);
    const double M      = rho_block * M_PI * side * side * side;
    const double m_star = m * M / (m + M);
    const double E_star = E / (1 - nu * nu);
    const double k      = 4.0 / 3.0 * E_star * std::sqrt(radius);
    // Energy: m* v^2 / 2 = (2/5) k delta^{5/2}.
    const double delta = std::pow(5.0 / 4.0 * m_star * v0 * v0 / k, 0.4);
    // Johnson, Contact Mechanics (1985), eq. 11.24: t = 2.94 delta / v.
    const double t_c = 2.943 * delta / v0;
    return {k * std::pow(delta, 1.5), t_c, (m - M) / (m + M) * v0};
  }
} // namespace



TEST(SphereImpact, EFGMomentumReboundHertz)
{
  const Impact r = run("efg");
  const Hertz  h = hertz();
  std::cout << "Hertz: peak force " << h.peak_force << " N, contact time "
            << h.contact_time << " s; rigid-body rebound " << h.rebound_velocity
            << " m/s\n";
  // Round-off of the sums over 3,600 particles and a few thousand steps.
  EXPECT_LT(r.max_momentum_error, 1e-10);
  EXPECT_GT(r.recovered, 0.97);
  EXPECT_LT(r.recovered, 1.001);
  // The sphere rebounds; with m/M = 0.76 its velocity is the small
  // difference of the two bodies' (rigid-body value above), so the few per
  // cent of energy left in the block's vibration move it by about 10 %.
  EXPECT_LT(r.rebound_velocity, 0);
  EXPECT_LT(std::abs(r.peak_force / h.peak_force - 1), 0.10);
  EXPECT_LT(std::abs(r.contact_time / h.contact_time - 1), 0.10);
  EXPECT_LT(r.energy_error, 0.01);
}



TEST(SphereImpact, FEAgreesWithEFG)
{
  const Impact efg = run("efg");
  const Impact fe  = run("fe");
  EXPECT_LT(fe.max_momentum_error, 1e-10);
  EXPECT_LT(std::abs(fe.recovered / efg.recovered - 1), 0.05);
  EXPECT_LT(std::abs(fe.rebound_velocity / efg.rebound_velocity - 1), 0.05);
  EXPECT_LT(std::abs(fe.peak_force / efg.peak_force - 1), 0.05);
  EXPECT_LT(std::abs(fe.contact_time / efg.contact_time - 1), 0.05);
}
