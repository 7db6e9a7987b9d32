// Energy (issue 2): a 3D elastic block in free vibration for 20,000 steps
// keeps its total energy within 0.5 %, the stabilisation energy stays below
// 1 % of the internal energy, an hourglass pattern in the initial velocity
// does not grow, and the result does not depend on the number of threads
// beyond round-off.
#include <gtest/gtest.h>

#include <tbb/global_control.h>

#include "../test_utilities.h"

#include <algorithm>
#include <cmath>
#include <iostream>

namespace
{
  const std::string scene = "free-vibration-block.prm";

  double
  column_max(const std::vector<double> &v)
  {
    return *std::max_element(v.begin(), v.end());
  }
} // namespace



TEST(Energy, FreeVibrationConservesEnergy)
{
  Spall::RunResult  result;
  const std::string dir = SpallTest::run_scene(scene, "energy", {}, &result);
  ASSERT_EQ(result.status, "completed") << result.message;
  const auto s = SpallTest::read_csv(dir + "/statistics.csv");
  EXPECT_EQ(s.at("step").back(), 20000);

  const double max_error = column_max(s.at("energy_balance_error"));
  std::cout << "max energy balance error over 20000 steps: " << max_error
            << "\n";
  // The bound. The central difference conserves a shadow energy;
  // the error seen here is the O(dt^2) oscillation of the kinetic energy
  // measured at integer steps (0.23 % at this step), not a drift.
  EXPECT_LT(max_error, 0.005);

  // Stabilisation energy relative to the internal energy, wherever the
  // internal energy holds at least 10 % of the total (near the turning
  // points of the vibration it passes through zero).
  const double E0    = s.at("kinetic_energy").front();
  double       ratio = 0;
  for (unsigned int k = 0; k < s.at("time").size(); ++k)
    if (s.at("internal_energy")[k] > 0.1 * E0)
      ratio =
        std::max(ratio,
                 s.at("stabilization_energy")[k] / s.at("internal_energy")[k]);
  std::cout << "max stabilisation / internal energy: " << ratio << "\n";
  EXPECT_GT(ratio, 0); // the stabilisation is on and acts
  EXPECT_LT(ratio, 0.01);
}



namespace
{
  /** Run the checkerboard initial velocity; return its statistics. */
  std::map<std::string, std::vector<double>>
  hourglass(const std::string &stabilization)
  {
    Spall::RunResult  result;
    const std::string dir = SpallTest::run_scene(
      scene,
      "hourglass-" + stabilization,
      {"EFG/Stabilization=" + stabilization,
       "Initial conditions/Function constants=V=1e-3, h=0.0125",
       "Initial conditions/Velocity expression="
       "V*sin(pi*x/h)*sin(pi*y/h)*sin(pi*z/h); "
       "V*sin(pi*x/h)*sin(pi*y/h)*sin(pi*z/h); 0",
       "Output/Statistics interval=7",
       // The pattern oscillates near the highest frequency of the lattice,
       // where the kinetic energy measured at integer steps deviates by
       // (omega dt)^2 / 8, about 5 % here: the guard is not the subject.
       "Time/Energy error bound=0"},
      &result);
    EXPECT_EQ(result.status, "completed") << result.message;
    return SpallTest::read_csv(dir + "/statistics.csv");
  }
} // namespace



TEST(Energy, HourglassPatternDoesNotGrow)
{
  for (const std::string stabilization : {"pair penalty", "none"})
    {
      const auto   s      = hourglass(stabilization);
      const double t_end  = s.at("time").back();
      const double ke0    = s.at("kinetic_energy").front();
      const double ke_max = column_max(s.at("kinetic_energy"));
      const double u_max  = column_max(s.at("max_displacement"));
      const double v0     = s.at("max_velocity").front();
      const double drift  = v0 * t_end; // a zero-energy mode's drift
      std::cout << stabilization << ": max kinetic / initial " << ke_max / ke0
                << ", max nodal displacement " << u_max
                << " m, free drift would be " << drift << " m\n";
      // The pattern's energy never grows beyond round-off of the balance.
      EXPECT_LT(ke_max, 1.005 * ke0);
      // It is resisted: it oscillates with an amplitude far below the drift
      // of a zero-energy mode over the same time.
      EXPECT_LT(u_max, 0.01 * drift);
    }
}



TEST(Energy, IndependentOfThreadCount)
{
  std::vector<double> energies;
  for (const int threads : {1, 2})
    {
      tbb::global_control control(tbb::global_control::max_allowed_parallelism,
                                  threads);
      const std::string   dir =
        SpallTest::run_scene(scene,
                             "threads-" + std::to_string(threads),
                             {"Time/End time=0.003"});
      const auto s = SpallTest::read_csv(dir + "/statistics.csv");
      energies.push_back(s.at("internal_energy").back());
      energies.push_back(s.at("kinetic_energy").back());
    }
  // Only the order of the force sums over thread blocks differs.
  EXPECT_NEAR(energies[0], energies[2], 1e-10 * std::abs(energies[0]));
  EXPECT_NEAR(energies[1], energies[3], 1e-10 * std::abs(energies[1]));
}
