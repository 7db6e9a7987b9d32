// Axisymmetric (issue 2): a thick-walled concrete cylinder under internal
// pressure, brought to rest by dynamic relaxation, against Lamé's plane
// strain solution (parameter_files/lame-cylinder-axisymmetric.prm).
#include <gtest/gtest.h>

#include "../test_utilities.h"

#include <cmath>
#include <iostream>

TEST(Axisymmetric, LameCylinder)
{
  Spall::RunResult  result;
  const std::string dir =
    SpallTest::run_scene("lame-cylinder-axisymmetric.prm", "lame", {}, &result);
  ASSERT_EQ(result.status, "completed") << result.message;
  const auto probes = SpallTest::read_csv(dir + "/probes.csv");

  const double a = 0.1, b = 0.2, p = 10e6, E = 35.7e9, nu = 0.2;
  const double k       = p * a * a / (b * b - a * a);
  const double radii[] = {0.1, 0.125, 0.15, 0.175, 0.2};
  for (unsigned int i = 0; i < 5; ++i)
    {
      const double      r    = radii[i];
      const std::string pre  = "p" + std::to_string(i) + "_";
      const double      u_r  = probes.at(pre + "ux").back();
      const double      s_rr = probes.at(pre + "sxx").back();
      const double      s_tt = probes.at(pre + "szz").back();
      const double      u_exact =
        k / E * ((1 + nu) * (1 - 2 * nu) * r + (1 + nu) * b * b / r);
      const double s_rr_exact = k * (1 - b * b / (r * r));
      const double s_tt_exact = k * (1 + b * b / (r * r));
      std::cout << "r = " << r << ": u_r error " << u_r / u_exact - 1
                << ", sigma_rr error " << (s_rr - s_rr_exact) / p
                << " p, sigma_tt error " << s_tt / s_tt_exact - 1 << "\n";
      // The 2 %; displacement and hoop stress relative to their
      // exact values, the radial stress (zero at r = b) relative to p.
      EXPECT_LT(std::abs(u_r / u_exact - 1), 0.02);
      EXPECT_LT(std::abs(s_tt / s_tt_exact - 1), 0.02);
      EXPECT_LT(std::abs(s_rr - s_rr_exact), 0.02 * p);
    }
  // Dynamic relaxation has converged: the tube is at rest.
  const auto s = SpallTest::read_csv(dir + "/statistics.csv");
  EXPECT_LT(s.at("kinetic_energy").back(),
            1e-6 * s.at("internal_energy").back());
}
