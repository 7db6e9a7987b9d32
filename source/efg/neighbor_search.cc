#include <spall/efg/neighbor_search.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace Spall
{
  namespace EFG
  {
    namespace
    {
      /** At most this many bins per node (see the class documentation). */
      constexpr double max_bins_per_node = 8;
    } // namespace



    template <int dim>
    NeighborSearch<dim>::NeighborSearch(
      const std::vector<dealii::Point<dim>> &positions,
      const std::vector<double>             &radii)
      : edge(1)
      , inverse_edge(1)
      , largest_radius(0)
    {
      if (positions.size() != radii.size())
        throw std::invalid_argument(
          "NeighborSearch: " + std::to_string(positions.size()) +
          " positions but " + std::to_string(radii.size()) + " radii.");
      const std::size_t n = positions.size();
      n_bins.fill(1);

      for (std::size_t J = 0; J < n; ++J)
        {
          if (!(radii[J] >= 0 && std::isfinite(radii[J])))
            throw std::invalid_argument(
              "NeighborSearch: the support radius of node " +
              std::to_string(J) + " is negative or not finite.");
          for (unsigned int d = 0; d < dim; ++d)
            if (!std::isfinite(positions[J][d]))
              throw std::invalid_argument(
                "NeighborSearch: node " + std::to_string(J) +
                " has a coordinate that is not finite.");
          largest_radius = std::max(largest_radius, radii[J]);
        }

      if (n == 0)
        {
          bin_start.assign(2, 0);
          return;
        }

      dealii::Point<dim> upper_corner = positions[0];
      lower_corner                    = positions[0];
      for (const auto &p : positions)
        for (unsigned int d = 0; d < dim; ++d)
          {
            lower_corner[d] = std::min(lower_corner[d], p[d]);
            upper_corner[d] = std::max(upper_corner[d], p[d]);
          }

      double max_extent = 0;
      for (unsigned int d = 0; d < dim; ++d)
        max_extent = std::max(max_extent, upper_corner[d] - lower_corner[d]);

      // Edge = r_max, unless that would make too many bins; any edge > 0
      // gives correct queries.
      edge = largest_radius;
      if (!(edge > 0))
        edge = (max_extent > 0 ? max_extent : 1.);
      const double max_bins = max_bins_per_node * static_cast<double>(n) + 1;
      for (;;)
        {
          double total = 1;
          for (unsigned int d = 0; d < dim; ++d)
            total *= std::floor((upper_corner[d] - lower_corner[d]) / edge) + 1;
          if (total <= max_bins)
            break;
          // Enlarge so that the product drops roughly to the limit; the
          // factor 1.01 guarantees progress against the floor().
          edge *= std::max(1.01, std::pow(total / max_bins, 1. / dim));
        }
      inverse_edge = 1. / edge;

      std::size_t n_total_bins = 1;
      for (unsigned int d = 0; d < dim; ++d)
        {
          n_bins[d] = static_cast<unsigned int>(std::floor(
                        (upper_corner[d] - lower_corner[d]) * inverse_edge)) +
                      1;
          n_total_bins *= n_bins[d];
        }

      // Counting sort by bin. Bin indices are clamped because (X - lower) *
      // (1/edge) can round up to n_bins at the upper corner.
      std::vector<std::size_t> bin_of(n);
      bin_start.assign(n_total_bins + 1, 0);
      for (std::size_t J = 0; J < n; ++J)
        {
          std::size_t b = 0;
          for (unsigned int d = dim; d-- > 0;)
            {
              const unsigned int i =
                std::min(static_cast<unsigned int>(
                           (positions[J][d] - lower_corner[d]) * inverse_edge),
                         n_bins[d] - 1);
              b = b * n_bins[d] + i;
            }
          bin_of[J] = b;
          ++bin_start[b + 1];
        }
      for (std::size_t b = 0; b < n_total_bins; ++b)
        bin_start[b + 1] += bin_start[b];

      sorted_positions.resize(n);
      sorted_radii_square.resize(n);
      sorted_index.resize(n);
      std::vector<index_type> next(bin_start.begin(), bin_start.end() - 1);
      for (std::size_t J = 0; J < n; ++J)
        {
          const index_type slot     = next[bin_of[J]]++;
          sorted_positions[slot]    = positions[J];
          sorted_radii_square[slot] = radii[J] * radii[J];
          sorted_index[slot]        = J;
        }
    }



    template <int dim>
    void
    NeighborSearch<dim>::find_covering_nodes(
      const dealii::Point<dim> &x,
      std::vector<index_type>  &result) const
    {
      collect(x, largest_radius, true, result);
    }



    template <int dim>
    void
    NeighborSearch<dim>::find_within(const dealii::Point<dim> &x,
                                     const double              radius,
                                     std::vector<index_type>  &result) const
    {
      collect(x, radius, false, result);
    }



    template <int dim>
    std::size_t
    NeighborSearch<dim>::n_nodes() const
    {
      return sorted_index.size();
    }



    template <int dim>
    double
    NeighborSearch<dim>::max_radius() const
    {
      return largest_radius;
    }



    template <int dim>
    double
    NeighborSearch<dim>::bin_edge() const
    {
      return edge;
    }



    template <int dim>
    void
    NeighborSearch<dim>::collect(const dealii::Point<dim> &x,
                                 const double              search_radius,
                                 const bool                covering,
                                 std::vector<index_type>  &result) const
    {
      result.clear();
      if (sorted_index.empty() || !(search_radius > 0))
        return;

      // Range of bins that the box [x - R, x + R] touches, computed in
      // double and clamped before conversion so that far-away points and
      // huge radii cannot overflow. The box is widened by far more than the
      // round-off of x - R, so that no node that passes the distance test
      // can lie in a bin just outside the range.
      std::array<unsigned int, dim> first, last;
      for (unsigned int d = 0; d < dim; ++d)
        {
          const double reach =
            search_radius + 1e-12 * (search_radius + std::abs(x[d]) +
                                     std::abs(lower_corner[d]));
          const double lo =
            std::floor((x[d] - reach - lower_corner[d]) * inverse_edge);
          const double hi =
            std::floor((x[d] + reach - lower_corner[d]) * inverse_edge);
          const double top = n_bins[d] - 1;
          if (!(hi >= 0 && lo <= top))
            return;
          first[d] = static_cast<unsigned int>(std::max(lo, 0.));
          last[d]  = static_cast<unsigned int>(std::min(hi, top));
        }

      const double search_radius_square = search_radius * search_radius;
      // Odometer over directions 1..dim-1; in direction 0 the bins
      // first[0]..last[0] are one contiguous range of nodes.
      std::array<unsigned int, dim> i = first;
      for (;;)
        {
          std::size_t row = 0;
          for (unsigned int d = dim; d-- > 1;)
            row = row * n_bins[d] + i[d];
          const std::size_t b_first = row * n_bins[0] + first[0];
          const std::size_t b_last  = row * n_bins[0] + last[0];
          for (index_type s = bin_start[b_first]; s < bin_start[b_last + 1];
               ++s)
            {
              const double distance_square =
                (sorted_positions[s] - x).norm_square();
              if (distance_square <
                  (covering ? sorted_radii_square[s] : search_radius_square))
                result.push_back(sorted_index[s]);
            }

          unsigned int d = 1;
          for (; d < dim; ++d)
            {
              if (i[d] < last[d])
                {
                  ++i[d];
                  break;
                }
              i[d] = first[d];
            }
          if (d == dim)
            break;
        }

      std::sort(result.begin(), result.end());
    }



#define INSTANTIATE(dim) template class NeighborSearch<dim>;
    SPALL_INSTANTIATE(INSTANTIATE)
#undef INSTANTIATE
  } // namespace EFG
} // namespace Spall
