// The geometric regions of subsection Geometry run with the default EFG
// parameters: a cylinder (an unstructured hexahedral mesh through gmsh,
// whose elongated cells need supports sized by their extent, not only by
// their volume) is set up, its volume matches pi R^2 L, and a pulse runs.
#include <gtest/gtest.h>

#include "../test_utilities.h"

#include <cmath>
#include <fstream>
#include <sstream>

TEST(Regions, CylinderRunsWithDefaults)
{
  const double      R = 0.05, L = 0.2;
  Spall::RunResult  result;
  const std::string dir =
    SpallTest::run_scene("wave-bar-efg.prm",
                         "cylinder",
                         {"Geometry/Region=cylinder",
                          "Geometry/Particle spacing=0.01",
                          "Geometry/Cylinder/Radius=" + std::to_string(R),
                          "Geometry/Cylinder/Length=" + std::to_string(L),
                          "Geometry/Cylinder/Axis=x",
                          "Boundary conditions/Symmetry boundaries=",
                          "Boundary conditions/Velocity boundaries=1",
                          "Output/Probe points=",
                          "Time/End time=5e-5"},
                         &result);
  ASSERT_EQ(result.status, "completed") << result.message;
  std::ifstream      in(dir + "/summary.json");
  std::ostringstream text;
  text << in.rdbuf();
  const std::string s   = text.str();
  const auto        pos = s.find("\"volume\": ");
  ASSERT_NE(pos, std::string::npos);
  const double volume = std::stod(s.substr(pos + 10));
  // The polygonal cross-section of the mesh loses a little area.
  EXPECT_NEAR(volume, M_PI * R * R * L, 0.01 * M_PI * R * R * L);
  const auto stats = SpallTest::read_csv(dir + "/statistics.csv");
  EXPECT_GT(stats.at("kinetic_energy").back(), 0);
  EXPECT_LT(stats.at("energy_balance_error").back(), 0.01);
}
