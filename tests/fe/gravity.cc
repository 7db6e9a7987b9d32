// Gravity (issue 15). The body force is m_J g on every node, so the load
// that the supports must carry is g sum_J m_J, which must equal rho g V:
// checked exactly on the model built from a scene (2D plane strain,
// axisymmetric, 3D; fe, efg, coupled, where the band's two weights must
// add to one). Then a column under its own weight, brought to rest by
// dynamic relaxation: the Lamé tube's section (r, z) in [0.1, 0.2] x
// [0, 0.02] with symmetry planes r = a, r = b and z = 0 (uniaxial strain,
// the plane z = 0 the support) and gravity along -z, whose exact state is
//   sigma_zz(z) = -rho g (H - z)
// so the support carries -sigma_zz(0) x area = rho g V. Checked at four
// heights, plane strain and axisymmetric, fe and efg.
#include <gtest/gtest.h>

#include "../coupling/build_model.h"

#include <cmath>
#include <iostream>

namespace
{
  const double rho = 2440, g = 9.81;

  std::string
  scene_text(const int          dim,
             const std::string &idealization,
             const std::string &discretization)
  {
    std::ostringstream s;
    s << "set Dimension = " << dim << "\n"
      << (dim == 2 ? "set Two-dimensional model = " + idealization + "\n" : "")
      << "set Discretization = " << discretization << "\n"
      << "subsection Geometry\n  set Region = box\n"
      << "  set Particle spacing = 0.005\n  subsection Box\n"
      << (dim == 2 ? "    set Lower corner = 0.1, 0\n"
                     "    set Upper corner = 0.2, 0.02\n"
                   : "    set Lower corner = 0.1, 0, 0\n"
                     "    set Upper corner = 0.2, 0.02, 0.02\n")
      << "  end\nend\n"
      << "subsection Coupling\n  set Zone lower corner = 0, -1, -1\n"
      << "  set Zone upper corner = 0.14, 1, 1\nend\n"
      << "subsection Material\n  set Model name = linear elastic\n"
      << "  subsection Linear elastic\n    set Density = " << rho << "\n"
      << "  end\nend\n";
    return s.str();
  }

  template <int dim>
  void
  check_mass(const std::string &idealization, const std::string &discretization)
  {
    const std::string name = "gravity-mass-" + std::to_string(dim) +
                             idealization + "-" + discretization;
    auto built = SpallTest::build_model<dim>(
      name, scene_text(dim, idealization, discretization));
    double mass = 0;
    for (const double m : built.model->mass())
      mass += m;
    const double V = dim == 3 ? 0.1 * 0.02 * 0.02
                     : idealization == "axisymmetric"
                       ? M_PI * (0.2 * 0.2 - 0.1 * 0.1) * 0.02
                       : 0.1 * 0.02;
    std::cout << name << ": g sum m = " << g * mass
              << " N, rho g V = " << rho * g * V << " N, error "
              << mass / (rho * V) - 1 << "\n";
    // Gauss points integrate the FE mass exactly and the particle volumes
    // are cell volumes: round-off over a few hundred nodes.
    EXPECT_LT(std::abs(mass / (rho * V) - 1), 1e-12);
  }

  /**
   * The column at particle spacing @p h; the probes next to the support
   * and the free surface (z = 0.0025, 0.0175) within @p edge, the two
   * between them within @p inside, of rho g H.
   */
  void
  check_column(const std::string &idealization,
               const std::string &discretization,
               const double       h,
               const double       inside,
               const double       edge)
  {
    const double      H = 0.02, z[] = {0.0025, 0.0075, 0.0125, 0.0175};
    Spall::RunResult  result;
    const std::string dir = SpallTest::run_scene(
      "lame-cylinder-axisymmetric.prm",
      "gravity-column-" + discretization + "-" + idealization.substr(0, 5),
      {"Two-dimensional model=" + idealization,
       "Discretization=" + discretization,
       "Geometry/Particle spacing=" + std::to_string(h),
       "Boundary conditions/Pressure boundaries=",
       "Boundary conditions/Symmetry boundaries=0, 1, 2",
       "Effects/Gravity=true",
       "Effects/Gravity acceleration=0, -9.81, 0",
       "Output/Probe points=0.1525, 0.0025; 0.1525, 0.0075; 0.1525, 0.0125; "
       "0.1525, 0.0175"},
      &result);
    ASSERT_EQ(result.status, "completed") << result.message;
    const auto probes = SpallTest::read_csv(dir + "/probes.csv");
    for (unsigned int i = 0; i < 4; ++i)
      {
        const double exact = -rho * g * (H - z[i]);
        const double s     = probes.at("p" + std::to_string(i) + "_syy").back();
        std::cout << discretization << " " << idealization << " z = " << z[i]
                  << ": sigma_zz " << s << " Pa, exact " << exact << ", error "
                  << (s - exact) / (rho * g * H) << " rho g H\n";
        EXPECT_LT(std::abs(s - exact),
                  (i == 0 || i == 3 ? edge : inside) * rho * g * H);
      }
  }
} // namespace



TEST(Gravity, TotalLoad)
{
  for (const std::string d : {"fe", "efg", "coupled"})
    {
      check_mass<2>("plane strain", d);
      check_mass<2>("axisymmetric", d);
      check_mass<3>("", d);
    }
}

TEST(Gravity, ColumnFiniteElements)
{
  // The exact state is linear in z, which Q1 reproduces: what is left is
  // the dynamic relaxation's residual motion (measured 3e-8 of rho g H).
  check_column("plane strain", "fe", 0.005, 1e-6, 1e-6);
  check_column("axisymmetric", "fe", 0.005, 1e-6, 1e-6);
}

TEST(Gravity, ColumnParticles)
{
  // Nodal integration leaves a boundary layer two particle rows deep at
  // the support and the free surface (measured 1.9 % of rho g H at h =
  // 2.5 mm, 6 % at 5 mm, where it covers the whole column); inside it the
  // linear state is exact (5e-6 measured).
  check_column("plane strain", "efg", 0.0025, 1e-4, 0.03);
  check_column("axisymmetric", "efg", 0.0025, 1e-4, 0.03);
}
