// Consistent damage across the discretisations (issue 13, "Consistent
// damage"): a crack that crosses the EFG zone, its overlap band and the FE
// far field must dissipate the same energy whether the body is particles,
// finite elements or coupled. Runs the two damage scenes of the issue at
// their (coarse) spacing as efg, fe and coupled, as
// benchmarks/damage_consistency.py does (doc/coupling.md, "Damage across the
// overlap band"), and asserts the must-show's 10 %: (max - min) / mean of
// the three dissipated energies (summary.json's dissipated_energy).
//
// - parameter_files/notched-plate-damage-coupled.prm: a 2D notched plate in
//   tension, one crack from the notch through particles, band and FE;
// - parameter_files/spall-block-damage-3d-coupled.prm: a 3D plate-impact
//   target in uniaxial strain that spalls, the spall plane crossing a
//   cylindrical zone's staircase band.
//
// The half-spacing part of the must-show (each within 10 % of its own value
// at h/2) takes minutes; it is the ctest coupling/damage_consistency_half
// (label long), the script with --check.
#include <gtest/gtest.h>

#include "../test_utilities.h"

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

namespace
{
  /** Dissipated energy of one run of @p scene as @p discretization. */
  double
  dissipated(const std::string &scene, const std::string &discretization)
  {
    Spall::RunResult  result;
    const std::string dir =
      SpallTest::run_scene(scene,
                           "damage-consistency-" + discretization,
                           {"Discretization=" + discretization},
                           &result);
    EXPECT_EQ(result.status, "completed") << result.message;
    return SpallTest::read_csv(dir + "/statistics.csv")
      .at("dissipated_energy")
      .back();
  }

  /** (max - min) / mean of efg, fe and coupled; prints the three. */
  double
  spread(const std::string &scene, const double at_least)
  {
    std::vector<double> e;
    for (const std::string d : {"efg", "fe", "coupled"})
      {
        e.push_back(dissipated(scene, d));
        std::printf("%s %s: dissipated %.5g J\n",
                    scene.c_str(),
                    d.c_str(),
                    e.back());
        // A crack formed: not a scene that stays elastic, where 0 = 0 = 0
        // would pass.
        EXPECT_GT(e.back(), at_least) << d;
      }
    const auto [low, high] = std::minmax_element(e.begin(), e.end());
    return (*high - *low) / ((e[0] + e[1] + e[2]) / 3);
  }
} // namespace



// Measured (Release, 2026-12-22): efg 7.613, fe 6.895, coupled 7.564 J/m:
// spread 9.8 %. G_f times the 80 mm ligament is 7.20 J/m; at least half of
// it must be dissipated for the plate to count as cracked. A notch one cell
// wide (Geometry/Mesh/Parameters = w=0.005), whose flanks the particles'
// MLS supports bridge, gives 33.9 % and fails this check.
TEST(DamageConsistency, NotchedPlateEfgFeCoupledDissipateTheSame)
{
  const double s = spread("notched-plate-damage-coupled.prm", 0.5 * 7.20);
  std::printf("spread %.1f %%\n", 100 * s);
  EXPECT_LT(s, 0.10);
}



// Measured (Release, 2026-12-22): efg 0.7922, fe 0.8417, coupled 0.7958 J:
// spread 6.1 %. G_f times the 0.1 m x 0.1 m section is 0.90 J; at least a
// quarter of it must be dissipated for a spall to have formed.
TEST(DamageConsistency, SpalledBlockEfgFeCoupledDissipateTheSame)
{
  const double s = spread("spall-block-damage-3d-coupled.prm", 0.25 * 0.90);
  std::printf("spread %.1f %%\n", 100 * s);
  EXPECT_LT(s, 0.10);
}
