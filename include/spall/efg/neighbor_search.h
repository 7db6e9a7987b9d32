#ifndef spall_efg_neighbor_search_h
#define spall_efg_neighbor_search_h

#include <deal.II/base/point.h>

#include <spall/base/config.h>

#include <array>
#include <vector>

namespace Spall
{
  namespace EFG
  {
    /**
     * Fixed-radius neighbour queries on a static cloud of nodes with
     * individual support radii, through a uniform cell list (bins).
     *
     * The bins are cubes of edge equal to the largest support radius
     * r_max, the usual choice: a support then overlaps at most 3^dim bins,
     * and at a dilation of about 2 a bin holds about 2^dim nodes, so a
     * covering query tests about 6^dim candidates for (4/3 pi 2^3 = 34 in
     * 3D) hits. If that would make more than 8 bins per node (a sparse or
     * clustered cloud in a large box) the edge is enlarged, so that memory
     * stays O(N); queries then test more candidates but stay correct. The
     * build is O(N) (a counting sort of the nodes by bin, stable, so that
     * each bin lists its nodes in ascending order); the nodes are stored
     * sorted by bin for locality.
     *
     * Radii vary per node, but find_covering_nodes() searches the box of
     * half-width r_max around the point: a few very large supports make
     * all queries slower.
     *
     * The object is immutable after construction: the queries are const,
     * use no mutable scratch, and may be called concurrently from several
     * threads.
     */
    template <int dim>
    class NeighborSearch
    {
    public:
      /**
       * Build the bins for the nodes at @p positions (units: m) with the
       * support radii @p radii (units: m, finite, >= 0). The data are
       * copied. Throws std::invalid_argument if the sizes differ, a radius
       * is negative or not finite, or a coordinate is not finite.
       */
      NeighborSearch(const std::vector<dealii::Point<dim>> &positions,
                     const std::vector<double>             &radii);

      /**
       * All J with |x - X_J| < radii[J] (tested as |x - X_J|^2 <
       * radii[J]^2), i.e. the nodes whose support covers @p x, in
       * ascending order. @p result is overwritten; it allocates only if its
       * capacity is too small.
       */
      void find_covering_nodes(const dealii::Point<dim> &x,
                               std::vector<index_type>  &result) const;

      /**
       * All J with |x - X_J| < @p radius (units: m; tested on squares as
       * above), in ascending order. @p result is overwritten.
       */
      void find_within(const dealii::Point<dim> &x,
                       const double              radius,
                       std::vector<index_type>  &result) const;

      /** Number of nodes. */
      std::size_t n_nodes() const;

      /** Largest support radius r_max. Units: m. */
      double max_radius() const;

      /** Edge of the bins. Units: m. */
      double bin_edge() const;

    private:
      /**
       * The nodes J in the bins that the box of half-width @p search_radius
       * around @p x touches with |x - X_J|^2 < radius^2, where radius is
       * radii[J] if @p covering and @p search_radius otherwise; sorted.
       */
      void collect(const dealii::Point<dim> &x,
                   const double              search_radius,
                   const bool                covering,
                   std::vector<index_type>  &result) const;

      /** Lower corner of the bounding box of the nodes. Units: m. */
      dealii::Point<dim> lower_corner;
      /** Bin edge and its reciprocal. Units: m and 1/m. */
      double edge, inverse_edge;
      /** Number of bins in each direction, >= 1. */
      std::array<unsigned int, dim> n_bins;
      /** Largest support radius. Units: m. */
      double largest_radius;
      /**
       * CSR offsets: the nodes of bin b are entries [bin_start[b],
       * bin_start[b+1]) of the sorted arrays below. Bin (i_0, ..., i_{d-1})
       * is b = i_0 + n_bins[0] (i_1 + n_bins[1] i_2): bins contiguous in
       * direction 0 are contiguous in memory.
       */
      std::vector<index_type> bin_start;
      /** Positions, sorted by bin. Units: m. */
      std::vector<dealii::Point<dim>> sorted_positions;
      /** Squares of the support radii, sorted by bin. Units: m^2. */
      std::vector<double> sorted_radii_square;
      /** Original index of each sorted node. */
      std::vector<index_type> sorted_index;
    };
  } // namespace EFG
} // namespace Spall

#endif
