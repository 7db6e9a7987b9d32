// Subcycling (issue 10, item 5): the FE cells of a graded far field advance
// in groups by their own stable step (Time/Subcycling). The free vibration
// of free-vibration-coupled-graded.prm (coupled, 5 mm cells at the zone,
// up to 4 cm at the ends, nodes on levels 0 to 2) for 20,000 steps keeps
// its energy within 0.5 % and each probe's displacement history within 1 %
// of the run where every node takes every step; so does the pure-FE run with
// reduced integration and viscous hourglass control (whose hourglass rates
// are over each cell's own step); both errors are of second order in the
// step; a subcycled run does not depend on the thread count.
#include <gtest/gtest.h>

#include <tbb/global_control.h>

#include "../test_utilities.h"

#include <cmath>
#include <fstream>
#include <iostream>
#include <iterator>
#include <regex>

namespace
{
  const std::string scene = "free-vibration-coupled-graded.prm";

  struct Outputs
  {
    std::map<std::string, std::vector<double>> statistics, probes;
    std::string                                summary;
  };

  Outputs
  run(const std::string &name, std::vector<std::string> overrides)
  {
    Spall::RunResult result;
    overrides.push_back("Output/Output interval=1");
    const std::string dir =
      SpallTest::run_scene(scene, "subcycling-" + name, overrides, &result);
    EXPECT_EQ(result.status, "step limit") << result.message;
    Outputs r;
    r.statistics = SpallTest::read_csv(dir + "/statistics.csv");
    r.probes     = SpallTest::read_csv(dir + "/probes.csv");
    std::ifstream in(dir + "/summary.json");
    r.summary.assign(std::istreambuf_iterator<char>(in),
                     std::istreambuf_iterator<char>());
    return r;
  }

  double
  max_abs(const std::vector<double> &v)
  {
    double m = 0;
    for (const double x : v)
      m = std::max(m, std::abs(x));
    return m;
  }

  /** Over the displacement columns of probes.csv: the largest max |a - b|
   * over max |b|. */
  double
  displacement_difference(const Outputs &a, const Outputs &b)
  {
    double largest = 0;
    for (const auto &[name, column] : b.probes)
      if (std::regex_match(name, std::regex("p[0-9]+_u[xyz]")))
        {
          const auto &other = a.probes.at(name);
          EXPECT_EQ(other.size(), column.size()) << name;
          double diff = 0;
          for (unsigned int k = 0; k < column.size() && k < other.size(); ++k)
            diff = std::max(diff, std::abs(other[k] - column[k]));
          const double d = diff / max_abs(column);
          std::cout << "  " << name << ": " << d << "\n";
          largest = std::max(largest, d);
        }
    return largest;
  }

  /** The largest drift of the momentum from its initial value, over the
   * initial |p|. */
  double
  momentum_drift(const Outputs &r)
  {
    const auto  &px    = r.statistics.at("momentum_x");
    const auto  &py    = r.statistics.at("momentum_y");
    const double p0    = std::hypot(px.front(), py.front());
    double       drift = 0;
    for (unsigned int k = 0; k < px.size(); ++k)
      drift = std::max(drift,
                       std::hypot(px[k] - px.front(), py[k] - py.front()) / p0);
    return drift;
  }
} // namespace



TEST(Subcycling, GradedCoupledBeamAgreesWithEveryStep)
{
  const Outputs sub = run("coupled", {});
  const Outputs ref = run("coupled-ref", {"Time/Subcycling=false"});
  // The graded far field has nodes that do not advance at every step.
  EXPECT_TRUE(std::regex_search(sub.summary, std::regex("\"top_level\": [12]")))
    << sub.summary;
  EXPECT_EQ(sub.statistics.at("step").back(), 20000);
  EXPECT_EQ(ref.statistics.at("step").back(), 20000);
  const double error     = max_abs(sub.statistics.at("energy_balance_error"));
  const double error_ref = max_abs(ref.statistics.at("energy_balance_error"));
  std::cout << "max energy balance error: " << error << " (every step "
            << error_ref << ")\n";
  EXPECT_LT(error, 0.005);
  std::cout << "probe displacement differences:\n";
  EXPECT_LT(displacement_difference(sub, ref), 0.01);
  // A coarse node's held force meets its neighbours' newer ones: momentum
  // is conserved to O(dt^2) (an oscillation of 6e-3 of the initial
  // momentum here, no drift), not to round-off as without subcycling.
  std::cout << "momentum drift: " << momentum_drift(sub) << " (every step "
            << momentum_drift(ref) << ")\n";
  EXPECT_LT(momentum_drift(ref), 1e-10);
  EXPECT_LT(momentum_drift(sub), 1e-2);
}



TEST(Subcycling, SecondOrder)
{
  // The same time at half the step: the energy error and the difference to
  // the run without subcycling fall by 4 (measured 4.2 and 4.4).
  auto at = [](const double safety, const unsigned int steps) {
    const std::vector<std::string> o     = {"Time/Safety factor=" +
                                              std::to_string(safety),
                                            "Time/Maximum number of steps=" +
                                              std::to_string(steps)};
    std::vector<std::string>       every = o;
    every.push_back("Time/Subcycling=false");
    const std::string name = std::to_string(steps);
    return std::make_pair(run("order-" + name, o),
                          run("order-ref-" + name, every));
  };
  const auto   coarse = at(0.9, 4000);
  const auto   fine   = at(0.45, 8000);
  const double e_coarse =
    max_abs(coarse.first.statistics.at("energy_balance_error"));
  const double e_fine =
    max_abs(fine.first.statistics.at("energy_balance_error"));
  std::cout << "energy error " << e_coarse << " -> " << e_fine << "\n";
  std::cout << "differences at dt:\n";
  const double d_coarse = displacement_difference(coarse.first, coarse.second);
  std::cout << "differences at dt / 2:\n";
  const double d_fine = displacement_difference(fine.first, fine.second);
  EXPECT_GT(e_coarse / e_fine, 3.0);
  EXPECT_GT(d_coarse / d_fine, 3.0);
}



TEST(Subcycling, GradedReducedFEAgreesWithEveryStep)
{
  const std::vector<std::string> fe    = {"Discretization=fe",
                                          "FE/Integration=reduced",
                                          "FE/Hourglass control=viscous",
                                          "Time/Maximum number of steps=8000"};
  const Outputs                  sub   = run("fe-reduced", fe);
  std::vector<std::string>       every = fe;
  every.push_back("Time/Subcycling=false");
  const Outputs ref   = run("fe-reduced-ref", every);
  const double  error = max_abs(sub.statistics.at("energy_balance_error"));
  std::cout << "max energy balance error: " << error << " (every step "
            << max_abs(ref.statistics.at("energy_balance_error")) << ")\n";
  EXPECT_LT(error, 0.005);
  std::cout << "probe displacement differences:\n";
  EXPECT_LT(displacement_difference(sub, ref), 0.01);
  // The viscous hourglass forces act over each cell's own step: the
  // dissipated energy agrees with the run without subcycling.
  const double hg     = sub.statistics.at("hourglass_energy").back();
  const double hg_ref = ref.statistics.at("hourglass_energy").back();
  std::cout << "hourglass energy " << hg << " J (every step " << hg_ref
            << " J)\n";
  EXPECT_GT(hg_ref, 0);
  EXPECT_LT(std::abs(hg - hg_ref), 0.05 * hg_ref);
}



TEST(Subcycling, IndependentOfThreads)
{
  const std::vector<std::string> steps = {"Time/Maximum number of steps=1000"};
  Outputs                        one, two;
  {
    tbb::global_control threads(tbb::global_control::max_allowed_parallelism,
                                1);
    one = run("threads-1", steps);
  }
  {
    tbb::global_control threads(tbb::global_control::max_allowed_parallelism,
                                2);
    two = run("threads-2", steps);
  }
  EXPECT_EQ(one.statistics, two.statistics);
  EXPECT_EQ(one.probes, two.probes);
}



TEST(Subcycling, CheckedLevelsStayStable)
{
  // The 3D quarter slab as pure FE at 5 mm, a 10 MPa pulse on its face: the
  // cells' estimate alone put nodes on level 1 whose stable step is 1.67
  // (not 2) global steps, and the run grew unstable within 110 steps (energy
  // error 6.9 %). The power-iteration check takes the cells under that mode
  // down a level.
  Spall::RunResult  result;
  const std::string dir =
    SpallTest::run_scene("hanchak-slab-quarter-coupled.prm",
                         "subcycling-slab",
                         {"Discretization=fe",
                          "Geometry/Mesh/Mesh size=0.005",
                          "Time/Subcycling=true"},
                         &result);
  ASSERT_EQ(result.status, "completed") << result.message;
  const auto s = SpallTest::read_csv(dir + "/statistics.csv");
  // After the first 10 steps, as the energy guard: before, the load has
  // only begun and the energies are the staggered start's. Measured 0.62 %
  // (at a level between a cycle's ends); with the levels unchecked the run
  // fails at step 110.
  double error = 0;
  for (unsigned int k = 0; k < s.at("step").size(); ++k)
    if (s.at("step")[k] > 10)
      error = std::max(error, std::abs(s.at("energy_balance_error")[k]));
  std::cout << "max energy balance error after step 10: " << error
            << ", max speed " << max_abs(s.at("max_velocity")) << " m/s\n";
  EXPECT_LT(error, 0.01);
  std::ifstream     in(dir + "/summary.json");
  const std::string summary((std::istreambuf_iterator<char>(in)),
                            std::istreambuf_iterator<char>());
  EXPECT_TRUE(std::regex_search(summary, std::regex("\"top_level\": [12]")))
    << summary;
  // The levels are right, not the global step shrunk to save them: the
  // step is the safety factor (0.9) times the stable one.
  std::smatch step, stable;
  ASSERT_TRUE(std::regex_search(summary,
                                step,
                                std::regex("\"time_step\": ([0-9.e+-]+)")));
  ASSERT_TRUE(std::regex_search(
    summary, stable, std::regex("\"stable_time_step\": ([0-9.e+-]+)")));
  EXPECT_NEAR(std::stod(step[1]) / std::stod(stable[1]), 0.9, 1e-12);
}



TEST(Subcycling, CoarseCellsTakeTheirOwnStep)
{
  // The same slab with reduced integration and viscous hourglass control:
  // 1,763 of its 13,230 cells advance every 2 steps, their hourglass rates
  // over those 2 steps. The dissipated hourglass energy is within 15 % of
  // the run without subcycling (measured 7.6 % higher; over one step, the
  // rates of the coarse cells would be doubled).
  auto run_slab = [](const std::string &name, const bool subcycling) {
    Spall::RunResult  result;
    const std::string dir =
      SpallTest::run_scene("hanchak-slab-quarter-coupled.prm",
                           name,
                           {"Discretization=fe",
                            "Geometry/Mesh/Mesh size=0.005",
                            "FE/Integration=reduced",
                            "FE/Hourglass control=viscous",
                            std::string("Time/Subcycling=") +
                              (subcycling ? "true" : "false")},
                           &result);
    EXPECT_EQ(result.status, "completed") << result.message;
    return SpallTest::read_csv(dir + "/statistics.csv");
  };
  const auto   sub    = run_slab("subcycling-slab-viscous", true);
  const auto   ref    = run_slab("subcycling-slab-viscous-ref", false);
  const double hg     = sub.at("hourglass_energy").back();
  const double hg_ref = ref.at("hourglass_energy").back();
  std::cout << "hourglass energy " << hg << " J (every step " << hg_ref
            << " J)\n";
  EXPECT_EQ(sub.at("step").back(), ref.at("step").back());
  EXPECT_GT(hg_ref, 0);
  EXPECT_LT(std::abs(hg - hg_ref), 0.15 * hg_ref);
}
