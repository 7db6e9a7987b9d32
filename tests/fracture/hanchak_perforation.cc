// Perforation (issue 9): parameter_files/hanchak-48MPa-axisymmetric-coupled.prm
// at its shipped 434 m/s, 2.5 mm zone spacing, cracking on. The projectile
// perforates the 178 mm slab and leaves it slower than it came; the energy
// balance (contact, damage, cracks and released particles included) stays
// within 2 %; no particle moves faster than three times the striking
// velocity (no runaway fragments); the cracks and releases are counted.
// What Vr should be is the validation's business (doc/validation.md); this
// test asserts that the run is sound, not that it matches an experiment.
// HardCasesStaySound does the same at 1058 and 1500 m/s, 5 and 2.5 mm.
#include <gtest/gtest.h>

#include "../test_utilities.h"

#include <algorithm>
#include <fstream>
#include <iostream>
#include <iterator>
#include <string>

TEST(HanchakPerforation, AxisymmetricCoupledAt434)
{
  Spall::RunResult  result;
  const std::string dir = SpallTest::run_scene(
    "hanchak-48MPa-axisymmetric-coupled.prm", "hanchak-434", {}, &result);
  ASSERT_EQ(result.status, "completed") << result.message;
  const auto s = SpallTest::read_csv(dir + "/statistics.csv");

  const double v_s       = s.at("projectile_velocity").front();
  const double v_r       = s.at("projectile_velocity").back();
  double       max_error = 0, max_speed = 0;
  for (const double e : s.at("energy_balance_error"))
    max_error = std::max(max_error, e);
  for (const double v : s.at("max_velocity"))
    max_speed = std::max(max_speed, v);
  std::cout << "Vs = " << v_s << " m/s, Vr = " << v_r
            << " m/s, max energy balance error " << max_error
            << ", fastest point " << max_speed << " m/s, "
            << s.at("n_cracks").back() << " cracks, "
            << s.at("n_released").back() << " released\n";
  EXPECT_NEAR(v_s, 434, 1e-9);
  EXPECT_GT(v_r, 0) << "the projectile must get through";
  EXPECT_LT(v_r, v_s) << "the slab must slow it down";
  EXPECT_EQ(s.at("n_contacts").back(), 0) << "still in contact at the end";
  EXPECT_LT(max_error, 0.02);
  EXPECT_LT(max_speed, 3 * v_s);
  EXPECT_GT(s.at("n_cracks").back(), 0);
  EXPECT_GT(s.at("dissipated_energy").back(), 0);

  // The summary says the same.
  std::ifstream     summary(dir + "/summary.json");
  const std::string text((std::istreambuf_iterator<char>(summary)),
                         std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("\"perforated\": true"), std::string::npos) << text;
}



// The hard cases of the issue: 1058 and 1500 m/s, on the coarsest (5 mm)
// and the shipped (2.5 mm) zone spacing: every run finishes, perforates,
// keeps its energy balance within 2 % and has no point faster than three
// times the striking velocity (the guards stop a run on NaN or an energy
// runaway, so "completed" also means neither happened).
TEST(HanchakPerforation, HardCasesStaySound)
{
  for (const double v : {1058.0, 1500.0})
    for (const double h : {0.005, 0.0025})
      {
        const std::string name = "hanchak-" + std::to_string(int(v)) + "-" +
                                 std::to_string(int(1e4 * h));
        Spall::RunResult  result;
        const std::string dir =
          SpallTest::run_scene("hanchak-48MPa-axisymmetric-coupled.prm",
                               name,
                               {"Projectile/Striking velocity=" +
                                  std::to_string(v),
                                // The scene's rule: End time = 0.43 m / V.
                                "Time/End time=" + std::to_string(0.43 / v),
                                "Geometry/Mesh/Mesh size=" + std::to_string(h)},
                               &result);
        ASSERT_EQ(result.status, "completed") << name << ": " << result.message;
        const auto s         = SpallTest::read_csv(dir + "/statistics.csv");
        double     max_error = 0, max_speed = 0;
        for (const double e : s.at("energy_balance_error"))
          max_error = std::max(max_error, e);
        for (const double u : s.at("max_velocity"))
          max_speed = std::max(max_speed, u);
        const double v_r = s.at("projectile_velocity").back();
        std::cout << name << ": Vr = " << v_r << " m/s, max energy error "
                  << max_error << ", fastest point " << max_speed / v
                  << " Vs\n";
        EXPECT_GT(v_r, 0) << name;
        EXPECT_LT(v_r, v) << name;
        EXPECT_LT(max_error, 0.02) << name;
        EXPECT_LT(max_speed, 3 * v) << name;
      }
}
