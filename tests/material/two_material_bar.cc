// Materials per region (issue 10): parameter_files/two-material-bar.prm, a
// smooth pulse from normal concrete (the body) into heavyweight concrete
// (Material/Regions = zone, x >= 1 m) in a bar in uniaxial strain. One-
// dimensional acoustics gives the reflected and transmitted pulses from the
// two impedances Z = rho c alone: the reflected velocity is
// (Z1 - Z2)/(Z1 + Z2) = -0.264 times the incident one, the transmitted
// velocity 2 Z1/(Z1 + Z2) = 0.736 times and its stress 2 Z2/(Z1 + Z2) Z1
// times, arriving at probe 1 (x = 1.5 m) at 1/c1 + 0.5/c2.
//
// The pulses are measured by their impulses (the integrals of velocity and
// stress over each pulse's window), which the mesh's dispersion leaves
// alone where it lowers and spreads the peaks (EFG loses about 10 % of the
// peak over the metre from probe 0 to probe 1 at these 20 cells per pulse
// length), and relative to the incident impulse at probe 0 the run itself
// measured. Asserts, in efg, fe and coupled: reflection, transmitted
// velocity and stress within 0.5 % of acoustics (measured: within 0.06 %),
// the transmitted half-peak arrival within 1 %, coupled within 0.5 % of
// both pure runs; with the zone's material given the body's parameters, no
// reflection (below 1 % of the incident impulse) and full transmission
// (within 0.5 %), so the reflection is the second material's.
#include <gtest/gtest.h>

#include "../test_utilities.h"

#include <cmath>
#include <iostream>

namespace
{
  const double V = 1, T = 5.25e-5;

  double
  p_wave_speed(const double rho, const double E, const double nu)
  {
    return std::sqrt(E * (1 - nu) / ((1 + nu) * (1 - 2 * nu)) / rho);
  }

  const double rho1 = 2300, rho2 = 3400;
  const double c1 = p_wave_speed(rho1, 30e9, 0.2);
  const double c2 = p_wave_speed(rho2, 60e9, 0.2);
  const double Z1 = rho1 * c1, Z2 = rho2 * c2;
  const double xA = 0.5, xB = 1.5, interface = 1.0;

  struct Pulses
  {
    double incident;    // impulse of the velocity at A, first pass (m)
    double reflected;   // impulse of the velocity at A, reflection's window
    double transmitted; // impulse of the velocity at B
    double stress;      // impulse of the compressive stress at B (Pa s)
    double arrival;     // half-peak arrival of the velocity at B (s)
  };

  Pulses
  run(const std::string &discretization, const bool two_materials)
  {
    Spall::RunResult  result;
    const std::string name =
      "two-material-bar-" + discretization + (two_materials ? "" : "-one");
    std::vector<std::string> overrides{"Discretization=" + discretization};
    if (!two_materials)
      {
        overrides.push_back("Material/Region zone/Linear elastic/Density=2300");
        overrides.push_back(
          "Material/Region zone/Linear elastic/Young's modulus=30e9");
      }
    const std::string dir =
      SpallTest::run_scene("two-material-bar.prm", name, overrides, &result);
    EXPECT_EQ(result.status, "completed") << result.message;
    const auto  p  = SpallTest::read_csv(dir + "/probes.csv");
    const auto &t  = p.at("time");
    const auto &vA = p.at("p0_vx");
    const auto &vB = p.at("p1_vx");
    const auto &sB = p.at("p1_sxx");
    Pulses      r{0, 0, 0, 0, 0};
    // The windows at A: the incident pulse, then its reflection (back
    // from the interface, between the two).
    const double reflection_start =
      0.5 * ((xA / c1 + T) + (2 * interface - xA) / c1);
    double peak = 0;
    for (unsigned int k = 1; k < t.size(); ++k)
      {
        // Trapezoidal rule on each step.
        const double dt = t[k] - t[k - 1];
        const double a  = 0.5 * (vA[k] + vA[k - 1]) * dt;
        (t[k] <= reflection_start ? r.incident : r.reflected) += a;
        r.transmitted += 0.5 * (vB[k] + vB[k - 1]) * dt;
        r.stress -= 0.5 * (sB[k] + sB[k - 1]) * dt;
        peak = std::max(peak, vB[k]);
      }
    for (unsigned int k = 1; k < t.size(); ++k)
      if (vB[k] >= 0.5 * peak)
        {
          r.arrival = t[k - 1] + (0.5 * peak - vB[k - 1]) /
                                   (vB[k] - vB[k - 1]) * (t[k] - t[k - 1]);
          break;
        }
    std::cout << discretization << (two_materials ? "" : " (one material)")
              << ": incident impulse " << r.incident << " m, reflected "
              << r.reflected / r.incident << ", transmitted "
              << r.transmitted / r.incident << ", stress "
              << r.stress / (Z1 * r.incident) << ", arrival " << r.arrival
              << " s" << std::endl;
    return r;
  }
} // namespace



TEST(TwoMaterialBar, ReflectionAndTransmissionAsAcoustics)
{
  const double reflected   = (Z1 - Z2) / (Z1 + Z2);
  const double transmitted = 2 * Z1 / (Z1 + Z2);
  const double stress      = 2 * Z2 / (Z1 + Z2);
  // Half-peak arrival of a sin^2 pulse: T/4 after its start.
  const double arrival = interface / c1 + (xB - interface) / c2 + T / 4;
  std::cout << "acoustics: reflected " << reflected << ", transmitted "
            << transmitted << ", stress " << stress << ", arrival " << arrival
            << " s" << std::endl;
  std::map<std::string, Pulses> pulses;
  for (const std::string d : {"efg", "fe", "coupled"})
    {
      const Pulses r = run(d, true);
      pulses[d]      = r;
      EXPECT_NEAR(r.reflected / r.incident, reflected, 0.005 * -reflected) << d;
      EXPECT_NEAR(r.transmitted / r.incident, transmitted, 0.005 * transmitted)
        << d;
      EXPECT_NEAR(r.stress / (Z1 * r.incident), stress, 0.005 * stress) << d;
      EXPECT_NEAR(r.arrival, arrival, 0.01 * arrival) << d;
    }
  for (const std::string d : {"efg", "fe"})
    {
      const Pulses &a = pulses["coupled"], &b = pulses[d];
      EXPECT_NEAR(a.reflected, b.reflected, 0.005 * std::abs(b.reflected)) << d;
      EXPECT_NEAR(a.transmitted, b.transmitted, 0.005 * b.transmitted) << d;
      EXPECT_NEAR(a.stress, b.stress, 0.005 * b.stress) << d;
    }
}



TEST(TwoMaterialBar, OneMaterialReflectsNothing)
{
  for (const std::string d : {"efg", "fe", "coupled"})
    {
      const Pulses r = run(d, false);
      EXPECT_LT(std::abs(r.reflected), 0.01 * r.incident) << d;
      EXPECT_NEAR(r.transmitted, r.incident, 0.005 * r.incident) << d;
    }
}
