// The Recht–Ipson fit of `spall sweep` on synthetic shots made from known
// a, p and Vbl (a test of the fit, not a validation of anything), the
// bracket of the shots and the ballistic limit reported from them.
#include <gtest/gtest.h>

#include <spall/study/ballistic_fit.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

namespace
{
  using Spall::Study::BallisticPoint;

  /** Shots at @p velocities of the Recht–Ipson curve (a, p, Vbl). */
  std::vector<BallisticPoint>
  synthetic(const double               a,
            const double               p,
            const double               vbl,
            const std::vector<double> &velocities)
  {
    std::vector<BallisticPoint> points;
    for (const double vs : velocities)
      points.push_back(
        {vs,
         Spall::Study::recht_ipson_residual_velocity(a, p, vbl, vs),
         vs > vbl});
    return points;
  }



  /** Sum of squared residuals of (a, p, Vbl) as the fit counts them. */
  double
  sse(const std::vector<BallisticPoint> &points,
      const double                       a,
      const double                       p,
      const double                       vbl)
  {
    double sum = 0;
    for (const BallisticPoint &point : points)
      {
        const double y =
          point.perforated ? std::max(point.residual_velocity, 0.0) : 0.0;
        const double r = y - Spall::Study::recht_ipson_residual_velocity(
                               a, p, vbl, point.striking_velocity);
        sum += r * r;
      }
    return sum;
  }
} // namespace



// The form itself: 0 at and below the limit, a (Vs^p - Vbl^p)^(1/p) above,
// and Vr -> a Vs far above it.
TEST(RechtIpson, Form)
{
  EXPECT_EQ(Spall::Study::recht_ipson_residual_velocity(0.8, 2, 300, 250), 0);
  EXPECT_EQ(Spall::Study::recht_ipson_residual_velocity(0.8, 2, 300, 300), 0);
  // 0.8 sqrt(500^2 - 300^2) = 0.8 * 400 = 320 (a 3-4-5 triangle).
  EXPECT_NEAR(Spall::Study::recht_ipson_residual_velocity(0.8, 2, 300, 500),
              320,
              1e-12 * 320);
  EXPECT_NEAR(Spall::Study::recht_ipson_residual_velocity(0.8, 3, 300, 3e5),
              0.8 * 3e5,
              1e-9 * 3e5);
}



// Exact shots of a = 0.8, p = 2.2, Vbl = 300 m/s from 200 to 800 m/s, two
// of them below the limit: the fit gives the three back. The tolerance is
// what the zoomed grid resolves (its box ends below 1e-12 of the range)
// after the error of a least-squares minimum in a valley where p and Vbl
// trade off: 1e-6 relative is far above both, far below any physical use.
TEST(RechtIpson, RecoversKnownParameters)
{
  const auto points =
    synthetic(0.8, 2.2, 300, {200, 280, 320, 350, 400, 500, 650, 800});
  const auto fit = Spall::Study::fit_recht_ipson(points);
  ASSERT_TRUE(fit);
  EXPECT_FALSE(fit->p_fixed);
  EXPECT_NEAR(fit->a, 0.8, 1e-6 * 0.8);
  EXPECT_NEAR(fit->p, 2.2, 1e-6 * 2.2);
  EXPECT_NEAR(fit->ballistic_limit, 300, 1e-6 * 300);
  EXPECT_LT(fit->rms_residual, 1e-6);
  EXPECT_EQ(fit->n_points, 8u);
  EXPECT_EQ(fit->n_perforating, 6u);
}



// Other parameters, near the ends of the range of p, and shots only above
// the limit (the fit extrapolates to Vbl).
TEST(RechtIpson, RecoversOtherParameters)
{
  for (const auto &[a, p, vbl] : std::vector<std::array<double, 3>>{
         {{0.95, 1.3, 150}}, {{0.6, 4.5, 420}}, {{0.9, 2.0, 360}}})
    {
      const auto points = synthetic(
        a, p, vbl, {vbl * 1.05, vbl * 1.2, vbl * 1.5, vbl * 2, vbl * 3});
      const auto fit = Spall::Study::fit_recht_ipson(points);
      ASSERT_TRUE(fit);
      EXPECT_NEAR(fit->a, a, 1e-6 * a) << "p " << p;
      EXPECT_NEAR(fit->p, p, 1e-5 * p) << "p " << p;
      EXPECT_NEAR(fit->ballistic_limit, vbl, 1e-6 * vbl) << "p " << p;
    }
}



// A shot that did not perforate counts as Vr = 0, whatever velocity the run
// ended with (a rebound, or a projectile still moving in the target): the
// fit is that of the exact shots.
TEST(RechtIpson, NonPerforatingShotsCountAsZero)
{
  auto points =
    synthetic(0.8, 2.2, 300, {200, 280, 320, 350, 400, 500, 650, 800});
  points[0].residual_velocity = -12; // rebound
  points[1].residual_velocity = 35;  // still moving, not through
  const auto fit              = Spall::Study::fit_recht_ipson(points);
  ASSERT_TRUE(fit);
  EXPECT_NEAR(fit->ballistic_limit, 300, 1e-6 * 300);
  EXPECT_NEAR(fit->p, 2.2, 1e-6 * 2.2);
}



// Shots with a deterministic scatter of up to 4 % of Vr: the fit is a
// least-squares minimum, so its sum of squares is at most that of the
// parameters that made the data (and of a point nearby), and it lands near
// them (this scatter moves Vbl by 1.9 m/s and a by 1.3 %; 20 m/s and 10 %
// allowed, so that only a fit that lost the minimum fails).
TEST(RechtIpson, NoisyShotsFitAtLeastAsWellAsTheTruth)
{
  const double a = 0.85, p = 2.5, vbl = 360;
  auto         points =
    synthetic(a, p, vbl, {300, 340, 380, 420, 480, 560, 650, 750, 900, 1050});
  const std::vector<double> scatter = {
    0, 0, 0.03, -0.04, 0.02, -0.01, 0.04, -0.03, 0.01, -0.02};
  for (std::size_t i = 0; i < points.size(); ++i)
    points[i].residual_velocity *= 1 + scatter[i];
  const auto fit = Spall::Study::fit_recht_ipson(points);
  ASSERT_TRUE(fit);
  const double best = sse(points, fit->a, fit->p, fit->ballistic_limit);
  EXPECT_NEAR(best,
              fit->rms_residual * fit->rms_residual * points.size(),
              1e-9 * best);
  EXPECT_LE(best, sse(points, a, p, vbl));
  EXPECT_LE(best, sse(points, a * 1.01, p, vbl * 0.99));
  EXPECT_NEAR(fit->ballistic_limit, vbl, 20);
  EXPECT_NEAR(fit->a, a, 0.1 * a);
}



// Two perforating shots determine a and Vbl only: p is held at 2 and the
// two are exact. One perforating shot: no fit.
TEST(RechtIpson, FewPerforatingShots)
{
  const auto two = synthetic(0.9, 2, 350, {300, 400, 600});
  const auto fit = Spall::Study::fit_recht_ipson(two);
  ASSERT_TRUE(fit);
  EXPECT_TRUE(fit->p_fixed);
  EXPECT_EQ(fit->p, 2);
  EXPECT_NEAR(fit->a, 0.9, 1e-6);
  EXPECT_NEAR(fit->ballistic_limit, 350, 1e-6 * 350);

  EXPECT_FALSE(
    Spall::Study::fit_recht_ipson(synthetic(0.9, 2, 350, {300, 320, 400})));
  EXPECT_FALSE(Spall::Study::fit_recht_ipson({}));
}



// The bracket: the highest non-perforating and the lowest perforating
// velocity; a non-perforating shot above a perforating one is a zone of
// mixed results.
TEST(BallisticBracket, EndsAndMixedResults)
{
  const auto b = Spall::Study::ballistic_bracket(
    {{250, 0, false}, {500, 300, true}, {320, -3, false}, {420, 90, true}});
  EXPECT_EQ(*b.highest_non_perforating, 320);
  EXPECT_EQ(*b.lowest_perforating, 420);
  EXPECT_FALSE(b.mixed_results());

  const auto mixed = Spall::Study::ballistic_bracket(
    {{400, 10, true}, {430, 0, false}, {500, 200, true}});
  EXPECT_TRUE(mixed.mixed_results());

  const auto open =
    Spall::Study::ballistic_bracket({{400, 10, true}, {500, 200, true}});
  EXPECT_FALSE(open.highest_non_perforating);
  EXPECT_EQ(*open.lowest_perforating, 400);
}



// The reported limit: from the fit, with the uncertainty that covers the
// bracket around it; from the bracket's midpoint without a fit; none when
// the bracket is open and there is no fit.
TEST(BallisticLimit, FromFitOrBracket)
{
  Spall::Study::BallisticBracket bracket;
  bracket.highest_non_perforating = 300;
  bracket.lowest_perforating      = 400;
  Spall::Study::RechtIpsonFit fit;
  fit.ballistic_limit = 330;

  const auto from_fit = Spall::Study::ballistic_limit(bracket, fit);
  EXPECT_EQ(from_fit.method, "recht-ipson fit");
  EXPECT_EQ(*from_fit.value, 330);
  EXPECT_EQ(*from_fit.uncertainty, 70); // 330 + 70 reaches 400

  const auto from_bracket = Spall::Study::ballistic_limit(bracket, {});
  EXPECT_EQ(from_bracket.method, "bracket midpoint");
  EXPECT_EQ(*from_bracket.value, 350);
  EXPECT_EQ(*from_bracket.uncertainty, 50);

  Spall::Study::BallisticBracket mixed;
  mixed.highest_non_perforating = 430;
  mixed.lowest_perforating      = 400;
  const auto zone               = Spall::Study::ballistic_limit(mixed, {});
  EXPECT_EQ(*zone.value, 415);
  EXPECT_EQ(*zone.uncertainty, 15);
  EXPECT_NE(zone.note.find("mixed results"), std::string::npos);

  Spall::Study::BallisticBracket above;
  above.highest_non_perforating = 5;
  const auto none               = Spall::Study::ballistic_limit(above, {});
  EXPECT_EQ(none.method, "none");
  EXPECT_FALSE(none.value);
  EXPECT_FALSE(none.uncertainty);
  EXPECT_NE(none.note.find("above 5 m/s"), std::string::npos);

  Spall::Study::BallisticBracket below;
  below.lowest_perforating = 400;
  const auto extrapolated  = Spall::Study::ballistic_limit(below, fit);
  EXPECT_EQ(*extrapolated.value, 330);
  EXPECT_FALSE(extrapolated.uncertainty);
}
