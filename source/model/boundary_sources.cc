#include <spall/coupling/conversion.h>
#include <spall/model/boundary_sources.h>

#include <algorithm>
#include <cmath>
#include <map>

namespace Spall
{
  namespace
  {
    /** Whether a boundary id can carry a condition (not interior, not the
     * coupling interface). */
    bool
    is_condition_id(const unsigned int id)
    {
      return id != EFG::interior_face && id != Coupling::interface_boundary_id;
    }
  } // namespace



  template <int dim>
  ParticleBoundary<dim>::ParticleBoundary(
    const EFG::Subdomain<dim>       &subdomain,
    const Idealization               idealization,
    const unsigned int               offset,
    const Coupling::Conversion<dim> *conversion)
    : subdomain(subdomain)
    , idealization(idealization)
    , offset(offset)
    , conversion(conversion)
    , faces(EFG::boundary_faces(subdomain.particles()))
  {}



  template <int dim>
  std::set<unsigned int>
  ParticleBoundary<dim>::boundary_ids() const
  {
    std::set<unsigned int> ids;
    for (const auto &face : faces)
      if (is_condition_id(face.boundary_id))
        ids.insert(face.boundary_id);
    return ids;
  }



  template <int dim>
  std::vector<Constraints::ConstraintPoint<dim>>
  ParticleBoundary<dim>::constraint_points(
    const std::vector<unsigned int> &ids) const
  {
    std::vector<Constraints::ConstraintPoint<dim>> points;
    std::vector<dealii::Point<dim>>                x;
    for (const auto &face : faces)
      if (std::find(ids.begin(), ids.end(), face.boundary_id) != ids.end())
        {
          points.push_back(
            {face.boundary_id, face.centre, face.normal, {}, {}});
          x.push_back(face.centre);
        }
    const EFG::CSRRows<double> rows = subdomain.shape_values_at(x);
    for (unsigned int r = 0; r < points.size(); ++r)
      for (unsigned int k = rows.start[r]; k < rows.start[r + 1]; ++k)
        {
          points[r].node.push_back(offset + rows.node[k]);
          points[r].coefficient.push_back(rows.coefficient[k]);
        }
    return points;
  }



  template <int dim>
  std::vector<std::pair<index_type, dealii::Tensor<1, dim>>>
  ParticleBoundary<dim>::unit_pressure_load(
    const std::vector<unsigned int> &ids) const
  {
    const auto                         &cloud = subdomain.particles();
    std::vector<dealii::Point<dim>>     x;
    std::vector<dealii::Tensor<1, dim>> weights;
    for (const auto &face : faces)
      if (std::find(ids.begin(), ids.end(), face.boundary_id) != ids.end())
        for (unsigned int k = face.first_point; k < face.end_point; ++k)
          {
            // The particle's energy weight 1 - alpha (its index before the
            // subdomain sorted the particles).
            const double weight =
              conversion ? 1.0 - conversion->particle_fe_weight
                                   [subdomain.original_index()[face.particle]]
                         : 1.0;
            const double scale =
              weight * (idealization == Idealization::axisymmetric
                          ? 2 * M_PI * cloud.face_point[k][0]
                          : 1.0);
            x.push_back(cloud.face_point[k]);
            weights.push_back(scale * cloud.face_weighted_normal[k]);
          }
    const EFG::CSRRows<double> rows = subdomain.shape_values_at(x);
    std::map<index_type, dealii::Tensor<1, dim>> sum;
    for (unsigned int r = 0; r < x.size(); ++r)
      for (unsigned int k = rows.start[r]; k < rows.start[r + 1]; ++k)
        sum[offset + rows.node[k]] -= rows.coefficient[k] * weights[r];
    return {sum.begin(), sum.end()};
  }



  template <int dim>
  MeshBoundary<dim>::MeshBoundary(const FE::Subdomain<dim> &subdomain)
    : subdomain(subdomain)
  {}



  template <int dim>
  std::set<unsigned int>
  MeshBoundary<dim>::boundary_ids() const
  {
    std::set<unsigned int> ids;
    for (const unsigned int id : subdomain.boundary_ids())
      if (is_condition_id(id))
        ids.insert(id);
    return ids;
  }



  template <int dim>
  std::vector<Constraints::ConstraintPoint<dim>>
  MeshBoundary<dim>::constraint_points(
    const std::vector<unsigned int> &ids) const
  {
    std::vector<Constraints::ConstraintPoint<dim>> points;
    for (const unsigned int id : ids)
      for (const auto &node : subdomain.boundary_nodes(id))
        points.push_back({id,
                          subdomain.node_positions()[node.first],
                          node.second,
                          {node.first},
                          {1.0}});
    return points;
  }



  template <int dim>
  std::vector<std::pair<index_type, dealii::Tensor<1, dim>>>
  MeshBoundary<dim>::unit_pressure_load(
    const std::vector<unsigned int> &ids) const
  {
    std::vector<std::pair<index_type, dealii::Tensor<1, dim>>> load;
    for (const auto &entry : subdomain.unit_pressure_load(ids))
      load.emplace_back(entry.first, entry.second);
    return load;
  }



#define INSTANTIATE(dim)                \
  template class ParticleBoundary<dim>; \
  template class MeshBoundary<dim>;
  SPALL_INSTANTIATE(INSTANTIATE)
#undef INSTANTIATE
} // namespace Spall
