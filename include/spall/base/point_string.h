#ifndef spall_base_point_string_h
#define spall_base_point_string_h

#include <deal.II/base/point.h>

#include <string>

namespace Spall
{
  /**
   * "(x, y[, z])" of the first @p n coordinates at @p x, with six
   * significant digits: how every message of Spall names a place.
   */
  std::string point_string(const double *x, const unsigned int n);

  /** "(x, y[, z])" of @p x, six significant digits. */
  template <int dim>
  std::string
  point_string(const dealii::Point<dim> &x)
  {
    double coordinates[dim];
    for (unsigned int d = 0; d < dim; ++d)
      coordinates[d] = x[d];
    return point_string(coordinates, dim);
  }
} // namespace Spall

#endif
