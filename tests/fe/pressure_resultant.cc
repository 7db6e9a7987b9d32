// The resultant of a pressure load (issue 15). The boundary conditions
// turn a pressure into the consistent nodal load f_J = -p int N_J n dA
// (x 2 pi r axisymmetric). Since the shape functions of either side are a
// partition of unity and reproduce linear fields, the nodal loads of the
// model built from a scene must satisfy, to round-off:
//   sum_J f_J         = -p int n dA  (p x area on a plane),
//   sum_J f_J . X'_J  = -p int n . x' dA  (x' normal to a cylinder's axis:
//                       -2 p V by the divergence theorem; the end caps
//                       have n . x' = 0),
// on a plane (2D plane strain, 3D), the lateral surface of a cylinder
// (3D, meshed by gmsh) and an axisymmetric surface (the Lamé tube's inner
// radius and its end face), for fe, efg and coupled.
#include <gtest/gtest.h>

#include "../coupling/build_model.h"

#include <cmath>
#include <iostream>

namespace
{
  using namespace Spall;

  /** A scene with unit pressure on @p pressure_ids; geometry lines given. */
  std::string
  scene_text(const int          dim,
             const std::string &idealization,
             const std::string &discretization,
             const std::string &geometry,
             const std::string &zone,
             const std::string &pressure_ids)
  {
    std::ostringstream s;
    s << "set Dimension = " << dim << "\n"
      << (dim == 2 ? "set Two-dimensional model = " + idealization + "\n" : "")
      << "set Discretization = " << discretization << "\n"
      << "subsection Geometry\n"
      << geometry << "end\n"
      << "subsection Coupling\n"
      << zone << "end\n"
      << "subsection Material\n  set Model name = linear elastic\nend\n"
      << "subsection Boundary conditions\n"
      << "  set Pressure boundaries = " << pressure_ids << "\n"
      << "  subsection Pressure\n    set Function expression = 1\n  end\n"
      << "end\n";
    return s.str();
  }

  /** The nodal load of a unit pressure on the model of @p text. */
  template <int dim>
  void
  check_resultant(const std::string            &name,
                  const std::string            &text,
                  const dealii::Tensor<1, dim> &exact,
                  const double                  scale,
                  const bool                    cylinder = false)
  {
    auto  built = SpallTest::build_model<dim>(name, text);
    auto &model = *built.model;
    std::vector<dealii::Tensor<1, dim>> f(model.n_nodes());
    model.boundary_conditions().add_pressure_load(0, f);
    dealii::Tensor<1, dim> sum;
    double                 virial = 0;
    for (unsigned int i = 0; i < model.n_nodes(); ++i)
      {
        sum += f[i];
        // x' = X - (X . e_z) e_z: the distance vector from the z axis.
        for (unsigned int d = 0; d + 1 < dim; ++d)
          virial += f[i][d] * model.node_positions()[i][d];
      }
    const double error = (sum - exact).norm() / scale;
    std::cout << name << ": sum f = " << sum << ", exact " << exact
              << ", error " << error << " of p x area";
    // Round-off: a few hundred face points, each with weights and normals
    // to 1e-16 relative; the 1e-12 of the issue.
    EXPECT_LT(error, 1e-12);
    if (cylinder)
      {
        const double V       = model.total_volume();
        const double v_error = std::abs(virial + 2 * V) / (2 * V);
        std::cout << "; sum f . x' = " << virial << ", -2 p V = " << -2 * V
                  << ", error " << v_error;
        // MLS reproduces x to about 1e-13 of the coordinates; the FE side
        // exactly. 1e-11 leaves a factor of 10 over the particles'.
        EXPECT_LT(v_error, 1e-11);
      }
    std::cout << "\n";
  }

  const std::string box_2d =
    "  set Region = box\n  set Particle spacing = 0.01\n"
    "  subsection Box\n    set Lower corner = 0, 0\n"
    "    set Upper corner = 0.16, 0.04\n  end\n";
  const std::string zone_2d = "  set Zone lower corner = 0.04, -1\n"
                              "  set Zone upper corner = 0.12, 1\n";
  const std::string annulus =
    "  set Region = box\n  set Particle spacing = 0.005\n"
    "  subsection Box\n    set Lower corner = 0.1, 0\n"
    "    set Upper corner = 0.2, 0.02\n  end\n";
  const std::string zone_annulus = "  set Zone lower corner = 0, -1\n"
                                   "  set Zone upper corner = 0.14, 1\n";
} // namespace



class PressureResultant : public ::testing::TestWithParam<std::string>
{};

TEST_P(PressureResultant, PlaneStrain)
{
  // Faces x = 0.16 (id 1) and y = 0.04 (id 3), per unit thickness; the
  // coupled zone reaches y = 0.04, so both sides carry part of id 3.
  dealii::Tensor<1, 2> exact;
  exact[0] = -0.04;
  exact[1] = -0.16;
  check_resultant<2>(
    "pressure-plane-" + GetParam(),
    scene_text(2, "plane strain", GetParam(), box_2d, zone_2d, "1, 3"),
    exact,
    exact.norm());
}

TEST_P(PressureResultant, Box3D)
{
  const std::string box  = "  set Region = box\n  set Particle spacing = 0.01\n"
                           "  subsection Box\n    set Lower corner = 0, 0, 0\n"
                           "    set Upper corner = 0.12, 0.03, 0.03\n  end\n";
  const std::string zone = "  set Zone lower corner = 0.03, -1, -1\n"
                           "  set Zone upper corner = 0.09, 1, 1\n";
  dealii::Tensor<1, 3> exact;
  exact[0] = -0.03 * 0.03;
  exact[2] = -0.12 * 0.03;
  check_resultant<3>("pressure-box-" + GetParam(),
                     scene_text(3, "", GetParam(), box, zone, "1, 5"),
                     exact,
                     exact.norm());
}

TEST_P(PressureResultant, CylinderLateralSurface)
{
  // The polygonal lateral surface (id 1) of a cylinder of hexahedra from
  // gmsh (tests/fe/data/cylinder.geo): closed around the axis, so sum f =
  // 0 against its size p x 2 pi R L. The coupled zone x > 0.03 reaches the
  // surface, so the band's faces are loaded from both sides.
  const std::string cylinder = "  set Region = mesh\n  subsection Mesh\n"
                               "    set File name = " +
                               SpallTest::source_dir() +
                               "/tests/fe/data/cylinder.geo\n  end\n"
                               "end\nsubsection EFG\n  set Dilation = 2.5\n";
  const std::string zone = "  set Zone lower corner = 0.03, -1, -1\n"
                           "  set Zone upper corner = 1, 1, 1\n";
  check_resultant<3>("pressure-cylinder-" + GetParam(),
                     scene_text(3, "", GetParam(), cylinder, zone, "1"),
                     dealii::Tensor<1, 3>(),
                     2 * M_PI * 0.1 * 0.1,
                     true);
}

TEST_P(PressureResultant, Axisymmetric)
{
  // The Lamé tube: inner surface r = a (id 0, area 2 pi a L, pushed
  // outwards) and end face z = 0.02 (id 3, area pi (b^2 - a^2)).
  dealii::Tensor<1, 2> exact;
  exact[0] = 2 * M_PI * 0.1 * 0.02;
  exact[1] = -M_PI * (0.2 * 0.2 - 0.1 * 0.1);
  check_resultant<2>(
    "pressure-axisymmetric-" + GetParam(),
    scene_text(2, "axisymmetric", GetParam(), annulus, zone_annulus, "0, 3"),
    exact,
    exact.norm());
}

INSTANTIATE_TEST_SUITE_P(Discretizations,
                         PressureResultant,
                         ::testing::Values("fe", "efg", "coupled"));
