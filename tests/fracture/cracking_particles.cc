// Cracking particles (issue 9): the visibility criterion and the local
// rebuild of the shape functions, on a 2D lattice (10 x 10 cells of 0.1 m).
// - A crack through the column of particles at x = 0.45 (normal e_x, the
//   cracks of adjacent particles joining): every row still sums to one and
//   every gradient row to zero (a rigid motion is strain free); no row of
//   a cell on one side keeps a node of the other.
// - Separation: a jump of the nodal displacement across the crack strains
//   only the cracked particles, each by exactly the jump over its cell
//   width (before the crack, the same field strains its neighbours too).
// - A released particle drops out of every other row, its own row is
//   itself, and the partition of unity holds.
// - The contact points' shape values see the crack as the rows do.
#include <deal.II/base/parameter_handler.h>

#include <gtest/gtest.h>

#include <spall/base/effects.h>
#include <spall/efg/lattice_particles.h>
#include <spall/efg/subdomain.h>
#include <spall/fracture/cracking_particles.h>
#include <spall/material/interface.h>

#include <cmath>
#include <memory>
#include <random>

namespace
{
  using namespace Spall;

  constexpr double h     = 0.1;
  constexpr double x_cut = 0.45;
  constexpr double jump  = 1e-4;

  std::unique_ptr<Material::Interface>
  elastic()
  {
    dealii::ParameterHandler prm;
    Material::declare_parameters(prm);
    Effects::declare_parameters(prm);
    prm.parse_input_from_string("subsection Material\n"
                                "  set Model name = linear elastic\n"
                                "  subsection Linear elastic\n"
                                "    set Kinematics = small strain\n"
                                "  end\n"
                                "end\n");
    Effects effects;
    effects.parse_parameters(prm);
    return Material::create_material_model(prm, effects);
  }

  struct Lattice
  {
    std::unique_ptr<Material::Interface>            material = elastic();
    std::unique_ptr<EFG::Subdomain<2>>              particles;
    std::unique_ptr<Fracture::CrackingParticles<2>> fracture;

    Lattice()
    {
      particles = std::make_unique<EFG::Subdomain<2>>(
        EFG::Parameters(),
        Idealization::plane_strain,
        *material,
        EFG::particles_in_box<2>(
          dealii::Point<2>(0, 0), dealii::Point<2>(1, 1), {{10, 10}}, 1));
      particles->enable_fracture();
      particles->setup();
      fracture =
        std::make_unique<Fracture::CrackingParticles<2>>(Fracture::Parameters(),
                                                         *particles,
                                                         std::vector<int>{0});
    }

    const dealii::Point<2> &
    X(const unsigned int i) const
    {
      return particles->particles().position[i];
    }

    /** Crack the column at x = 0.45. */
    void
    cut()
    {
      for (unsigned int i = 0; i < particles->n_particles(); ++i)
        if (std::abs(X(i)[0] - x_cut) < 1e-9)
          fracture->add_crack(i, dealii::Tensor<1, 2>({1., 0.}), 0.);
      fracture->update(0);
    }

    /**
     * Add the step field (jump for the nodes at x >= 0.45) to the nodal
     * displacements; return the largest change of F of the particles left
     * or right of the column (with fracture, F is accumulated from the
     * increments: theory §16), and the change of F_xx of the cracked ones
     * in @p opening.
     */
    double
    strain_off_the_crack(std::vector<double> *opening = nullptr)
    {
      auto                                &p      = *particles;
      const std::vector<Material::Tensor2> before = p.deformation_gradient();
      EFG::Subdomain<2>::Vector            f;
      for (unsigned int i = 0; i < p.n_particles(); ++i)
        if (X(i)[0] > x_cut - 1e-9)
          p.displacement[i][0] += jump;
      p.compute_forces(0, f);
      double worst = 0;
      for (unsigned int i = 0; i < p.n_particles(); ++i)
        {
          const auto dF = p.deformation_gradient()[i] - before[i];
          if (std::abs(X(i)[0] - x_cut) > 1e-9)
            worst = std::max(worst, dF.norm());
          else if (opening)
            opening->push_back(dF[0][0]);
        }
      return worst;
    }
  };

  /** Row sums of values and gradients: max |sum N - 1|, max |sum G|. */
  std::pair<double, double>
  partition_of_unity(EFG::Subdomain<2> &p)
  {
    // A unit translation added to the nodal displacements: the physical
    // displacement moves by it, and F does not change.
    const auto                           before_u = p.physical_displacement();
    const std::vector<Material::Tensor2> before_F = p.deformation_gradient();
    EFG::Subdomain<2>::Vector            f;
    for (auto &ui : p.displacement)
      ui[0] += 1;
    double     value_error = 0, gradient_error = 0;
    const auto after_u = p.physical_displacement();
    for (unsigned int i = 0; i < p.n_particles(); ++i)
      value_error = std::max(value_error,
                             std::abs(after_u[i][0] - before_u[i][0] - 1) +
                               std::abs(after_u[i][1] - before_u[i][1]));
    p.compute_forces(0, f);
    for (unsigned int i = 0; i < p.n_particles(); ++i)
      gradient_error =
        std::max(gradient_error,
                 (p.deformation_gradient()[i] - before_F[i]).norm());
    return {value_error, gradient_error};
  }
} // namespace



TEST(CrackingParticles, CrackSeparatesTheTwoSides)
{
  Lattice      lattice;
  const double before = lattice.strain_off_the_crack();
  std::cout << "step field before the crack: max |dF| off the column = "
            << before << "\n";
  EXPECT_GT(before, 0.05 * jump / h) << "the control must strain";

  lattice.cut();
  EXPECT_EQ(lattice.fracture->cracks().size(), 10u);
  const auto [value_error, gradient_error] =
    partition_of_unity(*lattice.particles);
  EXPECT_LT(value_error, 1e-12);
  EXPECT_LT(gradient_error, 1e-12);

  std::vector<double> opening;
  const double        after = lattice.strain_off_the_crack(&opening);
  std::cout << "after: max |dF| off the column = " << after << "\n";
  EXPECT_LT(after, 1e-9 * jump / h);
  // The cracked particles carry the opening: d u_x / dx = jump / h.
  ASSERT_EQ(opening.size(), 10u);
  for (const double e : opening)
    EXPECT_NEAR(e, jump / h, 1e-9 * jump / h);
}



TEST(CrackingParticles, VisibilityFollowsTheCrack)
{
  Lattice lattice;
  lattice.cut();
  const auto &f = *lattice.fracture;
  // Across the column: hidden within the crack, seen around its ends
  // (there are none here: the crack spans the lattice) and on one side.
  for (unsigned int J = 0; J < lattice.particles->n_particles(); ++J)
    {
      const auto &XJ = lattice.X(J);
      for (const double x : {0.3, 0.42, 0.48, 0.6})
        {
          const dealii::Point<2> p(x, 0.55);
          const bool same_side = (XJ[0] >= x_cut - 1e-9) == (x >= x_cut);
          if (XJ.distance(p) < 0.3)
            EXPECT_EQ(f.visible(J, p), same_side)
              << "node at " << XJ << ", point " << p;
        }
    }
  // The contact points' rows: a point left of the crack has no node right.
  const auto rows =
    lattice.particles->shape_values_at({dealii::Point<2>(0.43, 0.5),
                                        dealii::Point<2>(0.47, 0.5)},
                                       {0, 0},
                                       f.visibility());
  for (unsigned int r = 0; r < 2; ++r)
    {
      double sum = 0;
      for (unsigned int k = rows.start[r]; k < rows.start[r + 1]; ++k)
        {
          sum += rows.coefficient[k];
          const bool right = lattice.X(rows.node[k])[0] > x_cut - 1e-9;
          EXPECT_EQ(right, r == 1);
        }
      EXPECT_NEAR(sum, 1, 1e-12);
    }
}



TEST(CrackingParticles, ReleasedParticleLeavesEveryRow)
{
  Lattice      lattice;
  auto        &p = *lattice.particles;
  unsigned int J = 0;
  for (unsigned int i = 0; i < p.n_particles(); ++i)
    if (lattice.X(i).distance(dealii::Point<2>(0.25, 0.55)) < 1e-9)
      J = i;
  const auto rows = p.release({J});
  EXPECT_GT(rows.size(), 8u);
  p.rebuild_rows(rows, lattice.fracture->visibility());
  EXPECT_TRUE(p.is_released(J));
  EXPECT_EQ(p.n_released(), 1u);

  // J moves alone: its physical displacement is its nodal value, and no
  // other particle's displacement depends on it.
  p.displacement.assign(p.n_particles(), dealii::Tensor<1, 2>());
  p.displacement[J][1] = 1;
  const auto w         = p.physical_displacement();
  for (unsigned int i = 0; i < p.n_particles(); ++i)
    EXPECT_NEAR(w[i][1], i == J ? 1.0 : 0.0, 1e-14) << i;
  const auto [value_error, gradient_error] = partition_of_unity(p);
  EXPECT_LT(value_error, 1e-12);
  EXPECT_LT(gradient_error, 1e-12);
}



namespace
{
  /** A lattice of n^dim particles of spacing h, set up for fracture. */
  template <int dim>
  std::unique_ptr<EFG::Subdomain<dim>>
  cracking_lattice(const Material::Interface &material, const unsigned int n)
  {
    std::array<unsigned, dim> cells;
    cells.fill(n);
    dealii::Point<dim> upper;
    for (unsigned int d = 0; d < dim; ++d)
      upper[d] = n * h;
    auto particles = std::make_unique<EFG::Subdomain<dim>>(
      EFG::Parameters(),
      dim == 3 ? Idealization::three_dimensional : Idealization::plane_strain,
      material,
      EFG::particles_in_box<dim>(dealii::Point<dim>(), upper, cells, 1));
    particles->enable_fracture();
    particles->setup();
    return particles;
  }



  /**
   * The binned visibility query against a scan of every crack: random
   * cracks through a third of a lattice of n^dim particles, random nodes
   * and points near them.
   */
  template <int dim>
  void
  check_visibility_against_every_crack(const unsigned int n)
  {
    auto                 material  = elastic();
    auto                 lattice   = cracking_lattice<dim>(*material, n);
    EFG::Subdomain<dim> &particles = *lattice;
    Fracture::CrackingParticles<dim>       fracture(Fracture::Parameters(),
                                              particles,
                                              std::vector<int>{0});
    std::mt19937                           random(11);
    std::uniform_real_distribution<double> unit(-1, 1);
    const unsigned int                     N = particles.n_particles();
    for (unsigned int i = 0; i < N; i += 3)
      {
        dealii::Tensor<1, dim> normal;
        for (unsigned int d = 0; d < dim; ++d)
          normal[d] = unit(random);
        if (normal.norm() > 0.1)
          fracture.add_crack(i, normal, 0.);
      }
    const auto  &X        = particles.particles().position;
    const auto  &cracks   = fracture.cracks();
    unsigned int n_hidden = 0, n_pairs = 0;
    for (unsigned int trial = 0; trial < 20000; ++trial)
      {
        const unsigned int J =
          std::uniform_int_distribution<unsigned>(0, N - 1)(random);
        dealii::Point<dim> x = X[J];
        for (unsigned int d = 0; d < dim; ++d)
          x[d] += 2.5 * h * unit(random);
        bool hidden = false;
        for (const auto &crack : cracks)
          {
            const double d_J = (crack.particle == J)
                                 ? 0.0
                                 : (X[J] - crack.centre) * crack.normal;
            const double d_x = (x - crack.centre) * crack.normal;
            if ((d_J >= 0) == (d_x >= 0))
              continue;
            const dealii::Point<dim> p = X[J] + d_J / (d_J - d_x) * (x - X[J]);
            if ((p - crack.centre).norm() <= crack.radius)
              hidden = true;
          }
        ASSERT_EQ(fracture.visible(J, x), !hidden)
          << "node " << J << " at " << X[J] << ", point " << x;
        n_hidden += hidden;
        ++n_pairs;
      }
    // The cases were not all of one kind.
    EXPECT_GT(n_hidden, n_pairs / 10);
    EXPECT_LT(n_hidden, n_pairs - n_pairs / 10);
  }
} // namespace



TEST(CrackingParticles, BinnedVisibilityEqualsAScanOfEveryCrack)
{
  check_visibility_against_every_crack<2>(12);
  check_visibility_against_every_crack<3>(8);
}



namespace
{
  /**
   * Cracks added a few at a time to two identical lattices: one rebuilds
   * only the rows a new crack separates (update()), the other every row
   * after every update. A random displacement then gives the same F and
   * the same physical displacement at every particle: the rows skipped
   * would have been rebuilt to what they were.
   */
  template <int dim>
  void
  check_separated_rows_are_all_that_change(const unsigned int n)
  {
    auto                                                material = elastic();
    std::array<std::unique_ptr<EFG::Subdomain<dim>>, 2> p;
    std::array<std::unique_ptr<Fracture::CrackingParticles<dim>>, 2> f;
    for (unsigned int k = 0; k < 2; ++k)
      {
        p[k] = cracking_lattice<dim>(*material, n);
        f[k] = std::make_unique<Fracture::CrackingParticles<dim>>(
          Fracture::Parameters(), *p[k], std::vector<int>{0});
      }
    const unsigned int        N = p[0]->n_particles();
    std::vector<unsigned int> all(N);
    for (unsigned int i = 0; i < N; ++i)
      all[i] = i;
    std::mt19937                           random(5);
    std::uniform_real_distribution<double> unit(-1, 1);
    unsigned int                           n_cracks = 0;
    for (unsigned int round = 0; round < 12; ++round)
      {
        for (unsigned int c = 0; c < 3; ++c)
          {
            const unsigned int i =
              std::uniform_int_distribution<unsigned>(0, N - 1)(random);
            dealii::Tensor<1, dim> normal;
            for (unsigned int d = 0; d < dim; ++d)
              normal[d] = unit(random);
            if (normal.norm() < 0.1)
              continue;
            for (unsigned int k = 0; k < 2; ++k)
              f[k]->add_crack(i, normal, 0.);
          }
        const auto changed = f[0]->update(0);
        f[1]->update(0);
        p[1]->rebuild_rows(all, f[1]->visibility());
        EXPECT_LT(changed.size(), N);
        n_cracks = f[0]->cracks().size();
      }
    ASSERT_EQ(n_cracks, f[1]->cracks().size());
    EXPECT_GT(n_cracks, 20u);
    typename EFG::Subdomain<dim>::Vector force;
    for (unsigned int i = 0; i < N; ++i)
      {
        dealii::Tensor<1, dim> u;
        for (unsigned int d = 0; d < dim; ++d)
          u[d] = 1e-4 * unit(random);
        for (unsigned int k = 0; k < 2; ++k)
          p[k]->displacement[i] = u;
      }
    for (unsigned int k = 0; k < 2; ++k)
      p[k]->compute_forces(0, force);
    const auto u0      = p[0]->physical_displacement();
    const auto u1      = p[1]->physical_displacement();
    double     worst_F = 0, worst_u = 0;
    for (unsigned int i = 0; i < N; ++i)
      {
        worst_F = std::max(worst_F,
                           (p[0]->deformation_gradient()[i] -
                            p[1]->deformation_gradient()[i])
                             .norm());
        worst_u = std::max(worst_u, (u0[i] - u1[i]).norm());
      }
    EXPECT_LT(worst_F, 1e-15);
    EXPECT_LT(worst_u, 1e-18);
  }
} // namespace



TEST(CrackingParticles, RowsThatNoNewCrackSeparatesStayTheSame)
{
  check_separated_rows_are_all_that_change<2>(14);
  check_separated_rows_are_all_that_change<3>(8);
}
