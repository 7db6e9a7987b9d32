// Wave through the interface (issue 3): the smooth pulse of
// parameter_files/wave-bar-coupled.prm crosses FE -> EFG -> FE. The energy
// the two interfaces reflect is measured at probe 0 (x = 0.4 m) as
// int (v_coupled - v_fe)^2 dt over the window after the incident pulse has
// passed and before anything comes back from the struck end, relative to
// the pulse's int v^2 dt = 3 T V^2 / 8 (for a travelling wave the energy is
// rho c A int v^2 dt, so the ratio is an energy ratio). Subtracting the
// pure-FE run removes the dispersive tail the mesh leaves behind the pulse.
// Asserts: below 0.5 % at 20 element sizes per pulse length, below 5 % at
// 10; transmitted arrival (half-peak time at x = 1.4 m) within 1 % of
// d'Alembert; at 40 element sizes, coupled, efg and fe agree on arrival and
// peak within 2 % and each is within a stated bound of d'Alembert.
#include <gtest/gtest.h>

#include "../test_utilities.h"

#include <cmath>
#include <iostream>

namespace
{
  const double rho = 2440, E = 35.7e9, nu = 0.2, V = 1;
  const double c  = std::sqrt(E * (1 - nu) / ((1 + nu) * (1 - 2 * nu)) / rho);
  const double xA = 0.4, xB = 1.4, zone_start = 0.8;

  struct Signals
  {
    std::vector<double> t, vA, sB;
  };

  Signals
  run(const std::string &discretization, const double h, const double T)
  {
    Spall::RunResult   result;
    std::ostringstream name;
    name << "wave-coupled-" << discretization << "-" << h << "-" << T;
    std::ostringstream constants;
    constants << "Boundary conditions/Prescribed velocity/Function constants="
              << "V=1, T=" << T;
    const std::string dir =
      SpallTest::run_scene("wave-bar-coupled.prm",
                           name.str(),
                           {"Discretization=" + discretization,
                            "Geometry/Particle spacing=" + std::to_string(h),
                            constants.str()},
                           &result);
    EXPECT_EQ(result.status, "completed") << result.message;
    const auto p = SpallTest::read_csv(dir + "/probes.csv");
    return {p.at("time"), p.at("p0_vx"), p.at("p1_sxx")};
  }

  using SpallTest::interpolate;

  /** Reflected energy fraction at probe 0, net of the FE-only tail. */
  double
  reflection(const Signals &coupled, const Signals &fe, const double T)
  {
    // From the end of the incident pulse to the return of the reflection
    // off the struck end (which would count the first reflection twice).
    const double       t0 = xA / c + 1.05 * T, t1 = (2 * zone_start + xA) / c;
    const unsigned int n   = 4000;
    double             sum = 0;
    for (unsigned int i = 0; i <= n; ++i)
      {
        const double t = t0 + (t1 - t0) * i / n;
        const double d =
          interpolate(coupled.t, coupled.vA, t) - interpolate(fe.t, fe.vA, t);
        sum += d * d * (t1 - t0) / n;
      }
    return sum / (3 * T * V * V / 8);
  }

  /** Half-peak arrival time and peak compression at probe 1. */
  std::pair<double, double>
  arrival_and_peak(const Signals &s)
  {
    double peak = 0;
    for (const double x : s.sB)
      peak = std::max(peak, -x);
    for (unsigned int k = 1; k < s.t.size(); ++k)
      if (-s.sB[k] >= 0.5 * peak)
        return {s.t[k - 1] + (0.5 * peak + s.sB[k - 1]) /
                               (s.sB[k - 1] - s.sB[k]) * (s.t[k] - s.t[k - 1]),
                peak};
    return {0, peak};
  }
} // namespace



TEST(WaveThroughInterface, Reflection)
{
  const double h = 0.01;
  // 20 and 10 element sizes per pulse length c T.
  for (const double sizes : {20.0, 10.0})
    {
      const double  T       = sizes * h / c;
      const Signals coupled = run("coupled", h, T);
      const Signals fe      = run("fe", h, T);
      const double  R       = reflection(coupled, fe, T);
      const auto    ap      = arrival_and_peak(coupled);
      const double  exact   = xB / c + T / 4;
      std::cout << sizes << " element sizes per pulse length: reflected "
                << "energy " << 100 * R << " %, transmitted arrival error "
                << 100 * (ap.first / exact - 1) << " %\n";
      EXPECT_LT(R, sizes >= 20 ? 0.005 : 0.05);
      EXPECT_LT(std::abs(ap.first / exact - 1), 0.01);
    }
}



TEST(WaveThroughInterface, ThreeDiscretizationsAgree)
{
  // 40 element sizes per pulse length, where each discretisation is
  // within about 1 % of d'Alembert on its own.
  const double h = 0.005, T = 4.96e-5;
  const double exact_arrival = xB / c + T / 4, exact_peak = rho * c * V;
  std::map<std::string, std::pair<double, double>> r;
  for (const std::string d : {"coupled", "efg", "fe"})
    {
      r[d] = arrival_and_peak(run(d, h, T));
      std::cout << d << ": arrival error "
                << 100 * (r[d].first / exact_arrival - 1) << " %, peak error "
                << 100 * (r[d].second / exact_peak - 1) << " %\n";
    }
  for (const std::string d : {"efg", "fe"})
    {
      EXPECT_LT(std::abs(r[d].first / r["coupled"].first - 1), 0.02) << d;
      EXPECT_LT(std::abs(r[d].second / r["coupled"].second - 1), 0.02) << d;
    }
  // Each against d'Alembert. Measured (Release): arrival -0.11 % coupled,
  // +0.45 % efg, -0.15 % fe; peak +0.14 % coupled, +1.72 % efg, -0.08 % fe.
  // The runs are deterministic, so the margins only absorb compiler and
  // library changes: arrival 0.5 % for coupled and fe, 1 % for efg (about
  // twice the largest measured); peak 0.5 % for coupled and fe, 2.5 % for
  // efg (0.8 % above its 1.72 %).
  const std::map<std::string, std::pair<double, double>> bound = {
    {"coupled", {0.005, 0.005}},
    {"efg", {0.01, 0.025}},
    {"fe", {0.005, 0.005}}};
  for (const auto &[d, b] : bound)
    {
      EXPECT_LT(std::abs(r[d].first / exact_arrival - 1), b.first) << d;
      EXPECT_LT(std::abs(r[d].second / exact_peak - 1), b.second) << d;
    }
}
