// Oblique and shear waves through the FE/EFG interface (issue 13): the
// plane P or S pulse of parameter_files/oblique-wave-coupled.prm strikes
// the plane interfaces of the strip zone 0.7 <= x <= 0.9 at an angle, or a
// disc zone that the square mesh cuts as a staircase. Measured as
// benchmarks/oblique_reflection.py does (doc/coupling.md, "Oblique, shear
// and curved interfaces"), coupled against pure FE of the same scene:
//
// - reflected energy: int |v_coupled - v_fe|^2 dt at three probes before
//   the zone, from the end of the incident pulse to the first arrival of
//   anything but the interfaces' reflections, over the incident
//   int |v|^2 dt = 3 T V^2 / 8, the mean of the three probes;
// - transmitted amplitude: peak |v| at three probes in the FE beyond the
//   strip, coupled over fe.
//
// Asserts the bounds at 20 cells per pulse length: reflected
// energy under 1 % and transmitted amplitude within 2 % for a P wave at 30
// and 60 degrees and an S wave at 30 degrees (plane interfaces), and the
// disc's back-scatter of an S pulse under 0.1 % (weights by layers of
// cells; with weights by depth it is 0.51 %, doc/coupling.md).
#include <gtest/gtest.h>

#include "../test_utilities.h"

#include <cmath>
#include <iostream>
#include <sstream>

namespace
{
  const double rho = 2440, E = 35.7e9, nu = 0.2, V = 1, h = 0.01;
  const double cp = std::sqrt(E * (1 - nu) / ((1 + nu) * (1 - 2 * nu)) / rho);
  const double cs = std::sqrt(E / (2 * (1 + nu)) / rho);
  // The free far face of the scene.
  const double Lx = 1.8;

  struct Geometry
  {
    /** First interface met (x), and the one whose reflection must fit. */
    double x0, x1;
    /** Height of the body. Units: m. */
    double Ly;
    /** For the coupled run; the Geometry/ ones for the FE run too. */
    std::vector<std::string>               overrides;
    std::vector<std::pair<double, double>> reflect, transmit;
  };

  // The scene's strip zone in the 4 m high body (60 degrees), and in one
  // 2.2 m high (0 and 30 degrees, half the cost), as
  // benchmarks/oblique_reflection.py --geometry strip | strip-short.
  const Geometry strip{0.7,
                       0.9,
                       4.0,
                       {},
                       {{0.45, 2.4}, {0.45, 2.6}, {0.45, 2.8}},
                       {{1.0, 2.4}, {1.0, 2.6}, {1.0, 2.8}}};
  const Geometry strip_short{0.7,
                             0.9,
                             2.2,
                             {"Geometry/Box/Upper corner=1.8, 2.2"},
                             {{0.45, 1.2}, {0.45, 1.4}, {0.45, 1.6}},
                             {{1.0, 1.2}, {1.0, 1.4}, {1.0, 1.6}}};
  const Geometry disc{0.8,
                      0.8,
                      4.0,
                      {"Coupling/Zone shape=sphere",
                       "Coupling/Zone base center=1.0, 2.0",
                       "Coupling/Zone radius=0.2"},
                      {{0.45, 1.8}, {0.45, 2.0}, {0.45, 2.2}},
                      {{1.5, 1.9}, {1.5, 2.0}, {1.5, 2.1}}};

  struct Case
  {
    Case(const char wave, const double angle, const double sizes)
      : wave(wave)
      , k(std::cos(angle * M_PI / 180))
      , s(std::sin(angle * M_PI / 180))
      , c(wave == 'P' ? cp : cs)
      , T(sizes * h / c)
    {}

    double
    phase(const double x, const double y) const
    {
      return (x * k + y * s) / c;
    }

    /** From the end of the incident pulse to the first arrival of the
     * first interface's reflection back from the driven face x = 0, or of
     * the incident's reflection from the free far face. */
    std::pair<double, double>
    window(const Geometry &g, const double x, const double y) const
    {
      double t1 = ((2 * g.x0 + x) * k + y * s) / c;
      for (unsigned int i = 0; i <= 4000; ++i)
        {
          const double yy = g.Ly * i / 4000;
          t1 = std::min(t1, phase(Lx, yy) + std::hypot(Lx - x, yy - y) / c);
        }
      // Both interfaces' reflections lie inside.
      EXPECT_GT(t1, ((2 * g.x1 - x) * k + y * s) / c + T);
      return {phase(x, y) + 1.05 * T, t1};
    }

    char   wave;
    double k, s, c, T;
  };

  using Probes = std::map<std::string, std::vector<double>>;

  Probes
  run(const Case                     &cs_,
      const Geometry                 &g,
      const std::string              &discretization,
      const std::vector<std::string> &extra = {})
  {
    double end = 0;
    for (const auto &[x, y] : g.reflect)
      end = std::max(end, cs_.window(g, x, y).second);
    const double a = cs_.wave == 'P' ? cs_.k : -cs_.s,
                 b = cs_.wave == 'P' ? cs_.s : cs_.k;
    std::ostringstream constants, probes, name;
    constants.precision(10);
    constants << "Boundary conditions/Prescribed velocity/Function constants="
              << "V=" << V << ", T=" << cs_.T << ", c=" << cs_.c
              << ", k=" << cs_.k << ", s=" << cs_.s << ", a=" << a
              << ", b=" << b;
    probes << "Output/Probe points=";
    for (const auto &p : g.reflect)
      probes << p.first << ", " << p.second << "; ";
    for (const auto &p : g.transmit)
      probes << p.first << ", " << p.second
             << (&p == &g.transmit.back() ? "" : "; ");
    name << "oblique-" << discretization << "-" << cs_.wave << cs_.k << "-"
         << g.x0 << "-" << g.Ly << "-" << extra.size();
    std::ostringstream end_time;
    end_time.precision(6);
    end_time << "Time/End time=" << end + 2e-6;
    std::vector<std::string> overrides = {"Discretization=" + discretization,
                                          constants.str(),
                                          probes.str(),
                                          end_time.str()};
    for (const auto &o : g.overrides)
      if (discretization == "coupled" || o.rfind("Geometry/", 0) == 0)
        overrides.push_back(o);
    if (discretization == "coupled")
      overrides.insert(overrides.end(), extra.begin(), extra.end());
    Spall::RunResult  result;
    const std::string dir = SpallTest::run_scene("oblique-wave-coupled.prm",
                                                 name.str(),
                                                 overrides,
                                                 &result);
    EXPECT_EQ(result.status, "completed") << result.message;
    return SpallTest::read_csv(dir + "/probes.csv");
  }

  using SpallTest::interpolate;

  double
  reflection(const Case &c, const Geometry &g, const Probes &a, const Probes &b)
  {
    double total = 0;
    for (unsigned int p = 0; p < g.reflect.size(); ++p)
      {
        const auto [t0, t1] =
          c.window(g, g.reflect[p].first, g.reflect[p].second);
        const unsigned int n   = 4000;
        double             sum = 0;
        for (unsigned int i = 0; i <= n; ++i)
          {
            const double t = t0 + (t1 - t0) * i / n;
            for (const std::string comp : {"_vx", "_vy"})
              {
                const std::string key = "p" + std::to_string(p) + comp;
                const double      d = interpolate(a.at("time"), a.at(key), t) -
                                 interpolate(b.at("time"), b.at(key), t);
                sum += d * d * (t1 - t0) / n;
              }
          }
        total += sum / (3 * c.T * V * V / 8);
      }
    return total / g.reflect.size();
  }

  /** Largest |peak_a / peak_b - 1| over the transmission probes, signed. */
  double
  transmission(const Case     &c,
               const Geometry &g,
               const Probes   &a,
               const Probes   &b)
  {
    double worst = 0;
    for (unsigned int i = 0; i < g.transmit.size(); ++i)
      {
        const unsigned int p = g.reflect.size() + i;
        const double t0 = c.phase(g.transmit[i].first, g.transmit[i].second),
                     t1 = t0 + 1.1 * c.T;
        auto peak       = [&](const Probes &r) {
          double      m = 0;
          const auto &t = r.at("time");
          for (unsigned int k = 0; k < t.size(); ++k)
            if (t[k] >= t0 && t[k] <= t1)
              m =
                std::max(m,
                         std::hypot(r.at("p" + std::to_string(p) + "_vx")[k],
                                    r.at("p" + std::to_string(p) + "_vy")[k]));
          return m;
        };
        const double e = peak(a) / peak(b) - 1;
        if (std::abs(e) > std::abs(worst))
          worst = e;
      }
    return worst;
  }
} // namespace



TEST(ObliqueInterface, PlaneInterfaces)
{
  // 20 cells per pulse length. The bounds are the issue's: the measured
  // values (Release, doc/coupling.md) are far below them.
  for (const auto &[wave, angle] :
       std::vector<std::pair<char, double>>{{'P', 30}, {'S', 30}, {'P', 60}})
    {
      const Case      c(wave, angle, 20);
      const Geometry &g       = angle < 45 ? strip_short : strip;
      const Probes    coupled = run(c, g, "coupled"), fe = run(c, g, "fe");
      const double    R = reflection(c, g, coupled, fe);
      const double    A = transmission(c, g, coupled, fe);
      std::cout << wave << " wave at " << angle << " degrees: reflected energy "
                << 100 * R << " %, transmitted amplitude " << 100 * A
                << " % against fe\n";
      EXPECT_LT(R, 0.01) << wave << " " << angle;
      EXPECT_LT(std::abs(A), 0.02) << wave << " " << angle;
    }
}



TEST(ObliqueInterface, StaircaseDisc)
{
  // The back-scatter of an S pulse from a disc zone of radius 20 cells:
  // measured 0.0028 % with the default weights by layers, 0.51 % with
  // weights by depth (doc/coupling.md). 0.1 % sits between the two with a
  // margin of 35 against the first and 5 against the second, so the test
  // fails if the ties over-constrain a staircase band again.
  const Case   c('S', 0, 20);
  const Probes coupled = run(c, disc, "coupled"), fe = run(c, disc, "fe");
  const double R = reflection(c, disc, coupled, fe);
  std::cout << "S wave on a disc zone: back-scattered energy " << 100 * R
            << " %\n";
  EXPECT_LT(R, 0.001);
}
