#ifndef spall_coupling_ties_h
#define spall_coupling_ties_h

#include <spall/constraints/velocity_constraints.h>
#include <spall/coupling/conversion.h>
#include <spall/efg/subdomain.h>
#include <spall/fe/subdomain.h>

namespace Spall
{
  namespace Coupling
  {
    /**
     * Add the bridging-domain compatibility of the two sides at the
     * coupling points y of @p conversion (the particle-cell face points
     * where the energy weight jumps) to @p constraints, each component:
     * sum_k N_k(y) v_k - sum_J N_J(y) v_J = 0, with the FE nodes k of
     * @p fe numbered from 0 and the particles J of @p particles from
     * @p particle_offset. Each row sums to zero (both sides are partitions
     * of unity), so the ties conserve linear momentum. Returns the number
     * of constraints added; throws InputError ("Coupling/Overlap width") if
     * a coupling point lies outside either side.
     */
    template <int dim>
    unsigned int add_ties(const Conversion<dim>     &conversion,
                          const FE::Subdomain<dim>  &fe,
                          const EFG::Subdomain<dim> &particles,
                          const unsigned int         particle_offset,
                          Constraints::VelocityConstraints<dim> &constraints);
  } // namespace Coupling
} // namespace Spall

#endif
