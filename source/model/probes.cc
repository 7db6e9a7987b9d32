#include <spall/base/input_error.h>
#include <spall/base/point_string.h>
#include <spall/model/probes.h>

namespace Spall
{
  template <int dim>
  Probes<dim>::Probes(const Model<dim>                      &model,
                      const std::vector<dealii::Point<dim>> &points)
    : model(model)
  {
    if (points.empty())
      return;
    if (model.n_ranks() > 1)
      throw InputError("Output/Probe points",
                       "probe points are available on one MPI rank only "
                       "for now; remove them or run without mpirun");
    const FE::Subdomain<dim>              *fe        = model.fe();
    const EFG::Subdomain<dim>             *particles = model.efg();
    typename FE::Subdomain<dim>::PointRows fe_rows;
    if (fe)
      fe_rows = fe->shape_values_at(points);
    for (unsigned int p = 0; p < points.size(); ++p)
      {
        Probe probe;
        if (fe && !fe_rows.row[p].empty())
          {
            probe.row  = fe_rows.row[p];
            probe.cell = fe_rows.cell[p];
          }
        else if (particles && model.in_body(points[p]))
          {
            // Inside a particle's cell, hence inside its support: the
            // shape functions exist unless the dilation is too small.
            const auto rows = particles->shape_values_at({points[p]});
            for (unsigned int k = rows.start[0]; k < rows.start[1]; ++k)
              probe.row.emplace_back(model.n_fe_nodes + rows.node[k],
                                     rows.coefficient[k]);
          }
        else
          {
            const auto &box = model.bounding_box().get_boundary_points();
            throw InputError(
              "Output/Probe points",
              "probe " + std::to_string(p) + " at " + point_string(points[p]) +
                " lies outside the body (in no " +
                (fe && particles ? "FE or particle cell"
                 : fe            ? "FE cell"
                                 : "particle cell") +
                "; the body's bounding box is " + point_string(box.first) +
                " to " + point_string(box.second) +
                ", and a hole in it is outside too); give probe points "
                "inside the body or on its surface");
          }
        probes.push_back(probe);
      }
  }



  template <int dim>
  std::vector<double>
  Probes<dim>::values() const
  {
    const auto         &u         = model.displacement;
    const auto         &v         = model.velocity;
    const unsigned int  offset    = model.n_fe_nodes;
    const auto         *particles = model.efg();
    std::vector<double> row;
    for (const auto &probe : probes)
      {
        dealii::Tensor<1, dim> up, vp;
        Material::Tensor2      s;
        for (const auto &entry : probe.row)
          {
            up += entry.second * u[entry.first];
            vp += entry.second * v[entry.first];
          }
        if (probe.cell >= 0)
          s = model.fe()->cell_stress(probe.cell);
        else
          // The MLS interpolant of the particles' Cauchy stresses.
          for (const auto &entry : probe.row)
            {
              const unsigned int i = entry.first - offset;
              s +=
                entry.second *
                Material::cauchy_stress(particles->first_piola_stress()[i],
                                        particles->deformation_gradient()[i]);
            }
        for (unsigned int d = 0; d < dim; ++d)
          row.push_back(up[d]);
        for (unsigned int d = 0; d < dim; ++d)
          row.push_back(vp[d]);
        row.push_back(s[0][0]);
        row.push_back(s[1][1]);
        row.push_back(s[2][2]);
        row.push_back(s[0][1]);
        row.push_back(s[1][2]);
        row.push_back(s[0][2]);
      }
    return row;
  }



#define INSTANTIATE(dim) template class Probes<dim>;
  SPALL_INSTANTIATE(INSTANTIATE)
#undef INSTANTIATE
} // namespace Spall
