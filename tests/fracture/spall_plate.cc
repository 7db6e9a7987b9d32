// Spall in uniaxial strain (issue 9; parameter_files/spall-plate-impact.prm):
// a flat compressive pulse of 22 us (half-amplitude length 89.4 mm at the
// uniaxial-strain wave speed) reflects from the free end of a concrete bar
// as tension, and net tension first appears half a pulse length from the
// free end, x_s = 0.3 - 0.0447 m, independently of the strength.
// - P = 10 MPa (about three times ft): the bar cracks, every crack lies
//   within 2 particle spacings of x_s and is normal to the bar (|n_x| >
//   0.9), and the run keeps its energy balance.
// - P = 2 MPa (below ft): no crack anywhere.
#include <gtest/gtest.h>

#include "../test_utilities.h"

#include <algorithm>
#include <cmath>
#include <iostream>

namespace
{
  const std::string scene = "spall-plate-impact.prm";

  constexpr double E = 3.6268e10, nu = 0.2, rho = 2440;
  constexpr double length = 0.3, spacing = 0.0025, duration = 22e-6;

  double
  wave_speed()
  {
    return std::sqrt(E * (1 - nu) / ((1 + nu) * (1 - 2 * nu) * rho));
  }
} // namespace



TEST(SpallPlate, CracksAtTheSpallPlaneOnly)
{
  Spall::RunResult  result;
  const std::string dir =
    SpallTest::run_scene(scene, "spall-plate", {}, &result);
  ASSERT_EQ(result.status, "completed") << result.message;
  const auto cracks = SpallTest::read_csv(dir + "/cracks.csv");
  ASSERT_TRUE(cracks.count("xx")) << "cracks.csv has no crack";
  const auto  &x     = cracks.at("xx");
  const auto  &nx    = cracks.at("nx");
  const double x_s   = length - 0.5 * wave_speed() * duration;
  double       worst = 0;
  for (unsigned int k = 0; k < x.size(); ++k)
    {
      worst = std::max(worst, std::abs(x[k] - x_s));
      EXPECT_GT(std::abs(nx[k]), 0.9) << "crack " << k << " at x = " << x[k];
    }
  std::cout << x.size() << " cracks, analytic spall plane x = " << x_s
            << " m, farthest crack " << worst / spacing
            << " spacings from it\n";
  EXPECT_GE(x.size(), 8u) << "the crack must cross the bar (8 particles)";
  EXPECT_LE(worst, 2 * spacing);

  const auto   statistics = SpallTest::read_csv(dir + "/statistics.csv");
  const double error      = statistics.at("energy_balance_error").back();
  std::cout << "energy balance error " << error << "\n";
  EXPECT_LT(error, 0.02);
}



TEST(SpallPlate, ElasticPulseMakesNoCrack)
{
  Spall::RunResult  result;
  const std::string dir = SpallTest::run_scene(
    scene,
    "spall-plate-elastic",
    {"Boundary conditions/Pressure/Function constants=P=2e6, T=2e-5, R=2e-6"},
    &result);
  ASSERT_EQ(result.status, "completed") << result.message;
  const auto cracks = SpallTest::read_csv(dir + "/cracks.csv");
  EXPECT_TRUE(cracks.empty() || cracks.at("xx").empty());
  const auto statistics = SpallTest::read_csv(dir + "/statistics.csv");
  EXPECT_EQ(statistics.at("n_cracks").back(), 0);
  EXPECT_EQ(statistics.at("n_released").back(), 0);
}
