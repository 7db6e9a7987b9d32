// The multiplier system of the velocity constraints after fracture changed
// rows (doc/theory.md §16): replace_entries() + refresh() keep the old
// factorisation as the preconditioner of conjugate gradients. Whatever the
// solver did, the corrected velocity must satisfy the new constraints and
// equal the correction of a system set up from scratch with the new rows;
// small changes must not refactorise; many changes must, once the
// iterations have cost a factorisation.
#include <deal.II/base/function.h>

#include <gtest/gtest.h>

#include <spall/constraints/velocity_constraints.h>

#include <algorithm>
#include <cmath>
#include <random>

namespace
{
  using Spall::index_type;
  using Constraints = Spall::Constraints::VelocityConstraints<2>;
  using Velocity    = std::vector<dealii::Tensor<1, 2>>;

  constexpr unsigned int n_nodes = 2000, n_rows = 400;

  /** Row r: a tie-like row, node r*5 against a dozen nodes after it. */
  void
  tie_row(const unsigned int       r,
          std::mt19937            &random,
          std::vector<index_type> &nodes,
          std::vector<double>     &coefficients)
  {
    std::uniform_real_distribution<double> weight(0.1, 1.0);
    nodes.assign(1, 5 * r);
    coefficients.assign(1, -1.0);
    double sum = 0;
    for (unsigned int k = 1; k <= 12; ++k)
      {
        nodes.push_back((5 * r + k) % n_nodes);
        coefficients.push_back(weight(random));
        sum += coefficients.back();
      }
    for (unsigned int k = 1; k < coefficients.size(); ++k)
      coefficients[k] /= sum;
  }

  struct Scene
  {
    std::vector<double>                    mass;
    std::vector<std::vector<index_type>>   nodes;
    std::vector<std::vector<double>>       coefficients;
    std::vector<unsigned int>              component;
    dealii::Functions::ConstantFunction<2> target{0.25, 2};
    Velocity                               velocity;
  };

  Scene
  make_scene()
  {
    std::mt19937                           random(7);
    std::uniform_real_distribution<double> uniform(0.5, 2.0);
    Scene                                  s;
    for (unsigned int J = 0; J < n_nodes; ++J)
      {
        s.mass.push_back(uniform(random));
        s.velocity.emplace_back();
        s.velocity.back()[0] = uniform(random);
        s.velocity.back()[1] = -uniform(random);
      }
    for (unsigned int r = 0; r < n_rows; ++r)
      {
        std::vector<index_type> n;
        std::vector<double>     c;
        tie_row(r, random, n, c);
        s.nodes.push_back(n);
        s.coefficients.push_back(c);
        s.component.push_back(r % 2);
      }
    return s;
  }

  Constraints
  build(Scene &s)
  {
    Constraints constraints;
    for (unsigned int r = 0; r < n_rows; ++r)
      constraints.add(s.component[r],
                      s.nodes[r],
                      s.coefficients[r],
                      dealii::Point<2>(),
                      r % 4 == 0 ? &s.target : nullptr);
    constraints.initialize(s.mass);
    return constraints;
  }

  Velocity
  corrected(const Constraints &constraints, const Velocity &v)
  {
    Velocity                correction(v.size()), result = v;
    std::vector<index_type> touched;
    constraints.apply(result, 0.0, correction, touched);
    return result;
  }

  /**
   * Largest violation of the rows of @p constraints by @p v, relative to
   * that of the uncorrected velocity. The system's diagonal shift of 1e-10
   * of its mean diagonal (doc/theory.md §8) leaves about that much.
   */
  double
  violation(const Constraints &constraints,
            const Velocity    &v,
            const Velocity    &reference)
  {
    double worst = 0, initial = 0;
    for (unsigned int r = 0; r < constraints.n_constraints(); ++r)
      {
        const auto &row = constraints.row(r);
        double      s   = -constraints.target_value(r, 0.0);
        for (std::size_t k = 0; k < row.node.size(); ++k)
          s += row.coefficient[k] * v[row.node[k]][row.component];
        double s0 = -constraints.target_value(r, 0.0);
        for (std::size_t k = 0; k < row.node.size(); ++k)
          s0 += row.coefficient[k] * reference[row.node[k]][row.component];
        worst   = std::max(worst, std::abs(s));
        initial = std::max(initial, std::abs(s0));
      }
    return worst / initial;
  }

  double
  difference(const Velocity &a, const Velocity &b)
  {
    double worst = 0;
    for (std::size_t J = 0; J < a.size(); ++J)
      worst = std::max(worst, (a[J] - b[J]).norm());
    return worst;
  }

  /**
   * Change rows @p first, first + stride, ... (@p count of them) as a crack
   * would: a node lost, the rest renormalised. The same change in
   * @p s, for a system built from scratch.
   */
  void
  change_rows(Constraints       &constraints,
              Scene             &s,
              const unsigned int first,
              const unsigned int stride,
              const unsigned int count)
  {
    for (unsigned int k = 0; k < count; ++k)
      {
        const unsigned int r = (first + k * stride) % n_rows;
        auto              &n = s.nodes[r];
        auto              &c = s.coefficients[r];
        if (n.size() < 4)
          continue;
        // Drop the last particle node and renormalise the others to 1.
        n.pop_back();
        c.pop_back();
        double sum = 0;
        for (std::size_t j = 1; j < c.size(); ++j)
          sum += c[j];
        for (std::size_t j = 1; j < c.size(); ++j)
          c[j] /= sum;
        // Replace the entries of the particle range [1, n_nodes).
        constraints.replace_entries(r, 0, n_nodes, n, c);
      }
    constraints.refresh();
  }
} // namespace



TEST(VelocityConstraints, ExactBeforeAnyChange)
{
  Scene             s           = make_scene();
  const Constraints constraints = build(s);
  const Velocity    v           = corrected(constraints, s.velocity);
  EXPECT_LT(violation(constraints, v, s.velocity), 1e-9);
  const auto statistics = constraints.solver_statistics();
  EXPECT_EQ(statistics.n_factorizations, 2u);
  EXPECT_EQ(statistics.n_pcg_solves, 0u);
}



TEST(VelocityConstraints, ChangedRowsSolvedWithoutRefactorising)
{
  Scene       s           = make_scene();
  Constraints constraints = build(s);
  change_rows(constraints, s, 3, 37, 6);
  const Velocity v = corrected(constraints, s.velocity);
  EXPECT_LT(violation(constraints, v, s.velocity), 1e-9);
  Scene             fresh_scene = s;
  const Constraints fresh       = build(fresh_scene);
  EXPECT_LT(difference(v, corrected(fresh, s.velocity)), 1e-10);
  const auto statistics = constraints.solver_statistics();
  // Six changed rows: conjugate gradients, no new factorisation.
  EXPECT_EQ(statistics.n_factorizations, 2u);
  EXPECT_GT(statistics.n_pcg_solves, 0u);
  EXPECT_GT(statistics.n_pcg_iterations, statistics.n_pcg_solves);
  std::cout << "  6 changed rows: " << statistics.n_pcg_iterations
            << " iterations in " << statistics.n_pcg_solves << " solves"
            << std::endl;
}



TEST(VelocityConstraints, RefactorisesOnceIterationsHaveCostAFactorisation)
{
  Scene       s           = make_scene();
  Constraints constraints = build(s);
  Velocity    v           = s.velocity;
  for (unsigned int step = 0; step < 60; ++step)
    {
      change_rows(constraints, s, 11 * step, 7, 8);
      v = corrected(constraints, s.velocity);
      ASSERT_LT(violation(constraints, v, s.velocity), 1e-9) << "step " << step;
    }
  Scene             fresh_scene = s;
  const Constraints fresh       = build(fresh_scene);
  EXPECT_LT(difference(v, corrected(fresh, s.velocity)), 1e-10);
  const auto statistics = constraints.solver_statistics();
  EXPECT_GT(statistics.n_factorizations, 2u);
  std::cout << "  60 steps of 8 changed rows: " << statistics.n_factorizations
            << " factorisations, " << statistics.n_pcg_iterations
            << " iterations in " << statistics.n_pcg_solves << " solves"
            << std::endl;
}
