// EFG::Subdomain<dim>: the local rebuilds of fracture (released particles,
// rows cut by cracks). doc/theory.md §14.
#include <deal.II/base/symmetric_tensor.h>

#include <spall/efg/mls.h>
#include <spall/efg/neighbor_search.h>
#include <spall/efg/subdomain.h>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>

namespace Spall
{
  namespace EFG
  {
    namespace
    {
      /**
       * Smallest reciprocal condition number accepted for the MLS moment
       * matrix of a point whose neighbourhood a crack has cut: below it the
       * shape functions of the few nodes left are too oscillatory to trust
       * (and would shrink the stable time step), and Shepard functions are
       * used instead. An intact lattice neighbourhood gives 1e-2 to 1e-1.
       */
      constexpr double min_rebuilt_reciprocal_condition_number = 1e-4;

      /** C = F^T F of the 3x3 tensor @p F. */
      dealii::SymmetricTensor<2, 3>
      right_cauchy_green(const Material::Tensor2 &F)
      {
        dealii::SymmetricTensor<2, 3> C;
        for (unsigned int a = 0; a < 3; ++a)
          for (unsigned int b = a; b < 3; ++b)
            {
              double c = 0;
              for (unsigned int k = 0; k < 3; ++k)
                c += F[k][a] * F[k][b];
              C[a][b] = c;
            }
        return C;
      }
    } // namespace



    template <int dim>
    bool
    Subdomain<dim>::within_limits(const Material::Tensor2 &F) const
    {
      const double J = dealii::determinant(F);
      if (!(J >= min_volume_ratio && J <= max_volume_ratio))
        return false;
      if (!std::isfinite(max_principal_strain))
        return true;
      // The largest eigenvalue of C = F^T F is at most its trace: the exact
      // eigenvalues only where the cheap bound does not decide.
      const dealii::SymmetricTensor<2, 3> C = right_cauchy_green(F);
      if (0.5 * (dealii::trace(C) - 1) <= max_principal_strain)
        return true;
      const auto lambda = dealii::eigenvalues(C);
      return 0.5 * (lambda[0] - 1) <= max_principal_strain;
    }



    template <int dim>
    bool
    Subdomain<dim>::due_for_rebasing(const Material::Tensor2 &F_rel) const
    {
      // E = (C - I)/2; its largest |eigenvalue| is at most its Frobenius
      // norm, so the eigenvalues are needed only where that does not decide.
      dealii::SymmetricTensor<2, 3> E = right_cauchy_green(F_rel);
      for (unsigned int d = 0; d < 3; ++d)
        E[d][d] -= 1;
      E *= 0.5;
      const double s = parameters.rebasing_strain;
      if (E.norm() <= s)
        return false;
      const auto lambda = dealii::eigenvalues(E);
      return std::max(std::abs(lambda[0]), std::abs(lambda[2])) > s;
    }



    template <int dim>
    std::vector<unsigned int>
    Subdomain<dim>::release(const std::vector<unsigned int> &particles)
    {
      Assert(fracture_enabled, dealii::ExcMessage("enable_fracture() first"));
      const unsigned int n = n_particles();
      if (released.empty())
        released.assign(n, 0);
      double largest_spacing = 0;
      for (unsigned int i = 0; i < n; ++i)
        largest_spacing = std::max(largest_spacing, cloud.spacing[i]);

      std::vector<unsigned int>  rows;
      std::vector<unsigned char> now_released(parameters.rebasing ? n : 0, 0);
      for (const unsigned int J : particles)
        {
          if (released[J])
            continue;
          released[J] = 1;
          F[J]        = Material::Tensor2();
          for (unsigned int d = 0; d < 3; ++d)
            F[J][d][d] = 1;
          P[J] = Material::Tensor2();
          if (parameters.rebasing)
            {
              // Re-based rows hold the nodes near them now, which need not
              // be near them in the reference configuration: scan below.
              now_released[J] = 1;
              continue;
            }
          // Every row that holds J: the rows of the particles whose cell
          // points J's support covers.
          for (const unsigned int i :
               particles_within(cloud.position[J],
                                support_radius[J] + largest_spacing))
            {
              const auto begin = gradient.node.begin() + gradient.start[i];
              const auto end   = gradient.node.begin() + gradient.start[i + 1];
              if (std::binary_search(begin, end, index_type(J)))
                rows.push_back(i);
            }
        }
      if (parameters.rebasing && !particles.empty())
        rows = rows_holding(now_released);
      std::sort(rows.begin(), rows.end());
      rows.erase(std::unique(rows.begin(), rows.end()), rows.end());
      return rows;
    }



    template <int dim>
    unsigned int
    Subdomain<dim>::n_released() const
    {
      return std::count(released.begin(), released.end(), 1);
    }



    template <int dim>
    std::vector<unsigned int>
    Subdomain<dim>::particles_within(const dealii::Point<dim> &x,
                                     const double              radius) const
    {
      Assert(search, dealii::ExcMessage("enable_fracture() before setup()"));
      std::vector<index_type> found;
      search->find_within(x, radius, found);
      return std::vector<unsigned int>(found.begin(), found.end());
    }



    template <int dim>
    double
    Subdomain<dim>::max_support_radius() const
    {
      return support_radius.empty() ? 0.0
                                    : *std::max_element(support_radius.begin(),
                                                        support_radius.end());
    }



    template <int dim>
    typename Subdomain<dim>::Configuration
    Subdomain<dim>::reference_configuration() const
    {
      Assert(search, dealii::ExcMessage("enable_fracture() before setup()"));
      return {&cloud.position, &support_radius, search.get()};
    }



    template <int dim>
    void
    Subdomain<dim>::visible_shape_values(const dealii::Point<dim>     &x,
                                         const dealii::Point<dim>     &X,
                                         const Configuration          &config,
                                         const unsigned int            own,
                                         const Visibility             &visible,
                                         const MLSShapeFunctions<dim> &mls,
                                         std::vector<index_type>      &nodes,
                                         std::vector<double> &values) const
    {
      config.search->find_covering_nodes(x, nodes);
      nodes.erase(std::remove_if(nodes.begin(),
                                 nodes.end(),
                                 [&](const index_type J) {
                                   return is_released(J) || !visible(J, X);
                                 }),
                  nodes.end());
      shape_values_of(x, config, own, mls, nodes, values);
    }



    template <int dim>
    void
    Subdomain<dim>::shape_values_of(const dealii::Point<dim>     &x,
                                    const Configuration          &config,
                                    const unsigned int            own,
                                    const MLSShapeFunctions<dim> &mls,
                                    std::vector<index_type>      &nodes,
                                    std::vector<double>          &values) const
    {
      const auto &position = *config.position;
      const auto &radius   = *config.radius;
      if (!nodes.empty())
        {
          try
            {
              if (mls.compute(x,
                              nodes,
                              position,
                              radius,
                              values,
                              nullptr,
                              config.metric) >=
                  min_rebuilt_reciprocal_condition_number)
                return;
            }
          catch (const SingularMomentMatrix &)
            {}
          // Shepard functions of the visible nodes: a partition of unity
          // without linear reproduction.
          values.resize(nodes.size());
          double sum = 0;
          for (unsigned int k = 0; k < nodes.size(); ++k)
            {
              const dealii::Tensor<1, dim> d = x - position[nodes[k]];
              const double                 distance =
                config.metric ? std::sqrt(d * ((*config.metric)[nodes[k]] * d))
                                              : d.norm();
              double dw;
              mls.get_kernel().evaluate(distance / radius[nodes[k]],
                                        values[k],
                                        dw);
              sum += values[k];
            }
          if (sum > 0)
            {
              for (double &v : values)
                v /= sum;
              return;
            }
        }
      // Nothing visible covers the point: it moves with its own particle.
      nodes.assign(1, own);
      values.assign(1, 1.0);
    }



    template <int dim>
    void
    Subdomain<dim>::rebuild_row(const unsigned int                i,
                                const Visibility                 *visible,
                                const std::vector<PointNodePair> &hidden,
                                const MLSShapeFunctions<dim>     &mls,
                                RowScratch                       &scratch)
    {
      const unsigned int s = gradient.start[i], e = gradient.start[i + 1];
      // The physical displacement of the particle must not jump: the
      // offset takes the difference of the old and new rows.
      for (unsigned int k = s; k < e; ++k)
        displacement_offset[i] +=
          value[k] * previous_displacement[gradient.node[k]];
      std::fill(gradient.coefficient.begin() + s,
                gradient.coefficient.begin() + e,
                dealii::Tensor<1, dim>());
      std::fill(value.begin() + s, value.begin() + e, 0.0);
      auto slot = [&](const index_type J) {
        const auto first = gradient.node.begin() + s;
        const auto it = std::lower_bound(first, gradient.node.begin() + e, J);
        Assert(it != gradient.node.begin() + e && *it == J,
               dealii::ExcInternalError());
        return s + (it - first);
      };
      auto subtract_new_value = [&]() {
        for (unsigned int k = s; k < e; ++k)
          displacement_offset[i] -=
            value[k] * previous_displacement[gradient.node[k]];
      };
      if (is_released(i))
        {
          value[slot(i)] = 1;
          subtract_new_value();
          return;
        }
      const Configuration      reference   = reference_configuration();
      std::vector<index_type> &nodes       = scratch.neighbors;
      std::vector<double>     &values      = scratch.values;
      const double             inv_measure = 1.0 / cloud.cell_measure[i];
      // The covering nodes of the row's point number @p point at X that
      // are neither released nor hidden, and their shape functions.
      // The row's slots of the nodes of nodes[] (scratch.pattern).
      std::vector<index_type> &slots = scratch.pattern;
      auto shape_values_at_point     = [&](const unsigned int        point,
                                       const dealii::Point<dim> &X) {
        // The row's pattern holds every node that covers one of its points
        // (row_pattern()): the covering ones, ascending as the neighbour
        // search gives them, by its distance test. The hidden pairs of the
        // point are walked along, ascending as the nodes.
        auto       hidden_pair = std::lower_bound(hidden.begin(),
                                            hidden.end(),
                                            point_node_pair(point, 0));
        const auto hidden_end  = std::lower_bound(hidden_pair,
                                                 hidden.end(),
                                                 point_node_pair(point + 1, 0));
        nodes.clear();
        slots.clear();
        for (unsigned int k = s; k < e; ++k)
          {
            const index_type J = gradient.node[k];
            if (!(((*reference.position)[J] - X).norm_square() <
                  (*reference.radius)[J] * (*reference.radius)[J]) ||
                is_released(J))
              continue;
            if (visible)
              {
                if (!(*visible)(J, X))
                  continue;
              }
            else
              {
                const PointNodePair key = point_node_pair(point, J);
                while (hidden_pair != hidden_end && *hidden_pair < key)
                  ++hidden_pair;
                if (hidden_pair != hidden_end && *hidden_pair == key)
                  continue;
              }
            nodes.push_back(J);
            slots.push_back(k);
          }
        shape_values_of(X, reference, i, mls, nodes, values);
        // The last fallback (a point that sees nothing) is its own node.
        if (nodes.size() == 1 && nodes[0] == i)
          slots.assign(1, slot(i));
      };
      for (unsigned int q = cloud.face_start[i]; q < cloud.face_start[i + 1];
           ++q)
        {
          shape_values_at_point(1 + q - cloud.face_start[i],
                                cloud.face_point[q]);
          const dealii::Tensor<1, dim> nw =
            cloud.face_weighted_normal[q] * inv_measure;
          for (unsigned int k = 0; k < nodes.size(); ++k)
            gradient.coefficient[slots[k]] += values[k] * nw;
        }
      shape_values_at_point(0, cloud.position[i]);
      for (unsigned int k = 0; k < nodes.size(); ++k)
        value[slots[k]] += values[k];
      subtract_new_value();
    }



    template <int dim>
    std::vector<std::vector<typename Subdomain<dim>::PointNodePair>>
    Subdomain<dim>::hidden_pairs(const std::vector<unsigned int> &candidates,
                                 const PairTest                  &test) const
    {
      Assert(!parameters.rebasing, dealii::ExcNotImplemented());
      std::vector<std::vector<PointNodePair>> hidden(candidates.size());
      tbb::parallel_for(
        tbb::blocked_range<std::size_t>(0, candidates.size(), 16),
        [&](const tbb::blocked_range<std::size_t> &range) {
          std::vector<dealii::Point<dim>> points;
          for (std::size_t r = range.begin(); r < range.end(); ++r)
            {
              const unsigned int i = candidates[r];
              points.assign(1, cloud.position[i]);
              points.insert(points.end(),
                            cloud.face_point.begin() + cloud.face_start[i],
                            cloud.face_point.begin() + cloud.face_start[i + 1]);
              const auto s = gradient.start[i], e = gradient.start[i + 1];
              test(i, points, gradient.node.data() + s, e - s, hidden[r]);
            }
        });
      return hidden;
    }



    template <int dim>
    void
    Subdomain<dim>::rebuild_rows(const std::vector<unsigned int> &particles,
                                 const Visibility                &visible)
    {
      Assert(search, dealii::ExcMessage("enable_fracture() before setup()"));
      if (parameters.rebasing)
        {
          rebase_rows(particles, visible);
          return;
        }
      rebuild_rows_in_place(particles, &visible, nullptr);
    }



    template <int dim>
    void
    Subdomain<dim>::rebuild_rows(
      const std::vector<unsigned int>               &particles,
      const std::vector<std::vector<PointNodePair>> &hidden)
    {
      Assert(search, dealii::ExcMessage("enable_fracture() before setup()"));
      Assert(!parameters.rebasing, dealii::ExcNotImplemented());
      AssertDimension(hidden.size(), n_particles());
      rebuild_rows_in_place(particles, nullptr, &hidden);
    }



    template <int dim>
    void
    Subdomain<dim>::rebuild_rows_in_place(
      const std::vector<unsigned int>               &particles,
      const Visibility                              *visible,
      const std::vector<std::vector<PointNodePair>> *hidden)
    {
      const MLSShapeFunctions<dim> mls(
        Kernel{parameters.kernel, parameters.exponential_shape});
      tbb::parallel_for(
        tbb::blocked_range<std::size_t>(0, particles.size(), 16),
        [&](const tbb::blocked_range<std::size_t> &range) {
          RowScratch                       scratch;
          const std::vector<PointNodePair> none;
          for (std::size_t r = range.begin(); r < range.end(); ++r)
            rebuild_row(particles[r],
                        visible,
                        hidden ? (*hidden)[particles[r]] : none,
                        mls,
                        scratch);
        });
    }



    template <int dim>
    CSRRows<double>
    Subdomain<dim>::shape_values_at(const std::vector<dealii::Point<dim>> &x,
                                    const std::vector<unsigned int> &owner,
                                    const Visibility &visible) const
    {
      Assert(search, dealii::ExcMessage("enable_fracture() before setup()"));
      AssertDimension(x.size(), owner.size());
      const MLSShapeFunctions<dim> mls(
        Kernel{parameters.kernel, parameters.exponential_shape});
      // A point of a re-based particle is evaluated where it is now, the
      // image of its reference point under the particle's deformation.
      CurrentConfiguration now;
      if (parameters.rebasing &&
          std::any_of(owner.begin(), owner.end(), [&](const unsigned int i) {
            return rebased[i] != 0;
          }))
        now = current_configuration();
      const Configuration reference = reference_configuration();
      // Each point on its own (on all threads), then the rows in order.
      std::vector<std::vector<index_type>> point_nodes(x.size());
      std::vector<std::vector<double>>     point_values(x.size());
      tbb::parallel_for(
        tbb::blocked_range<std::size_t>(0, x.size(), 16),
        [&](const tbb::blocked_range<std::size_t> &range) {
          for (std::size_t r = range.begin(); r < range.end(); ++r)
            {
              std::vector<index_type> &nodes  = point_nodes[r];
              std::vector<double>     &values = point_values[r];
              if (is_released(owner[r]))
                {
                  nodes.assign(1, owner[r]);
                  values.assign(1, 1.0);
                }
              else if (parameters.rebasing && rebased[owner[r]])
                visible_shape_values(current_image(owner[r], x[r], now),
                                     x[r],
                                     now.view(),
                                     owner[r],
                                     visible,
                                     mls,
                                     nodes,
                                     values);
              else
                visible_shape_values(
                  x[r], x[r], reference, owner[r], visible, mls, nodes, values);
            }
        });
      CSRRows<double> rows;
      for (std::size_t r = 0; r < x.size(); ++r)
        {
          rows.node.insert(rows.node.end(),
                           point_nodes[r].begin(),
                           point_nodes[r].end());
          rows.coefficient.insert(rows.coefficient.end(),
                                  point_values[r].begin(),
                                  point_values[r].end());
          rows.start.push_back(rows.node.size());
        }
      return rows;
    }



    // The members defined here (the class itself is instantiated in
    // subdomain.cc, with the members defined there).
#define INSTANTIATE(dim)                                                        \
  template bool Subdomain<dim>::within_limits(const Material::Tensor2 &)        \
    const;                                                                      \
  template bool Subdomain<dim>::due_for_rebasing(const Material::Tensor2 &)     \
    const;                                                                      \
  template std::vector<unsigned int> Subdomain<dim>::release(                   \
    const std::vector<unsigned int> &);                                         \
  template unsigned int              Subdomain<dim>::n_released() const;        \
  template std::vector<unsigned int> Subdomain<dim>::particles_within(          \
    const dealii::Point<dim> &, const double) const;                            \
  template double Subdomain<dim>::max_support_radius() const;                   \
  template typename Subdomain<dim>::Configuration                               \
                Subdomain<dim>::reference_configuration() const;                \
  template void Subdomain<dim>::visible_shape_values(                           \
    const dealii::Point<dim> &,                                                 \
    const dealii::Point<dim> &,                                                 \
    const Configuration &,                                                      \
    const unsigned int,                                                         \
    const Visibility &,                                                         \
    const MLSShapeFunctions<dim> &,                                             \
    std::vector<index_type> &,                                                  \
    std::vector<double> &) const;                                               \
  template void Subdomain<dim>::shape_values_of(                                \
    const dealii::Point<dim> &,                                                 \
    const Configuration &,                                                      \
    const unsigned int,                                                         \
    const MLSShapeFunctions<dim> &,                                             \
    std::vector<index_type> &,                                                  \
    std::vector<double> &) const;                                               \
  template void Subdomain<dim>::rebuild_row(                                    \
    const unsigned int,                                                         \
    const Visibility *,                                                         \
    const std::vector<PointNodePair> &,                                         \
    const MLSShapeFunctions<dim> &,                                             \
    RowScratch &);                                                              \
  template std::vector<std::vector<Subdomain<dim>::PointNodePair>>              \
                Subdomain<dim>::hidden_pairs(const std::vector<unsigned int> &, \
                               const PairTest &) const;           \
  template void Subdomain<dim>::rebuild_rows(                                   \
    const std::vector<unsigned int> &, const Visibility &);                     \
  template void Subdomain<dim>::rebuild_rows(                                   \
    const std::vector<unsigned int> &,                                          \
    const std::vector<std::vector<PointNodePair>> &);                           \
  template void Subdomain<dim>::rebuild_rows_in_place(                          \
    const std::vector<unsigned int> &,                                          \
    const Visibility *,                                                         \
    const std::vector<std::vector<PointNodePair>> *);                           \
  template CSRRows<double> Subdomain<dim>::shape_values_at(                     \
    const std::vector<dealii::Point<dim>> &,                                    \
    const std::vector<unsigned int> &,                                          \
    const Visibility &) const;
    SPALL_INSTANTIATE(INSTANTIATE)
#undef INSTANTIATE
  } // namespace EFG
} // namespace Spall
