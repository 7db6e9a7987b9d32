// Wave in a bar (issue 2): a smooth compressive pulse in a laterally
// confined concrete bar, pure EFG, 3D and 2D plane strain, against
// d'Alembert's solution sigma_xx(x, t) = -rho c v(t - x/c). Asserts arrival
// time within 1 % and peak stress within 3 % at the finest resolution, and
// that the error falls under refinement at an observed order of at least 1.
#include <gtest/gtest.h>

#include "../test_utilities.h"

#include <cmath>
#include <iostream>

namespace
{
  // Material and pulse of parameter_files/wave-bar-efg*.prm.
  const double rho = 2440, E = 35.7e9, nu = 0.2, V = 1, T = 5e-5, x_probe = 0.5;
  const double c = std::sqrt(E * (1 - nu) / ((1 + nu) * (1 - 2 * nu)) / rho);

  struct WaveErrors
  {
    double arrival; // relative error of the half-peak time
    double peak;    // relative error of the peak compressive stress
  };

  WaveErrors
  measure(const std::string &scene, const double spacing)
  {
    Spall::RunResult  result;
    const std::string dir =
      SpallTest::run_scene(scene,
                           "wave-" + scene + "-" + std::to_string(spacing),
                           {"Geometry/Particle spacing=" +
                            std::to_string(spacing)},
                           &result);
    EXPECT_EQ(result.status, "completed") << result.message;
    const auto  probes = SpallTest::read_csv(dir + "/probes.csv");
    const auto &t      = probes.at("time");
    const auto &sxx    = probes.at("p0_sxx");
    double      peak   = 0;
    for (const double s : sxx)
      peak = std::max(peak, -s);
    // Time at which the compression first reaches half its peak, linearly
    // interpolated between steps; exact: x/c + T/4 (sin^2 = 1/2).
    double arrival = 0;
    for (unsigned int k = 1; k < t.size(); ++k)
      if (-sxx[k] >= 0.5 * peak)
        {
          arrival = t[k - 1] + (0.5 * peak + sxx[k - 1]) /
                                 (sxx[k - 1] - sxx[k]) * (t[k] - t[k - 1]);
          break;
        }
    const double exact_arrival = x_probe / c + T / 4;
    const double exact_peak    = rho * c * V;
    return {arrival / exact_arrival - 1, peak / exact_peak - 1};
  }



  void
  convergence_study(const std::string         &scene,
                    const std::vector<double> &spacings)
  {
    std::vector<WaveErrors> e;
    for (const double h : spacings)
      {
        e.push_back(measure(scene, h));
        std::cout << scene << "  h = " << h << " m  (" << T * c / h
                  << " spacings per pulse length)  arrival error "
                  << e.back().arrival << "  peak error " << e.back().peak
                  << "\n";
      }
    // The error falls under refinement: the combined error converges at
    // an observed order of at least 1 between successive spacings (each
    // halving at least halves it). Measured 1.84 and 2.85 in 3D, 1.83,
    // 2.75 and 1.53 in 2D (doc/theory.md §12); 1 leaves the margin.
    for (unsigned int i = 1; i < e.size(); ++i)
      {
        const double a = std::abs(e[i - 1].arrival) + std::abs(e[i - 1].peak);
        const double b = std::abs(e[i].arrival) + std::abs(e[i].peak);
        const double order =
          std::log(a / b) / std::log(spacings[i - 1] / spacings[i]);
        std::cout << "  observed order " << spacings[i - 1] << " -> "
                  << spacings[i] << ": " << order << "\n";
        EXPECT_GE(order, 1.) << "from h = " << spacings[i - 1];
      }
    // The tolerances, at the finest resolution (40 spacings per
    // pulse length).
    EXPECT_LT(std::abs(e.back().arrival), 0.01);
    EXPECT_LT(std::abs(e.back().peak), 0.03);
  }
} // namespace



TEST(WaveBar, ThreeDimensional)
{
  convergence_study("wave-bar-efg.prm", {0.02, 0.01, 0.005});
}



TEST(WaveBar, PlaneStrain)
{
  convergence_study("wave-bar-efg-2d.prm", {0.02, 0.01, 0.005, 0.0025});
}
