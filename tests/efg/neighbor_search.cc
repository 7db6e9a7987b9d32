// Unit tests of the cell-list neighbour search: both queries agree with
// brute force on random clouds with variable radii (including zero radii,
// a few very large ones, points outside the cloud and a clustered cloud
// that forces enlarged bins), in 2D and 3D, also when called from several
// threads at once.
#include <deal.II/base/point.h>

#include <spall/efg/neighbor_search.h>

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <stdexcept>
#include <thread>
#include <vector>

using namespace Spall;
using namespace Spall::EFG;

namespace
{
  /** Brute force of find_covering_nodes(), same test on squares. */
  template <int dim>
  std::vector<index_type>
  brute_covering(const dealii::Point<dim>              &x,
                 const std::vector<dealii::Point<dim>> &positions,
                 const std::vector<double>             &radii)
  {
    std::vector<index_type> result;
    for (index_type J = 0; J < positions.size(); ++J)
      if ((x - positions[J]).norm_square() < radii[J] * radii[J])
        result.push_back(J);
    return result;
  }

  /** Brute force of find_within(). */
  template <int dim>
  std::vector<index_type>
  brute_within(const dealii::Point<dim>              &x,
               const double                           radius,
               const std::vector<dealii::Point<dim>> &positions)
  {
    std::vector<index_type> result;
    for (index_type J = 0; J < positions.size(); ++J)
      if ((x - positions[J]).norm_square() < radius * radius)
        result.push_back(J);
    return result;
  }

  /** Uniform random point in the box [lower, upper]. */
  template <int dim>
  dealii::Point<dim>
  random_point(std::mt19937             &rng,
               const dealii::Point<dim> &lower,
               const dealii::Point<dim> &upper)
  {
    dealii::Point<dim> p;
    for (unsigned int d = 0; d < dim; ++d)
      p[d] = std::uniform_real_distribution<double>(lower[d], upper[d])(rng);
    return p;
  }

  template <int dim>
  struct Cloud
  {
    std::vector<dealii::Point<dim>> positions;
    std::vector<double>             radii;
    /** Mean spacing. Units: m. */
    double             spacing;
    dealii::Point<dim> lower, upper;
  };

  /**
   * n random nodes in an anisotropic box with radii between 0.5 and 2.5
   * times the mean spacing; every 20th radius is 0 and every 97th is 6
   * spacings, which makes r_max much larger than typical radii.
   */
  template <int dim>
  Cloud<dim>
  random_cloud(const unsigned int n, const unsigned int seed)
  {
    Cloud<dim>   cloud;
    std::mt19937 rng(seed);
    double       volume = 1;
    for (unsigned int d = 0; d < dim; ++d)
      {
        cloud.lower[d] = -0.3 * (d + 1);
        cloud.upper[d] = 0.5 + 0.4 * d;
        volume *= cloud.upper[d] - cloud.lower[d];
      }
    cloud.spacing = std::pow(volume / n, 1. / dim);
    std::uniform_real_distribution<double> factor(0.5, 2.5);
    for (unsigned int J = 0; J < n; ++J)
      {
        cloud.positions.push_back(random_point(rng, cloud.lower, cloud.upper));
        double r = factor(rng) * cloud.spacing;
        if (J % 20 == 0)
          r = 0;
        else if (J % 97 == 0)
          r = 6 * cloud.spacing;
        cloud.radii.push_back(r);
      }
    return cloud;
  }

  /**
   * Query points: random ones in the box enlarged by 20% on each side (some
   * outside the cloud), and a sample of the nodes themselves (distance 0).
   */
  template <int dim>
  std::vector<dealii::Point<dim>>
  query_points(const Cloud<dim> &cloud, const unsigned int n_random)
  {
    std::mt19937       rng(99);
    dealii::Point<dim> lower = cloud.lower, upper = cloud.upper;
    for (unsigned int d = 0; d < dim; ++d)
      {
        const double margin = 0.2 * (cloud.upper[d] - cloud.lower[d]);
        lower[d] -= margin;
        upper[d] += margin;
      }
    std::vector<dealii::Point<dim>> points;
    for (unsigned int i = 0; i < n_random; ++i)
      points.push_back(random_point(rng, lower, upper));
    for (unsigned int J = 0; J < cloud.positions.size(); J += 37)
      points.push_back(cloud.positions[J]);
    return points;
  }

  template <int dim>
  void
  check_against_brute_force(const Cloud<dim>                      &cloud,
                            const std::vector<dealii::Point<dim>> &points)
  {
    const NeighborSearch<dim> search(cloud.positions, cloud.radii);
    EXPECT_EQ(search.n_nodes(), cloud.positions.size());
    EXPECT_GE(search.bin_edge(), search.max_radius());

    std::mt19937                           rng(5);
    std::uniform_real_distribution<double> factor(0., 3.);
    std::vector<index_type>                result;
    std::size_t                            n_found = 0;
    for (const auto &x : points)
      {
        search.find_covering_nodes(x, result);
        EXPECT_EQ(result, brute_covering(x, cloud.positions, cloud.radii));
        n_found += result.size();

        for (const double radius :
             {factor(rng) * cloud.spacing, 0., 1e-3 * cloud.spacing, 10.})
          {
            search.find_within(x, radius, result);
            EXPECT_EQ(result, brute_within(x, radius, cloud.positions))
              << "radius " << radius;
          }
      }
    // Guard against a vacuous comparison of empty lists.
    EXPECT_GT(n_found, points.size());
  }
} // namespace

TEST(NeighborSearch, AgreesWithBruteForce2D)
{
  const auto cloud = random_cloud<2>(3000, 1);
  check_against_brute_force(cloud, query_points(cloud, 300));
}

TEST(NeighborSearch, AgreesWithBruteForce3D)
{
  const auto cloud = random_cloud<3>(4000, 2);
  check_against_brute_force(cloud, query_points(cloud, 300));
}

namespace
{
  /**
   * Half of a random cloud moved 1e7 spacings away along direction 1:
   * bins of edge r_max would number ~1e6 times the nodes, so the cap must
   * enlarge them. Queries go to both clusters.
   */
  template <int dim>
  void
  check_clustered(const unsigned int seed)
  {
    const Cloud<dim> original = random_cloud<dim>(1000, seed);
    Cloud<dim>       cloud    = original;
    const double     shift    = 1e7 * cloud.spacing;
    for (unsigned int J = 0; J < 500; ++J)
      cloud.positions[J][1] += shift;
    cloud.upper[1] += shift;

    auto points = query_points(original, 150);
    for (unsigned int i = 0, n = points.size(); i < n; ++i)
      {
        dealii::Point<dim> p = points[i];
        p[1] += shift;
        points.push_back(p);
      }

    const NeighborSearch<dim> search(cloud.positions, cloud.radii);
    EXPECT_GT(search.bin_edge(), 100 * search.max_radius());
    check_against_brute_force(cloud, points);
  }
} // namespace

TEST(NeighborSearch, ClusteredCloudGetsEnlargedBins)
{
  check_clustered<2>(3);
  check_clustered<3>(4);
}

TEST(NeighborSearch, DegenerateClouds)
{
  std::vector<index_type> result = {7};

  const NeighborSearch<3> empty({}, {});
  empty.find_covering_nodes(dealii::Point<3>(), result);
  EXPECT_TRUE(result.empty());
  empty.find_within(dealii::Point<3>(), 1., result);
  EXPECT_TRUE(result.empty());

  // All nodes at one point: zero extent in every direction.
  const std::vector<dealii::Point<2>> same(5, dealii::Point<2>(1., 2.));
  const NeighborSearch<2> coincident(same, {0.1, 0., 0.2, 0.1, 0.3});
  coincident.find_covering_nodes(dealii::Point<2>(1.05, 2.), result);
  EXPECT_EQ(result, (std::vector<index_type>{0, 2, 3, 4}));
  coincident.find_covering_nodes(dealii::Point<2>(1.25, 2.), result);
  EXPECT_EQ(result, (std::vector<index_type>{4}));
  coincident.find_within(dealii::Point<2>(1., 2.4), 0.5, result);
  EXPECT_EQ(result, (std::vector<index_type>{0, 1, 2, 3, 4}));

  // All radii zero: nothing covers anything (the test is strict).
  const NeighborSearch<2> zero({dealii::Point<2>(), dealii::Point<2>(1., 0.)},
                               {0., 0.});
  zero.find_covering_nodes(dealii::Point<2>(), result);
  EXPECT_TRUE(result.empty());
  zero.find_within(dealii::Point<2>(0.5, 0.), 0.6, result);
  EXPECT_EQ(result, (std::vector<index_type>{0, 1}));
}

TEST(NeighborSearch, RejectsInvalidInput)
{
  const std::vector<dealii::Point<2>> points(2);
  EXPECT_THROW(NeighborSearch<2>(points, {1.}), std::invalid_argument);
  EXPECT_THROW(NeighborSearch<2>(points, {1., -1.}), std::invalid_argument);
  EXPECT_THROW(NeighborSearch<2>(points, {1., INFINITY}),
               std::invalid_argument);
}

TEST(NeighborSearch, ConcurrentQueriesAgreeWithBruteForce)
{
  const auto                           cloud = random_cloud<3>(3000, 8);
  const NeighborSearch<3>              search(cloud.positions, cloud.radii);
  const auto                           points = query_points(cloud, 400);
  std::vector<std::vector<index_type>> expected;
  for (const auto &x : points)
    expected.push_back(brute_covering(x, cloud.positions, cloud.radii));

  constexpr unsigned int    n_threads = 4;
  std::vector<unsigned int> n_mismatches(n_threads, 0);
  std::vector<std::thread>  threads;
  for (unsigned int t = 0; t < n_threads; ++t)
    threads.emplace_back([&, t]() {
      std::vector<index_type> result;
      // Each thread walks the points in a different order, many times.
      for (unsigned int repeat = 0; repeat < 5; ++repeat)
        for (unsigned int i = 0; i < points.size(); ++i)
          {
            const unsigned int k = (i * (2 * t + 1) + t) % points.size();
            search.find_covering_nodes(points[k], result);
            if (result != expected[k])
              ++n_mismatches[t];
          }
    });
  for (auto &thread : threads)
    thread.join();
  for (unsigned int t = 0; t < n_threads; ++t)
    EXPECT_EQ(n_mismatches[t], 0u) << "thread " << t;
}
