#include <spall/base/input_error.h>
#include <spall/base/point_string.h>
#include <spall/coupling/ties.h>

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
      unsigned int n_ties = 0;
      for (unsigned int r = 0; r < y.size(); ++r)
        {
          if (fe_rows.row[r].empty())
            throw InputError("Coupling/Overlap width",
                             "the coupling point " + point_string(y[r]) +
                               " lies outside the FE mesh");
          std::vector<index_type> node;
          std::vector<double>     coefficient;
          for (const auto &entry : fe_rows.row[r])
            {
              node.push_back(entry.first);
              coefficient.push_back(entry.second);
            }
          for (unsigned int k = rows.start[r]; k < rows.start[r + 1]; ++k)
            {
              node.push_back(particle_offset + rows.node[k]);
              coefficient.push_back(-rows.coefficient[k]);
            }
          for (unsigned int d = 0; d < dim; ++d)
            constraints.add(d, node, coefficient, y[r], nullptr);
          n_ties += dim;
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
