#include <spall/efg/lattice_particles.h>

#include <cmath>
#include <functional>
#include <sstream>
#include <stdexcept>

namespace Spall
{
  namespace EFG
  {
    namespace
    {
      /** Gauss points and weights on [0, 1]. */
      void
      gauss_rule(const unsigned int   n,
                 std::vector<double> &points,
                 std::vector<double> &weights)
      {
        if (n == 1)
          {
            points  = {0.5};
            weights = {1.0};
          }
        else if (n == 2)
          {
            const double a = 0.5 / std::sqrt(3.0);
            points         = {0.5 - a, 0.5 + a};
            weights        = {0.5, 0.5};
          }
        else
          throw std::invalid_argument(
            "Face quadrature points must be 1 or 2, not " + std::to_string(n));
      }
    } // namespace



    template <int dim>
    std::array<unsigned int, dim>
    lattice_subdivisions(const dealii::Point<dim> &lower,
                         const dealii::Point<dim> &upper,
                         const double              spacing)
    {
      std::array<unsigned int, dim> n;
      for (unsigned int d = 0; d < dim; ++d)
        {
          const double length = upper[d] - lower[d];
          n[d]                = std::max(1L, std::lround(length / spacing));
        }
      return n;
    }



    namespace
    {
      /**
       * The cells of the lattice of n_cells cells of size h from lower
       * whose centres @p keep accepts (all if it is empty), one particle
       * each. A face between two kept cells is interior; a face on the
       * lattice's bounds or next to a dropped cell is a boundary face with
       * the id face_id(axis, side), side 0 the lower.
       */
      template <int dim>
      ParticleCloud<dim>
      particles_on_lattice(
        const dealii::Point<dim>                                      &lower,
        const dealii::Tensor<1, dim>                                  &h,
        const std::array<unsigned int, dim>                           &n_cells,
        const std::function<bool(const dealii::Point<dim> &)>         &keep,
        const std::function<unsigned int(unsigned int, unsigned int)> &face_id,
        const unsigned int n_face_points)
      {
        std::vector<double> qp, qw;
        gauss_rule(n_face_points, qp, qw);

        std::size_t n_total = 1;
        for (unsigned int d = 0; d < dim; ++d)
          {
            if (!(h[d] > 0) || n_cells[d] == 0)
              throw std::invalid_argument("empty box");
            n_total *= n_cells[d];
          }
        double cell_volume = 1;
        for (unsigned int d = 0; d < dim; ++d)
          cell_volume *= h[d];
        const double spacing = std::pow(cell_volume, 1.0 / dim);

        auto index_of = [&](const std::size_t c) {
          std::array<unsigned int, dim> index;
          std::size_t                   rest = c;
          for (unsigned int d = 0; d < dim; ++d)
            {
              index[d] = rest % n_cells[d];
              rest /= n_cells[d];
            }
          return index;
        };
        auto centre_of = [&](const std::array<unsigned int, dim> &index) {
          dealii::Point<dim> x = lower;
          for (unsigned int d = 0; d < dim; ++d)
            x[d] += (index[d] + 0.5) * h[d];
          return x;
        };
        // Which cells the body keeps: every one of a box.
        std::vector<unsigned char> kept(n_total, 1);
        if (keep)
          for (std::size_t c = 0; c < n_total; ++c)
            kept[c] = keep(centre_of(index_of(c)));
        auto is_kept = [&](std::array<unsigned int, dim> index,
                           const unsigned int            d,
                           const unsigned int            side) {
          if (side == 0 ? index[d] == 0 : index[d] + 1 == n_cells[d])
            return false;
          index[d]      = side == 0 ? index[d] - 1 : index[d] + 1;
          std::size_t c = 0;
          for (unsigned int e = dim; e-- > 0;)
            c = c * n_cells[e] + index[e];
          return kept[c] != 0;
        };

        ParticleCloud<dim> cloud;
        const unsigned int points_per_face =
          (dim == 2 ? 1 : n_face_points) * n_face_points;
        cloud.face_point.reserve(n_total * 2 * dim * points_per_face);

        for (std::size_t c = 0; c < n_total; ++c)
          {
            if (!kept[c])
              continue;
            const std::array<unsigned int, dim> index = index_of(c);
            dealii::Point<dim>                  corner;
            for (unsigned int d = 0; d < dim; ++d)
              corner[d] = lower[d] + index[d] * h[d];
            cloud.add_particle(centre_of(index), cell_volume, spacing);

            for (unsigned int d = 0; d < dim; ++d)
              for (unsigned int side = 0; side < 2; ++side)
                {
                  const unsigned int id =
                    is_kept(index, d, side) ? interior_face : face_id(d, side);
                  // The face spans the two (one in 2D) other axes.
                  const unsigned int a = (d + 1) % dim, b = (d + 2) % dim;
                  const double face_area = (dim == 2 ? h[a] : h[a] * h[b]);
                  const unsigned int nb  = (dim == 2 ? 1 : n_face_points);
                  for (unsigned int i = 0; i < n_face_points; ++i)
                    for (unsigned int j = 0; j < nb; ++j)
                      {
                        dealii::Point<dim> x = corner;
                        x[d] += side * h[d];
                        x[a] += qp[i] * h[a];
                        double w = qw[i];
                        if (dim == 3)
                          {
                            x[b] += qp[j] * h[b];
                            w *= qw[j];
                          }
                        dealii::Tensor<1, dim> n;
                        n[d] = (side == 0 ? -1.0 : 1.0) * w * face_area;
                        cloud.add_face_point(x, n, id);
                      }
                }
          }
        return cloud;
      }
    } // namespace



    template <int dim>
    ParticleCloud<dim>
    particles_in_box(const dealii::Point<dim>            &lower,
                     const dealii::Point<dim>            &upper,
                     const std::array<unsigned int, dim> &n_cells,
                     const unsigned int                   n_face_points)
    {
      dealii::Tensor<1, dim> h;
      std::size_t            n_total = 1;
      for (unsigned int d = 0; d < dim; ++d)
        {
          if (!(upper[d] > lower[d]) || n_cells[d] == 0)
            throw std::invalid_argument("empty box");
          h[d] = (upper[d] - lower[d]) / n_cells[d];
          n_total *= n_cells[d];
        }
      ParticleCloud<dim> cloud = particles_on_lattice<dim>(
        lower,
        h,
        n_cells,
        {},
        [](const unsigned int d, const unsigned int side) {
          return 2 * d + side;
        },
        n_face_points);
      std::ostringstream description;
      description << n_total << " particles on a lattice of ";
      for (unsigned int d = 0; d < dim; ++d)
        description << (d ? " x " : "") << n_cells[d];
      description << " cells in a box";
      cloud.description = description.str();
      return cloud;
    }



    ParticleCloud<3>
    particles_in_cylinder_lattice(const dealii::Point<3> &base_center,
                                  const unsigned int      axis,
                                  const double            radius,
                                  const double            length,
                                  const double            spacing,
                                  const unsigned int      n_face_points)
    {
      if (axis > 2)
        throw std::invalid_argument("the axis must be 0, 1 or 2");
      if (!(radius > 0) || !(length > 0) || !(spacing > 0))
        throw std::invalid_argument(
          "the cylinder needs a positive radius, length and spacing");
      // Lattice points at multiples of the spacing from the base centre:
      // m on either side of the axis, n_axial along it from the base to
      // the top (both included). Round-off of R/h or L/h near an integer
      // counts as that integer.
      const long m = static_cast<long>(std::floor(radius / spacing + 1e-9));
      const long n_axial =
        static_cast<long>(std::floor(length / spacing + 1e-9)) + 1;
      if (m < 1)
        throw std::invalid_argument(
          "the radius is smaller than the particle spacing: no lattice "
          "point besides the axis lies in the cylinder");
      dealii::Point<3>            lower;
      dealii::Tensor<1, 3>        h;
      std::array<unsigned int, 3> n_cells;
      for (unsigned int d = 0; d < 3; ++d)
        {
          h[d] = spacing;
          if (d == axis)
            {
              lower[d]   = base_center[d] - 0.5 * spacing;
              n_cells[d] = n_axial;
            }
          else
            {
              lower[d]   = base_center[d] - (m + 0.5) * spacing;
              n_cells[d] = 2 * m + 1;
            }
        }
      const double     r2    = radius * radius * (1 + 1e-9);
      ParticleCloud<3> cloud = particles_on_lattice<3>(
        lower,
        h,
        n_cells,
        [&](const dealii::Point<3> &x) {
          double s = 0;
          for (unsigned int d = 0; d < 3; ++d)
            if (d != axis)
              s += (x[d] - base_center[d]) * (x[d] - base_center[d]);
          return s <= r2;
        },
        [axis](const unsigned int d, const unsigned int side) {
          return d == axis ? 1 + side : 0u;
        },
        n_face_points);
      std::ostringstream description;
      description << cloud.n_particles()
                  << " particles on the simple-cubic lattice of spacing "
                  << spacing << " m (" << n_axial
                  << " layers) inside a cylinder of radius " << radius
                  << " m and length " << length << " m (staircase cells)";
      cloud.description = description.str();
      return cloud;
    }



#define INSTANTIATE(dim)                                            \
  template ParticleCloud<dim> particles_in_box<dim>(                \
    const dealii::Point<dim> &,                                     \
    const dealii::Point<dim> &,                                     \
    const std::array<unsigned int, dim> &,                          \
    const unsigned int);                                            \
  template std::array<unsigned int, dim> lattice_subdivisions<dim>( \
    const dealii::Point<dim> &, const dealii::Point<dim> &, const double);
    SPALL_INSTANTIATE(INSTANTIATE)
#undef INSTANTIATE
  } // namespace EFG
} // namespace Spall
