#include <spall/efg/lattice_particles.h>

#include <cmath>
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



    template <int dim>
    ParticleCloud<dim>
    particles_in_box(const dealii::Point<dim>            &lower,
                     const dealii::Point<dim>            &upper,
                     const std::array<unsigned int, dim> &n_cells,
                     const unsigned int                   n_face_points)
    {
      std::vector<double> qp, qw;
      gauss_rule(n_face_points, qp, qw);

      dealii::Tensor<1, dim> h;
      std::size_t            n_total = 1;
      for (unsigned int d = 0; d < dim; ++d)
        {
          if (!(upper[d] > lower[d]) || n_cells[d] == 0)
            throw std::invalid_argument("empty box");
          h[d] = (upper[d] - lower[d]) / n_cells[d];
          n_total *= n_cells[d];
        }
      double cell_volume = 1;
      for (unsigned int d = 0; d < dim; ++d)
        cell_volume *= h[d];
      const double spacing = std::pow(cell_volume, 1.0 / dim);

      ParticleCloud<dim> cloud;
      cloud.position.reserve(n_total);
      const unsigned int points_per_face =
        (dim == 2 ? 1 : n_face_points) * n_face_points;
      cloud.face_point.reserve(n_total * 2 * dim * points_per_face);

      std::array<unsigned int, dim> index{};
      for (std::size_t c = 0; c < n_total; ++c)
        {
          std::size_t rest = c;
          for (unsigned int d = 0; d < dim; ++d)
            {
              index[d] = rest % n_cells[d];
              rest /= n_cells[d];
            }
          dealii::Point<dim> corner;
          for (unsigned int d = 0; d < dim; ++d)
            corner[d] = lower[d] + index[d] * h[d];
          dealii::Point<dim> centre = corner;
          for (unsigned int d = 0; d < dim; ++d)
            centre[d] += 0.5 * h[d];
          cloud.add_particle(centre, cell_volume, spacing);

          for (unsigned int d = 0; d < dim; ++d)
            for (unsigned int side = 0; side < 2; ++side)
              {
                const bool on_boundary =
                  (side == 0 ? index[d] == 0 : index[d] + 1 == n_cells[d]);
                const unsigned int id =
                  on_boundary ? 2 * d + side : interior_face;
                // The face spans the two (one in 2D) other axes.
                const unsigned int a = (d + 1) % dim, b = (d + 2) % dim;
                const double       face_area = (dim == 2 ? h[a] : h[a] * h[b]);
                const unsigned int nb        = (dim == 2 ? 1 : n_face_points);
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
      std::ostringstream description;
      description << n_total << " particles on a lattice of ";
      for (unsigned int d = 0; d < dim; ++d)
        description << (d ? " x " : "") << n_cells[d];
      description << " cells in a box";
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
