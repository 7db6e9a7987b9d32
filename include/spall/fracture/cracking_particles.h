#ifndef spall_fracture_cracking_particles_h
#define spall_fracture_cracking_particles_h

#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/point.h>
#include <deal.II/base/tensor.h>

#include <spall/base/config.h>
#include <spall/base/idealization.h>
#include <spall/efg/subdomain.h>

#include <array>
#include <vector>

namespace Spall
{
  namespace Checkpoint
  {
    class Archive;
  }

  /**
   * Discrete fracture of the particles (doc/theory.md §14): the cracking
   * particles method with the visibility criterion, and the release of
   * particles deformed beyond what a Lagrangian kernel can follow.
   */
  namespace Fracture
  {
    /** Parameters of subsection "Fracture" (read with Effects/Cracking). */
    struct Parameters
    {
      /** Damage at which a particle cracks. */
      double critical_damage = 0.95;
      /** Half-length (2D) or radius (3D) of a crack, in particle spacings. */
      double crack_radius = 1.0;
      /** Volume ratio det F below which a particle is released. */
      double min_volume_ratio = 0.3;
      /** Volume ratio det F above which a particle is released. */
      double max_volume_ratio = 3.0;
      /** Largest principal Green-Lagrange strain before release. */
      double max_principal_strain = 1.0;

      static void declare_parameters(dealii::ParameterHandler &prm);
      void        parse_parameters(dealii::ParameterHandler &prm);
    };

    /**
     * A crack through a particle in the reference configuration: the
     * segment (2D) or disk (3D) of radius @c radius around @c centre
     * normal to @c normal.
     */
    template <int dim>
    struct Crack
    {
      dealii::Point<dim>     centre;
      dealii::Tensor<1, dim> normal;
      double                 radius;
      /** The cracked particle (Subdomain numbering). */
      unsigned int particle;
      /** When it formed. Units: s. */
      double time;
    };

    /**
     * The cracks of an EFG subdomain and the released particles.
     *
     * After each force call, update() (1) releases the particles whose
     * deformation left the limits of Parameters (EFG::Subdomain flags
     * them before the material sees them): each becomes a free mass point
     * that keeps its momentum, carries no stress and is no longer part of
     * any other particle's approximation, as elements are eroded in
     * explicit FE codes; (2) cracks every particle whose damage reached the
     * critical value: a crack through it normal to the direction of its
     * largest principal stretch (the eigenvector of C = F^T F; in 2D the
     * in-plane one), which hides from each other the nodes and points on
     * its two sides (visibility criterion); (3) rebuilds, locally, the
     * shape functions of every particle whose neighbourhood changed.
     *
     * Visibility: node J is hidden from a point x when the segment from
     * X_J to x crosses a crack. The cracked particle itself, and points on
     * the crack's plane, count as lying on its positive side, so that the
     * crack separates the particle's cell: its own node stays on one side
     * and the other half of the cell is described by the nodes beyond.
     */
    template <int dim>
    class CrackingParticles
    {
    public:
      /**
       * Fracture of @p particles (set up with enable_fracture()), whose
       * material k stores the damage as state variable @p damage_slot[k]
       * (-1: it has none, and its particles do not crack;
       * Material::Library::slots("damage")).
       */
      CrackingParticles(const Parameters       &parameters,
                        EFG::Subdomain<dim>    &particles,
                        const std::vector<int> &damage_slot);

      /**
       * Release, crack and rebuild after the force call at time @p t.
       * Returns the particles whose shape functions changed (ascending).
       */
      std::vector<unsigned int> update(const double t);

      /**
       * Crack particle @p i with the unit normal @p normal at time @p t
       * (update() does this for the damaged particles; tests and
       * pre-cracked scenes call it directly). The rows change at the next
       * update().
       */
      void add_crack(const unsigned int            i,
                     const dealii::Tensor<1, dim> &normal,
                     const double                  t);

      /**
       * The cracks and what update() keeps between calls into or from
       * @p archive (Checkpoint::Archive).
       */
      void checkpoint(Checkpoint::Archive &archive);

      /** Whether node @p J is seen from @p x (reference configuration). */
      bool visible(const index_type J, const dealii::Point<dim> &x) const;

      /** The visibility as the subdomain's callback. */
      typename EFG::Subdomain<dim>::Visibility visibility() const;

      const std::vector<Crack<dim>> &
      cracks() const
      {
        return crack_list;
      }

      /** Whether particle @p i has cracked. */
      bool
      is_cracked(const unsigned int i) const
      {
        return cracked[i];
      }

      /** Number of released particles. */
      /** The particles the last update() released (ascending). */
      const std::vector<unsigned int> &
      released_by_last_update() const
      {
        return newly_released;
      }

      unsigned int
      n_released() const
      {
        return particles.n_released();
      }

    private:
      /**
       * The unit eigenvector of C = F^T F of particle @p i with the largest
       * eigenvalue (in 2D of its in-plane part): the reference direction
       * that has stretched most, normal to the crack.
       */
      dealii::Tensor<1, dim>
      largest_stretch_direction(const unsigned int i) const;

      /** Bin key of the point @p x. */
      /** Bin index of @p x along each axis, clamped to the grid. */
      std::array<unsigned int, dim> bin_of(const dealii::Point<dim> &x) const;

      const Parameters       parameters;
      EFG::Subdomain<dim>   &particles;
      const std::vector<int> damage_slot;

      std::vector<Crack<dim>> crack_list;
      /** Cracks whose rows update() has rebuilt. */
      unsigned int               n_rebuilt = 0;
      std::vector<unsigned char> cracked;
      std::vector<unsigned int>  newly_released;
      /**
       * Without re-basing: for each particle, the (point, node) pairs of
       * its row that a crack hides (EFG::Subdomain::PointNodePair,
       * ascending), found once, when the crack was new, so that a rebuild
       * tests no crack. Empty for most rows; with re-basing unused (a
       * re-based row's nodes change).
       */
      std::vector<std::vector<typename EFG::Subdomain<dim>::PointNodePair>>
        hidden;
      /**
       * Cracks by bin: a uniform grid of edge bin_edge over the particles'
       * reference bounding box, each crack listed in the bin of its centre.
       * A crack can hide node J from point x only if its centre lies within
       * its radius of the segment from X_J to x, so visible() scans the bins
       * of the segment's bounding box grown by the largest crack radius.
       */
      std::vector<std::vector<unsigned int>> bins;
      dealii::Point<dim>                     grid_origin;
      std::array<unsigned int, dim>          grid_size;
      double                                 bin_edge;
      /** Largest crack radius and particle spacing. Units: m. */
      double largest_radius = 0, largest_spacing = 0;
    };
  } // namespace Fracture
} // namespace Spall

#endif
