#ifndef spall_model_boundary_sources_h
#define spall_model_boundary_sources_h

#include <spall/base/idealization.h>
#include <spall/constraints/boundary_conditions.h>
#include <spall/coupling/conversion.h>
#include <spall/efg/particle_cloud.h>
#include <spall/efg/subdomain.h>
#include <spall/fe/subdomain.h>

#include <set>
#include <vector>

namespace Spall
{
  /**
   * The boundary of the particles as the boundary conditions see it: the
   * face centres of the particle cells, with MLS rows over the particles
   * (node indices offset by @p offset into the model's node set). In a
   * coupled model (@p conversion not null) a pressure on a face of the
   * overlap band is shared by the weights: the particles carry 1 - alpha
   * of it, the FE cells alpha (FE::Subdomain::unit_pressure_load), so that
   * the band is not loaded twice.
   */
  template <int dim>
  class ParticleBoundary : public Constraints::BoundarySource<dim>
  {
  public:
    ParticleBoundary(const EFG::Subdomain<dim>       &subdomain,
                     const Idealization               idealization,
                     const unsigned int               offset,
                     const Coupling::Conversion<dim> *conversion = nullptr);

    std::set<unsigned int> boundary_ids() const override;

    std::vector<Constraints::ConstraintPoint<dim>>
    constraint_points(const std::vector<unsigned int> &ids) const override;

    std::vector<std::pair<index_type, dealii::Tensor<1, dim>>>
    unit_pressure_load(const std::vector<unsigned int> &ids) const override;

  private:
    const EFG::Subdomain<dim>                &subdomain;
    const Idealization                        idealization;
    const unsigned int                        offset;
    const Coupling::Conversion<dim>          *conversion;
    const std::vector<EFG::BoundaryFace<dim>> faces;
  };



  /** The boundary of the FE mesh: its vertices, one node each. */
  template <int dim>
  class MeshBoundary : public Constraints::BoundarySource<dim>
  {
  public:
    explicit MeshBoundary(const FE::Subdomain<dim> &subdomain);

    std::set<unsigned int> boundary_ids() const override;

    std::vector<Constraints::ConstraintPoint<dim>>
    constraint_points(const std::vector<unsigned int> &ids) const override;

    std::vector<std::pair<index_type, dealii::Tensor<1, dim>>>
    unit_pressure_load(const std::vector<unsigned int> &ids) const override;

  private:
    const FE::Subdomain<dim> &subdomain;
  };
} // namespace Spall

#endif
