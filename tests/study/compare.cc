// The quantity of interest of `spall compare`: the peak of |sigma_xx| at a
// probe and its arrival, the first time the signal reaches half the peak,
// interpolated linearly between the samples of probes.csv.
#include <gtest/gtest.h>

#include <spall/study/compare.h>

#include <cmath>
#include <limits>
#include <vector>

namespace
{
  /** Samples t_i = i dt, i < n, of @p f. */
  template <typename F>
  void
  sample(const unsigned int   n,
         const double         dt,
         const F             &f,
         std::vector<double> &t,
         std::vector<double> &s)
  {
    t.clear();
    s.clear();
    for (unsigned int i = 0; i < n; ++i)
      {
        t.push_back(i * dt);
        s.push_back(f(i * dt));
      }
  }
} // namespace



// A compressive (negative) ramp from 0 at t0 to -A at t0 + r, then constant:
// the peak is A and the half-peak crossing t0 + r / 2 lies between two
// samples, where the linear interpolation is exact.
TEST(PeakArrival, RampCrossingIsInterpolated)
{
  const double        A = 9.84e6, t0 = 3.3e-6, r = 2.1e-6, dt = 0.7e-6;
  std::vector<double> t, s;
  sample(
    40,
    dt,
    [&](const double x) {
      return x < t0 ? 0.0 : x < t0 + r ? -A * (x - t0) / r : -A;
    },
    t,
    s);
  const Spall::PeakArrival p = Spall::peak_and_arrival(t, s);
  EXPECT_DOUBLE_EQ(p.peak, A);
  ASSERT_TRUE(p.has_arrival);
  // t0 + r / 2 = 4.35e-6 lies in (4.2e-6, 4.9e-6), on the ramp: exact up to
  // round-off.
  EXPECT_NEAR(p.arrival, t0 + 0.5 * r, 1e-12 * t0);
}



// The sin^2 pulse of the wave-bar scenes, delayed by t0: half the peak at
// t0 + T / 4, where sin^2 has its inflection, so linear interpolation between
// samples dt = T / 25 apart is off by O(dt^3) only. t0 = 61.25 dt puts the
// crossing (67.5 dt) midway between two samples, where taking a sample
// instead of interpolating would be off by dt / 2.
TEST(PeakArrival, Sin2PulseArrivesAtQuarterPeriod)
{
  const double        A = 2.0, T = 5e-5, dt = T / 25, t0 = 61.25 * dt;
  std::vector<double> t, s;
  sample(
    200,
    dt,
    [&](const double x) {
      const double phase = M_PI * (x - t0) / T;
      return x > t0 && x < t0 + T ? A * std::sin(phase) * std::sin(phase) : 0;
    },
    t,
    s);
  const Spall::PeakArrival p = Spall::peak_and_arrival(t, s);
  // The samples miss the crest by at most dt / 2: at most
  // sin^2(pi / 50) = 3.9e-3 relative.
  EXPECT_NEAR(p.peak, A, 4e-3 * A);
  ASSERT_TRUE(p.has_arrival);
  // The interpolation error near the inflection is at most
  // pi^2 / 2 (dt / T)^2 dt = 7.9e-3 dt.
  EXPECT_NEAR(p.arrival, t0 + T / 4, 1e-2 * dt);
}



// A signal that starts at its peak arrives at the first sample; one that
// stays zero has no arrival (no peak to reach half of).
TEST(PeakArrival, EdgeCases)
{
  const Spall::PeakArrival at_start =
    Spall::peak_and_arrival({1.0, 2.0, 3.0}, {5.0, -4.0, 1.0});
  EXPECT_EQ(at_start.peak, 5.0);
  ASSERT_TRUE(at_start.has_arrival);
  EXPECT_EQ(at_start.arrival, 1.0);

  const Spall::PeakArrival quiet =
    Spall::peak_and_arrival({0.0, 1.0, 2.0}, {0.0, 0.0, 0.0});
  EXPECT_EQ(quiet.peak, 0.0);
  EXPECT_FALSE(quiet.has_arrival);

  const Spall::PeakArrival empty = Spall::peak_and_arrival({}, {});
  EXPECT_EQ(empty.peak, 0.0);
  EXPECT_FALSE(empty.has_arrival);
}



// A non-finite sample (a run that failed with NaN writes one last row) is
// skipped: it neither becomes the peak nor interrupts the interpolation.
TEST(PeakArrival, NonFiniteSamplesAreSkipped)
{
  const double             nan = std::numeric_limits<double>::quiet_NaN();
  const Spall::PeakArrival p =
    Spall::peak_and_arrival({0.0, 1.0, 2.0, 3.0, 4.0},
                            {0.0, 1.0, nan, 3.0, 4.0});
  EXPECT_EQ(p.peak, 4.0);
  ASSERT_TRUE(p.has_arrival);
  // Half the peak, 2, is crossed between (1, 1) and (3, 3): at t = 2.
  EXPECT_DOUBLE_EQ(p.arrival, 2.0);
}
