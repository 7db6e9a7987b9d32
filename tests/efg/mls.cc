// Unit tests of the MLS kernels and shape functions: the kernels' values
// and slopes, the consistency properties of the shape functions (partition
// of unity and linear reproduction, which the linear basis guarantees to
// round-off), analytic against finite-difference gradients, agreement with
// an independent textbook evaluation, and the failure on a too small
// dilation.
#include <deal.II/base/point.h>
#include <deal.II/base/tensor.h>

#include <spall/efg/kernel.h>
#include <spall/efg/mls.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <vector>

using namespace Spall;
using namespace Spall::EFG;

namespace
{
  Kernel
  make_kernel(const KernelType type)
  {
    Kernel kernel;
    kernel.type = type;
    return kernel;
  }

  const std::vector<KernelType> all_kernels = {KernelType::exponential,
                                               KernelType::cubic_spline};

  std::string
  name(const KernelType type)
  {
    return type == KernelType::exponential ? "exponential" : "cubic spline";
  }

  /**
   * A lattice of n^dim nodes of spacing h starting at origin, each moved by
   * a uniform random offset of up to jitter * h in each coordinate.
   */
  template <int dim>
  std::vector<dealii::Point<dim>>
  jittered_lattice(const unsigned int        n,
                   const double              h,
                   const double              jitter,
                   const dealii::Point<dim> &origin,
                   const unsigned int        seed)
  {
    std::mt19937                           rng(seed);
    std::uniform_real_distribution<double> offset(-jitter * h, jitter * h);
    std::vector<dealii::Point<dim>>        points;
    unsigned int                           n_total = 1;
    for (unsigned int d = 0; d < dim; ++d)
      n_total *= n;
    for (unsigned int i = 0; i < n_total; ++i)
      {
        dealii::Point<dim> p = origin;
        unsigned int       k = i;
        for (unsigned int d = 0; d < dim; ++d, k /= n)
          p[d] += (k % n) * h + offset(rng);
        points.push_back(p);
      }
    return points;
  }

  /** All J with |x - X_J| < r_J, by brute force. */
  template <int dim>
  std::vector<index_type>
  covering(const dealii::Point<dim>              &x,
           const std::vector<dealii::Point<dim>> &positions,
           const std::vector<double>             &radii)
  {
    std::vector<index_type> result;
    for (index_type J = 0; J < positions.size(); ++J)
      if (x.distance(positions[J]) < radii[J])
        result.push_back(J);
    return result;
  }

  /**
   * Evaluation points in the hull [origin, origin + (n-1) h]^dim of the
   * unjittered lattice: all its corners, the centres of its faces, and
   * random interior points. Nodes are jittered, so some of these lie
   * outside the cloud's convex hull, which is where MLS is least
   * well-conditioned.
   */
  template <int dim>
  std::vector<dealii::Point<dim>>
  evaluation_points(const unsigned int        n,
                    const double              h,
                    const dealii::Point<dim> &origin,
                    const unsigned int        n_random)
  {
    const double                    length = (n - 1) * h;
    std::vector<dealii::Point<dim>> points;
    for (unsigned int c = 0; c < (1u << dim); ++c)
      {
        dealii::Point<dim> p = origin;
        for (unsigned int d = 0; d < dim; ++d)
          p[d] += ((c >> d) & 1) * length;
        points.push_back(p);
      }
    for (unsigned int d = 0; d < dim; ++d)
      for (const double side : {0., 1.})
        {
          dealii::Point<dim> p = origin;
          for (unsigned int e = 0; e < dim; ++e)
            p[e] += (e == d ? side : 0.5) * length;
          points.push_back(p);
        }
    std::mt19937                           rng(12345);
    std::uniform_real_distribution<double> u(0., length);
    for (unsigned int i = 0; i < n_random; ++i)
      {
        dealii::Point<dim> p = origin;
        for (unsigned int d = 0; d < dim; ++d)
          p[d] += u(rng);
        points.push_back(p);
      }
    return points;
  }

  // Lattice set-up of the shape function tests. The origin is far from 0
  // compared with h, so that the shift of the basis matters.
  constexpr double       h      = 0.01;
  constexpr double       jitter = 0.3;
  constexpr unsigned int n_2d   = 9;
  constexpr unsigned int n_3d   = 6;

  template <int dim>
  dealii::Point<dim>
  origin()
  {
    dealii::Point<dim> p;
    for (unsigned int d = 0; d < dim; ++d)
      p[d] = 1.0 - 0.7 * d;
    return p;
  }

  template <int dim>
  unsigned int
  nodes_per_direction()
  {
    return dim == 2 ? n_2d : n_3d;
  }
} // namespace



// ---------------------------------------------------------------- kernels

TEST(Kernel, NamesRoundTripAndUnknownNameThrows)
{
  EXPECT_EQ(kernel_type_names(), "exponential|cubic spline");
  EXPECT_EQ(kernel_type_from_name("exponential"), KernelType::exponential);
  EXPECT_EQ(kernel_type_from_name("cubic spline"), KernelType::cubic_spline);
  try
    {
      kernel_type_from_name("gaussian");
      FAIL() << "an unknown kernel name was accepted";
    }
  catch (const std::invalid_argument &e)
    {
      const std::string message = e.what();
      EXPECT_NE(message.find("gaussian"), std::string::npos) << message;
      EXPECT_NE(message.find("exponential|cubic spline"), std::string::npos)
        << message;
    }
}

TEST(Kernel, MaximumAtCentreZeroAtEdgeMonotone)
{
  for (const KernelType type : all_kernels)
    {
      SCOPED_TRACE(name(type));
      const Kernel kernel = make_kernel(type);
      double       w0, dw0;
      kernel.evaluate(0, w0, dw0);
      EXPECT_DOUBLE_EQ(w0, type == KernelType::exponential ? 1. : 2. / 3.);
      EXPECT_EQ(dw0, 0.);

      double previous = w0;
      for (unsigned int i = 1; i < 1000; ++i)
        {
          const double q = i / 1000.;
          double       w, dw;
          kernel.evaluate(q, w, dw);
          EXPECT_LT(w, previous) << "q = " << q;
          EXPECT_GT(w, 0.) << "q = " << q;
          EXPECT_LT(dw, 0.) << "q = " << q;
          previous = w;
        }
      for (const double q : {1., 1. + 1e-14, 1.5, 10.})
        {
          double w = -1, dw = -1;
          kernel.evaluate(q, w, dw);
          EXPECT_EQ(w, 0.) << "q = " << q;
          EXPECT_EQ(dw, 0.) << "q = " << q;
        }
    }
}

TEST(Kernel, SlopeMatchesFiniteDifferences)
{
  // Central differences with step 1e-6: the truncation error is
  // delta^2/6 |w'''| <= 1e-12 * 2e2 (the exponential kernel with alpha =
  // 0.3 has |w'''| of order 1/alpha^3 ~ 40), the round-off eps/delta ~
  // 2e-10; 1e-7 is well above both and far below |w'| ~ 1.
  const double delta = 1e-6;
  for (const KernelType type : all_kernels)
    {
      SCOPED_TRACE(name(type));
      const Kernel kernel = make_kernel(type);
      for (unsigned int i = 1; i < 100; ++i)
        {
          const double q = i / 100.;
          double       w, dw, w_plus, w_minus, unused;
          kernel.evaluate(q, w, dw);
          kernel.evaluate(q + delta, w_plus, unused);
          kernel.evaluate(q - delta, w_minus, unused);
          EXPECT_NEAR(dw, (w_plus - w_minus) / (2 * delta), 1e-7)
            << "q = " << q;
        }
    }
}

TEST(Kernel, ClosedFormsAndSplineContinuity)
{
  Kernel exponential            = make_kernel(KernelType::exponential);
  exponential.exponential_shape = 0.5;
  double w, dw;
  exponential.evaluate(0.4, w, dw);
  const double offset = std::exp(-4.);
  EXPECT_NEAR(w, (std::exp(-0.64) - offset) / (1 - offset), 1e-15);
  EXPECT_NEAR(dw, -2 * 0.4 / 0.25 * std::exp(-0.64) / (1 - offset), 1e-14);

  // The two pieces of the spline meet with equal value, slope and
  // curvature at q = 1/2: w = 1/6, w' = -1, w'' = 4.
  const Kernel spline = make_kernel(KernelType::cubic_spline);
  double       w_left, dw_left, w_right, dw_right;
  spline.evaluate(0.5, w_left, dw_left);
  spline.evaluate(std::nextafter(0.5, 1.), w_right, dw_right);
  EXPECT_NEAR(w_left, 1. / 6., 1e-15);
  EXPECT_NEAR(w_right, 1. / 6., 1e-15);
  EXPECT_NEAR(dw_left, -1., 1e-15);
  EXPECT_NEAR(dw_right, -1., 1e-14);
  spline.evaluate(0.75, w, dw);
  EXPECT_NEAR(w, 4. / 3. - 3. + 2.25 - 4. / 3. * 0.421875, 1e-15);
}



// ---------------------------------------------------- shape functions

namespace
{
  /**
   * Partition of unity and linear reproduction, with their gradient
   * counterparts, at the evaluation points of a jittered lattice cloud for
   * one kernel and one dilation. The neighbour lists are exactly the
   * covering nodes, as the EFG subdomain will pass them.
   */
  template <int dim>
  void
  check_consistency(const KernelType type, const double dilation)
  {
    SCOPED_TRACE(name(type) + ", dilation " + std::to_string(dilation));
    const unsigned int n = nodes_per_direction<dim>();
    const auto         positions =
      jittered_lattice<dim>(n, h, jitter, origin<dim>(), 42);
    const std::vector<double>    radii(positions.size(), dilation * h);
    const MLSShapeFunctions<dim> mls(make_kernel(type));

    std::vector<double>                 values;
    std::vector<dealii::Tensor<1, dim>> gradients;
    double                              min_rcond = 1;
    for (const auto &x : evaluation_points<dim>(n, h, origin<dim>(), 40))
      {
        SCOPED_TRACE("x = " + std::to_string(x[0]) + " " +
                     std::to_string(x[1]));
        const auto   neighbors = covering(x, positions, radii);
        const double rcond =
          mls.compute(x, neighbors, positions, radii, values, &gradients);
        ASSERT_EQ(values.size(), neighbors.size());
        ASSERT_EQ(gradients.size(), neighbors.size());
        EXPECT_GT(rcond, 0.);
        EXPECT_LE(rcond, 1.);
        min_rcond = std::min(min_rcond, rcond);

        double                 sum = 0;
        dealii::Tensor<1, dim> sum_gradient, reproduced;
        dealii::Tensor<2, dim> sum_x_gradient;
        for (unsigned int k = 0; k < neighbors.size(); ++k)
          {
            const dealii::Point<dim> &X = positions[neighbors[k]];
            sum += values[k];
            sum_gradient += gradients[k];
            reproduced += values[k] * X;
            sum_x_gradient += dealii::outer_product(X, gradients[k]);
          }
        // Round-off level for O(30) terms of order 1 (values) and 1/h
        // (gradients) is ~1e-14; the properties are exact otherwise.
        EXPECT_NEAR(sum, 1., 1e-10);
        EXPECT_LT(h * sum_gradient.norm(), 1e-10);
        EXPECT_LT((reproduced - x).norm() / h, 1e-10);
        for (unsigned int a = 0; a < dim; ++a)
          for (unsigned int b = 0; b < dim; ++b)
            EXPECT_NEAR(sum_x_gradient[a][b], a == b ? 1. : 0., 1e-10)
              << "a = " << a << ", b = " << b;
      }
    // A jittered lattice at these dilations is a well-posed neighbourhood
    // everywhere, including the corners of the cloud.
    EXPECT_GT(min_rcond, 1e-6);
  }
} // namespace

TEST(MLSShapeFunctions, PartitionOfUnityAndLinearReproduction2D)
{
  for (const KernelType type : all_kernels)
    for (const double dilation : {1.6, 1.9, 2.2})
      check_consistency<2>(type, dilation);
}

TEST(MLSShapeFunctions, PartitionOfUnityAndLinearReproduction3D)
{
  for (const KernelType type : all_kernels)
    for (const double dilation : {1.6, 1.9, 2.2})
      check_consistency<3>(type, dilation);
}

namespace
{
  /**
   * Analytic gradients against central differences of the values. All
   * nodes are passed as neighbours, so that the lists at x and x +/- delta
   * are the same and nodes that do not cover x must come out as zeros.
   * Radii vary from node to node.
   */
  template <int dim>
  void
  check_gradients(const KernelType type)
  {
    SCOPED_TRACE(name(type));
    const unsigned int n = nodes_per_direction<dim>();
    const auto         positions =
      jittered_lattice<dim>(n, h, jitter, origin<dim>(), 7);
    std::mt19937                           rng(3);
    std::uniform_real_distribution<double> dilation(1.6, 2.2);
    std::vector<double>                    radii;
    for (unsigned int J = 0; J < positions.size(); ++J)
      radii.push_back(dilation(rng) * h);
    std::vector<index_type> all(positions.size());
    for (index_type J = 0; J < all.size(); ++J)
      all[J] = J;
    const MLSShapeFunctions<dim> mls(make_kernel(type));

    // Step delta = 1e-5 h. N varies on the length scale alpha r ~ 0.6 h
    // (exponential kernel) or r/2 (spline), so the truncation error of
    // central differences relative to |grad N| ~ 1/h is of order
    // (delta / 0.6 h)^2 ~ 3e-10 (times a modest constant from N'''); the
    // round-off is eps / delta * h ~ 2e-11. The tolerance 1e-7 (in units of
    // 1/h) is far above both and far below the O(1/h) error that a wrong
    // term in the gradient would cause. The exponential kernel's slope
    // jumps at q = 1, so points within a few delta of a support boundary
    // are skipped.
    const double delta = 1e-5 * h;

    std::vector<double>                 values, plus, minus;
    std::vector<dealii::Tensor<1, dim>> gradients;
    unsigned int                        n_checked = 0, n_nonzero = 0;
    double                              max_error = 0;
    for (const auto &x : evaluation_points<dim>(n, h, origin<dim>(), 40))
      {
        bool near_edge = false;
        for (index_type J = 0; J < positions.size(); ++J)
          if (std::abs(x.distance(positions[J]) - radii[J]) < 10 * delta)
            near_edge = true;
        if (near_edge)
          continue;
        ++n_checked;

        mls.compute(x, all, positions, radii, values, &gradients);
        for (unsigned int k = 0; k < all.size(); ++k)
          if (!(x.distance(positions[k]) < radii[k]))
            {
              EXPECT_EQ(values[k], 0.);
              EXPECT_EQ(gradients[k].norm(), 0.);
            }
          else if (gradients[k].norm() > 0)
            ++n_nonzero;

        for (unsigned int c = 0; c < dim; ++c)
          {
            dealii::Point<dim> x_plus = x, x_minus = x;
            x_plus[c] += delta;
            x_minus[c] -= delta;
            mls.compute(x_plus, all, positions, radii, plus, nullptr);
            mls.compute(x_minus, all, positions, radii, minus, nullptr);
            for (unsigned int k = 0; k < all.size(); ++k)
              {
                const double fd    = (plus[k] - minus[k]) / (2 * delta);
                const double error = h * std::abs(gradients[k][c] - fd);
                max_error          = std::max(max_error, error);
                EXPECT_LT(error, 1e-7)
                  << "node " << k << ", direction " << c << ", analytic "
                  << gradients[k][c] << ", fd " << fd;
              }
          }
      }
    EXPECT_GE(n_checked, 40u);
    // About pi 1.9^2 = 11 (2D) or 4/3 pi 1.9^3 = 29 (3D) nodes cover an
    // interior point, fewer at the boundary.
    EXPECT_GT(n_nonzero, (dim == 2 ? 6 : 15) * n_checked);
    std::cout << "  " << dim << "D " << name(type)
              << ": max h |grad N - FD| = " << max_error << " over "
              << n_checked << " points\n";
  }
} // namespace

TEST(MLSShapeFunctions, GradientsMatchFiniteDifferences2D)
{
  for (const KernelType type : all_kernels)
    check_gradients<2>(type);
}

TEST(MLSShapeFunctions, GradientsMatchFiniteDifferences3D)
{
  for (const KernelType type : all_kernels)
    check_gradients<3>(type);
}

namespace
{
  /**
   * N_J(x) = p^T(x) A^{-1}(x) w_J p(X_J) evaluated as written in the seed
   * paper (eq. 3-4): unshifted, unscaled basis [1, x, y(, z)], moment
   * matrix solved by Gaussian elimination with partial pivoting. The cloud
   * lies near the origin so that this naive form is well-conditioned
   * enough for a 1e-9 comparison.
   */
  template <int dim>
  std::vector<double>
  textbook_values(const dealii::Point<dim>              &x,
                  const std::vector<index_type>         &neighbors,
                  const std::vector<dealii::Point<dim>> &positions,
                  const std::vector<double>             &radii,
                  const Kernel                          &kernel)
  {
    constexpr unsigned int m     = dim + 1;
    const auto             basis = [](const dealii::Point<dim> &y) {
      std::vector<double> p(m, 1.);
      for (unsigned int d = 0; d < dim; ++d)
        p[d + 1] = y[d];
      return p;
    };
    std::vector<std::vector<double>> A(m, std::vector<double>(m + 1, 0.));
    std::vector<double>              w(neighbors.size());
    for (unsigned int k = 0; k < neighbors.size(); ++k)
      {
        const index_type J = neighbors[k];
        double           unused;
        kernel.evaluate(x.distance(positions[J]) / radii[J], w[k], unused);
        const auto p = basis(positions[J]);
        for (unsigned int i = 0; i < m; ++i)
          for (unsigned int j = 0; j < m; ++j)
            A[i][j] += w[k] * p[i] * p[j];
      }
    // Solve A gamma = p(x): then N_J = w_J gamma . p(X_J).
    const auto px = basis(x);
    for (unsigned int i = 0; i < m; ++i)
      A[i][m] = px[i];
    for (unsigned int c = 0; c < m; ++c)
      {
        unsigned int pivot = c;
        for (unsigned int i = c + 1; i < m; ++i)
          if (std::abs(A[i][c]) > std::abs(A[pivot][c]))
            pivot = i;
        std::swap(A[c], A[pivot]);
        for (unsigned int i = c + 1; i < m; ++i)
          {
            const double f = A[i][c] / A[c][c];
            for (unsigned int j = c; j <= m; ++j)
              A[i][j] -= f * A[c][j];
          }
      }
    std::vector<double> gamma(m);
    for (unsigned int i = m; i-- > 0;)
      {
        double sum = A[i][m];
        for (unsigned int j = i + 1; j < m; ++j)
          sum -= A[i][j] * gamma[j];
        gamma[i] = sum / A[i][i];
      }
    std::vector<double> N(neighbors.size());
    for (unsigned int k = 0; k < neighbors.size(); ++k)
      {
        const auto p  = basis(positions[neighbors[k]]);
        double     gp = 0;
        for (unsigned int i = 0; i < m; ++i)
          gp += gamma[i] * p[i];
        N[k] = w[k] * gp;
      }
    return N;
  }

  template <int dim>
  void
  check_against_textbook(const KernelType type)
  {
    SCOPED_TRACE(name(type));
    const unsigned int n = nodes_per_direction<dim>();
    // Spacing 1 near the origin: the unshifted basis is then harmless.
    const dealii::Point<dim> corner;
    const auto positions = jittered_lattice<dim>(n, 1., jitter, corner, 11);
    const std::vector<double>    radii(positions.size(), 1.8);
    const Kernel                 kernel = make_kernel(type);
    const MLSShapeFunctions<dim> mls(kernel);
    std::vector<double>          values;
    double                       max_value = 0;
    for (const auto &x : evaluation_points<dim>(n, 1., corner, 20))
      {
        const auto neighbors = covering(x, positions, radii);
        mls.compute(x, neighbors, positions, radii, values, nullptr);
        const auto reference =
          textbook_values(x, neighbors, positions, radii, kernel);
        for (unsigned int k = 0; k < neighbors.size(); ++k)
          {
            EXPECT_NEAR(values[k], reference[k], 1e-9);
            max_value = std::max(max_value, std::abs(values[k]));
          }
      }
    EXPECT_GT(max_value, 0.1);
  }
} // namespace

TEST(MLSShapeFunctions, AgreesWithTextbookEvaluation)
{
  for (const KernelType type : all_kernels)
    {
      check_against_textbook<2>(type);
      check_against_textbook<3>(type);
    }
}

TEST(MLSShapeFunctions, KernelsGiveDifferentShapeFunctions)
{
  // Partition of unity and linear reproduction hold for any positive
  // weights; this makes sure the kernel actually enters.
  const auto positions = jittered_lattice<2>(n_2d, h, jitter, origin<2>(), 42);
  const std::vector<double> radii(positions.size(), 2. * h);
  dealii::Point<2>          x = origin<2>();
  x[0] += 3.3 * h;
  x[1] += 4.1 * h;
  const auto          neighbors = covering(x, positions, radii);
  std::vector<double> exponential, spline;
  MLSShapeFunctions<2>(make_kernel(KernelType::exponential))
    .compute(x, neighbors, positions, radii, exponential, nullptr);
  MLSShapeFunctions<2>(make_kernel(KernelType::cubic_spline))
    .compute(x, neighbors, positions, radii, spline, nullptr);
  double difference = 0;
  for (unsigned int k = 0; k < neighbors.size(); ++k)
    difference = std::max(difference, std::abs(exponential[k] - spline[k]));
  EXPECT_GT(difference, 1e-3);
}

TEST(MLSShapeFunctions, OutputsAreReusedWithoutReallocation)
{
  const auto positions = jittered_lattice<3>(n_3d, h, jitter, origin<3>(), 42);
  const std::vector<double> radii(positions.size(), 1.9 * h);
  dealii::Point<3>          x = origin<3>();
  for (unsigned int d = 0; d < 3; ++d)
    x[d] += 2.5 * h;
  const auto                        neighbors = covering(x, positions, radii);
  std::vector<double>               values;
  std::vector<dealii::Tensor<1, 3>> gradients;
  values.reserve(64);
  gradients.reserve(64);
  ASSERT_LT(neighbors.size(), 64u);
  const double *const               v = values.data();
  const dealii::Tensor<1, 3> *const g = gradients.data();
  const MLSShapeFunctions<3>        mls(Kernel{});
  mls.compute(x, neighbors, positions, radii, values, &gradients);
  EXPECT_EQ(values.data(), v);
  EXPECT_EQ(gradients.data(), g);
  EXPECT_EQ(values.size(), neighbors.size());
}

TEST(MLSShapeFunctions, RejectsNonPositiveExponentialShape)
{
  Kernel kernel;
  kernel.exponential_shape = 0;
  EXPECT_THROW(MLSShapeFunctions<2>{kernel}, std::invalid_argument);
  kernel.type = KernelType::cubic_spline;
  EXPECT_NO_THROW(MLSShapeFunctions<2>{kernel});
}



// ---------------------------------------------- singular moment matrix

namespace
{
  /**
   * On an unjittered lattice of spacing h with dilation 0.9, a lattice node
   * is covered only by itself and the midpoint of a lattice edge only by
   * the edge's two ends: fewer than dim + 1 nodes, or collinear ones. With
   * dilation 1.6 the same points are fine (the control that makes the test
   * fail if compute() threw for some other reason).
   */
  template <int dim>
  void
  check_too_small_dilation(const KernelType type)
  {
    SCOPED_TRACE(name(type));
    const auto positions = jittered_lattice<dim>(5, h, 0., origin<dim>(), 0);
    const MLSShapeFunctions<dim>        mls(make_kernel(type));
    std::vector<double>                 values;
    std::vector<dealii::Tensor<1, dim>> gradients;

    dealii::Point<dim> node = origin<dim>();
    for (unsigned int d = 0; d < dim; ++d)
      node[d] += 2 * h;
    dealii::Point<dim> edge_midpoint = node;
    edge_midpoint[0] += 0.5 * h;

    for (const auto &[x, n_covering] :
         {std::make_pair(node, 1u), std::make_pair(edge_midpoint, 2u)})
      {
        const std::vector<double> small(positions.size(), 0.9 * h);
        const auto                neighbors = covering(x, positions, small);
        ASSERT_EQ(neighbors.size(), n_covering);
        try
          {
            mls.compute(x, neighbors, positions, small, values, &gradients);
            FAIL() << "no exception with " << n_covering << " covering nodes";
          }
        catch (const SingularMomentMatrix &e)
          {
            EXPECT_EQ(e.n_nonzero_weights(), n_covering);
            const std::string message = e.what();
            EXPECT_NE(message.find(std::to_string(n_covering) + " of the"),
                      std::string::npos)
              << message;
            EXPECT_NE(message.find("dilation"), std::string::npos) << message;
          }

        const std::vector<double> large(positions.size(), 1.6 * h);
        EXPECT_NO_THROW(mls.compute(
          x, covering(x, positions, large), positions, large, values, nullptr));
      }

    // No covering node at all.
    EXPECT_THROW(
      mls.compute(node, {}, positions, std::vector<double>(), values, nullptr),
      SingularMomentMatrix);
  }

  /**
   * Nodes on a line (2D) or plane (3D) in a direction not aligned with the
   * axes, alternately moved off it by +/- offset * h. The scaled moment
   * matrix then has a smallest eigenvalue of order (offset h / r)^2, so its
   * reciprocal condition number is about 2.5e-13 for offset = 1e-6, below
   * the threshold 1e-12 although the Cholesky pivots are safely positive
   * (this exercises the condition number test, not a failed pivot), and
   * about 2.5e-9 for offset = 1e-4, which is accepted. With offset 0 the
   * matrix is singular up to round-off.
   */
  template <int dim>
  double
  compute_near_degenerate(const KernelType type, const double offset)
  {
    const dealii::Point<dim>        x = origin<dim>();
    dealii::Tensor<1, dim>          u, v, normal;
    std::vector<dealii::Point<dim>> positions;
    if (dim == 2)
      {
        u[0]      = std::cos(0.3);
        u[1]      = std::sin(0.3);
        normal[0] = -u[1];
        normal[1] = u[0];
        for (const double t : {-0.7, -0.2, 0.1, 0.45, 0.8})
          positions.push_back(x + t * h * u);
      }
    else
      {
        // Orthonormal, with u x v = normal.
        u[0]      = 0.6;
        u[1]      = 0.48;
        u[2]      = 0.64;
        v[0]      = -0.8;
        v[1]      = 0.36;
        v[2]      = 0.48;
        normal[1] = -0.8;
        normal[2] = 0.6;
        for (const double s : {-0.6, 0.1, 0.7})
          for (const double t : {-0.5, 0.2, 0.65})
            positions.push_back(x + s * h * u + t * h * v);
      }
    for (unsigned int J = 0; J < positions.size(); ++J)
      positions[J] += (J % 2 == 0 ? 1. : -1.) * offset * h * normal;
    const std::vector<double> radii(positions.size(), 2 * h);
    std::vector<index_type>   neighbors(positions.size());
    for (index_type J = 0; J < neighbors.size(); ++J)
      neighbors[J] = J;
    std::vector<double> values;
    return MLSShapeFunctions<dim>(make_kernel(type))
      .compute(x, neighbors, positions, radii, values, nullptr);
  }

  template <int dim>
  void
  check_near_degenerate(const KernelType type)
  {
    SCOPED_TRACE(name(type) + ", " + std::to_string(dim) + "D");
    const unsigned int n_nodes = dim == 2 ? 5 : 9;
    for (const double offset : {0., 1e-6})
      try
        {
          compute_near_degenerate<dim>(type, offset);
          FAIL() << "no exception for offset " << offset;
        }
      catch (const SingularMomentMatrix &e)
        {
          EXPECT_EQ(e.n_nonzero_weights(), n_nodes);
          EXPECT_LT(e.reciprocal_condition_number(), 1e-12);
          if (offset > 0)
            {
              EXPECT_GT(e.reciprocal_condition_number(), 1e-15)
                << "the pivots should have been positive";
            }
        }
    const double rcond = compute_near_degenerate<dim>(type, 1e-4);
    EXPECT_GT(rcond, 1e-12);
    EXPECT_LT(rcond, 1e-7);
  }
} // namespace

TEST(MLSShapeFunctions, TooSmallDilationThrows)
{
  for (const KernelType type : all_kernels)
    {
      check_too_small_dilation<2>(type);
      check_too_small_dilation<3>(type);
    }
}

TEST(MLSShapeFunctions, NodesNearlyOnALineOrPlaneThrow)
{
  for (const KernelType type : all_kernels)
    {
      check_near_degenerate<2>(type);
      check_near_degenerate<3>(type);
    }
}
