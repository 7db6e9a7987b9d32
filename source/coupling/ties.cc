#include <spall/base/input_error.h>
#include <spall/base/point_string.h>
#include <spall/coupling/ties.h>

#include <map>

namespace Spall
{
  namespace Coupling
  {
    template <int dim>
    unsigned int
    add_ties(const Conversion<dim>                 &conversion,
             const FE::Subdomain<dim>              &fe,
             const EFG::Subdomain<dim>             &particles,
             const unsigned int                     particle_offset,
             Constraints::VelocityConstraints<dim> &constraints)
    {
      const auto          &y       = conversion.coupling_points;
      const auto           fe_rows = fe.shape_values_at(y);
      EFG::CSRRows<double> rows;
      try
        {
          rows = particles.shape_values_at(y);
        }
      catch (const InputError &e)
        {
          throw InputError("Coupling/Overlap width",
                           std::string("a coupling point of the overlap "
                                       "band is not covered by the "
                                       "particles: ") +
                             e.what());
        }
      for (unsigned int r = 0; r < y.size(); ++r)
        if (fe_rows.row[r].empty())
          throw InputError("Coupling/Overlap width",
                           "the coupling point " + point_string(y[r]) +
                             " lies outside the FE mesh");
      // One row per face: the mean of v_FE - v_EFG over its points, with
      // the face rule's weights. A multiplier constant on the face then
      // acts on the FE nodes as int_f N_k and on the particles as the
      // face-point sum of the smoothed gradients: the patch test's
      // multiplier [alpha] sigma n is such a constant (on flat faces), so
      // the patch test stays exact with one row per face, however many
      // points the face rule has. Or one row per point ("face points").
      const bool per_point =
        conversion.tie_rows == Parameters::TieRows::face_points;
      const auto  &start  = conversion.coupling_face_start;
      const auto  &weight = conversion.coupling_point_weight;
      unsigned int n_ties = 0;
      for (unsigned int f = 0; f + 1 < start.size(); ++f)
        for (unsigned int group = start[f]; group < start[f + 1];)
          {
            const unsigned int end  = per_point ? group + 1 : start[f + 1];
            double             area = 0;
            for (unsigned int r = group; r < end; ++r)
              area += weight[r];
            std::map<index_type, double> sum;
            dealii::Point<dim>           centre;
            for (unsigned int r = group; r < end; ++r)
              {
                const double w = weight[r] / area;
                centre += w * y[r];
                for (const auto &entry : fe_rows.row[r])
                  sum[entry.first] += w * entry.second;
                for (unsigned int k = rows.start[r]; k < rows.start[r + 1]; ++k)
                  sum[particle_offset + rows.node[k]] -=
                    w * rows.coefficient[k];
              }
            std::vector<index_type> node;
            std::vector<double>     coefficient;
            for (const auto &[n, c] : sum)
              {
                node.push_back(n);
                coefficient.push_back(c);
              }
            for (unsigned int d = 0; d < dim; ++d)
              constraints.add(d, node, coefficient, centre, nullptr);
            n_ties += dim;
            group = end;
          }
      return n_ties;
    }



#define INSTANTIATE(dim)                                      \
  template unsigned int add_ties(const Conversion<dim> &,     \
                                 const FE::Subdomain<dim> &,  \
                                 const EFG::Subdomain<dim> &, \
                                 const unsigned int,          \
                                 Constraints::VelocityConstraints<dim> &);
    SPALL_INSTANTIATE(INSTANTIATE)
#undef INSTANTIATE
  } // namespace Coupling
} // namespace Spall
