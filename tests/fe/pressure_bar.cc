// A suddenly applied pressure on the end of a laterally confined bar
// (issue 15): parameter_files/wave-bar-coupled.prm (2 m x 4 cm, plane
// strain, symmetry planes on the long sides, EFG zone 0.8 <= x <= 1.0 when
// coupled) with its velocity pulse replaced by a pressure step p on x = 0.
// d'Alembert: behind the front x = c t the bar carries sigma_xx = -p and
// moves at v = p / (rho c), ahead of it nothing. Checked at the two probes
// of the scene (x = 0.4 m ahead of the zone, x = 1.4 m behind it) as fe,
// efg and coupled. The same in 3D on parameter_files/wave-bar-efg.prm
// (1 m x 4 cm x 4 cm, symmetry planes on the four long sides: the loads
// and supports of the Hanchak quarter slab), with an EFG zone 0.4 <= x <=
// 0.55 when coupled, probes at x = 0.3 and 0.65, ending before the
// reflection from the free end x = 1 comes back to them.
#include <gtest/gtest.h>

#include "../test_utilities.h"

#include <cmath>
#include <iostream>

namespace
{
  const double rho = 2440, E = 35.7e9, nu = 0.2, p = 1e6;
  const double c = std::sqrt(E * (1 - nu) / ((1 + nu) * (1 - 2 * nu)) / rho);

  void
  check_bar(const std::string         &scene,
            const std::string         &discretization,
            std::vector<std::string>   overrides,
            const std::vector<double> &x)
  {
    overrides.insert(overrides.end(),
                     {"Discretization=" + discretization,
                      "Boundary conditions/Velocity boundaries=",
                      "Boundary conditions/Pressure boundaries=0",
                      "Boundary conditions/Pressure/Function expression=1e6"});
    Spall::RunResult  result;
    const std::string dir = SpallTest::run_scene(
      scene, "pressure-bar-" + scene + discretization, overrides, &result);
    ASSERT_EQ(result.status, "completed") << result.message;
    const auto  probes = SpallTest::read_csv(dir + "/probes.csv");
    const auto &t      = probes.at("time");
    for (unsigned int i = 0; i < x.size(); ++i)
      {
        const auto &s = probes.at("p" + std::to_string(i) + "_sxx");
        const auto &v = probes.at("p" + std::to_string(i) + "_vx");
        // The discrete front is dispersive: it rings for a few tenths of
        // a metre behind x = c t. Compare the mean over the times when
        // the front has passed by more than 0.3 m (about 75 microseconds),
        // and the largest stress while the front is still more than
        // 0.1 m away (only the dispersive precursor reaches there).
        double       mean_s = 0, mean_v = 0, ahead = 0;
        unsigned int n = 0;
        for (unsigned int k = 0; k < t.size(); ++k)
          if (t[k] > (x[i] + 0.3) / c)
            {
              mean_s += s[k];
              mean_v += v[k];
              ++n;
            }
          else if (t[k] < (x[i] - 0.1) / c)
            ahead = std::max(ahead, std::abs(s[k]));
        ASSERT_GT(n, 10u);
        mean_s /= n;
        mean_v /= n;
        const double e_s = mean_s / -p - 1, e_v = mean_v / (p / (rho * c)) - 1;
        std::cout << scene << " " << discretization << " x = " << x[i]
                  << ": mean sigma_xx " << e_s << ", mean v_x " << e_v
                  << " relative, ahead " << ahead / p << " p (" << n
                  << " steps)\n";
        // Measured: fe and coupled within 0.3 % and 0.8 %, so 1 %; the
        // particles' front rings longer and the window at the 3D second
        // probe (0.65 m, before the reflection from x = 1) is short: 2.1 %
        // there, so 3 %. A 10 % error of the load is caught either way.
        const double bound = discretization == "efg" ? 0.03 : 0.01;
        EXPECT_LT(std::abs(e_s), bound);
        EXPECT_LT(std::abs(e_v), bound);
        // Nothing ahead of the front (measured at most 5e-3 p, efg 2D).
        EXPECT_LT(ahead, 0.01 * p);
      }
  }
} // namespace



TEST(PressureBar, FiniteElements)
{
  check_bar("wave-bar-coupled.prm", "fe", {}, {0.4, 1.4});
}

TEST(PressureBar, Particles)
{
  check_bar("wave-bar-coupled.prm", "efg", {}, {0.4, 1.4});
}

TEST(PressureBar, Coupled)
{
  check_bar("wave-bar-coupled.prm", "coupled", {}, {0.4, 1.4});
}

namespace
{
  const std::vector<std::string> bar_3d = {
    "Time/End time=3.3e-4",
    "Output/Probe points=0.3, 0.02, 0.02; 0.65, 0.02, 0.02",
    "Coupling/Zone lower corner=0.4, -1, -1",
    "Coupling/Zone upper corner=0.55, 1, 1"};
}

TEST(PressureBar, FiniteElements3D)
{
  check_bar("wave-bar-efg.prm", "fe", bar_3d, {0.3, 0.65});
}

TEST(PressureBar, Particles3D)
{
  check_bar("wave-bar-efg.prm", "efg", bar_3d, {0.3, 0.65});
}

TEST(PressureBar, Coupled3D)
{
  check_bar("wave-bar-efg.prm", "coupled", bar_3d, {0.3, 0.65});
}
