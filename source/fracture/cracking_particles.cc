#include <deal.II/base/symmetric_tensor.h>

#include <spall/base/input_error.h>
#include <spall/checkpoint/archive.h>
#include <spall/fracture/cracking_particles.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace Spall
{
  namespace Fracture
  {
    void
    Parameters::declare_parameters(dealii::ParameterHandler &prm)
    {
      prm.enter_subsection("Fracture");
      prm.declare_entry(
        "Critical damage",
        "0.95",
        dealii::Patterns::Double(0, 1),
        "With Effects/Cracking: a particle whose damage (the material's "
        "state variable 'damage', in [0, 1]) reaches this value cracks: a "
        "crack through it, normal to its largest principal stretch, hides "
        "the nodes on either side from the points on the other "
        "(visibility criterion) and the shape functions around it are "
        "rebuilt. Dimensionless, in (0, 1].");
      prm.declare_entry(
        "Crack radius",
        "1",
        dealii::Patterns::Double(0),
        "Half-length (2D) or radius (3D) of the crack through a cracked "
        "particle, in particle spacings. 1 reaches the centres of the "
        "neighbours in the crack's plane, so that the cracks of adjacent "
        "particles join into one surface without gaps. Dimensionless.");
      prm.declare_entry(
        "Minimum volume ratio",
        "0.3",
        dealii::Patterns::Double(0, 1),
        "With Effects/Cracking: a particle whose volume ratio det F falls "
        "below this value is released from the continuum (it becomes a "
        "free mass point that keeps its momentum and no longer takes part "
        "in its neighbours' approximation or in the contact), as explicit "
        "FE codes erode elements: the Lagrangian kernel cannot follow the "
        "material that the projectile crushes and pushes aside. "
        "Dimensionless, in [0, 1).");
      prm.declare_entry("Maximum volume ratio",
                        "3",
                        dealii::Patterns::Double(1),
                        "A particle whose volume ratio det F exceeds this "
                        "value is released (see Minimum volume ratio). "
                        "Dimensionless, > 1.");
      prm.declare_entry(
        "Maximum principal strain",
        "1",
        dealii::Patterns::Double(0),
        "A particle whose largest principal Green-Lagrange strain exceeds "
        "this value is released (see Minimum volume ratio). "
        "Dimensionless.");
      prm.leave_subsection();
    }



    void
    Parameters::parse_parameters(dealii::ParameterHandler &prm)
    {
      prm.enter_subsection("Fracture");
      critical_damage      = prm.get_double("Critical damage");
      crack_radius         = prm.get_double("Crack radius");
      min_volume_ratio     = prm.get_double("Minimum volume ratio");
      max_volume_ratio     = prm.get_double("Maximum volume ratio");
      max_principal_strain = prm.get_double("Maximum principal strain");
      prm.leave_subsection();
      if (!(critical_damage > 0))
        throw InputError("Fracture/Critical damage",
                         "must be in (0, 1]: a particle with no damage "
                         "would crack");
      if (!(crack_radius > 0))
        throw InputError("Fracture/Crack radius",
                         "must be > 0 (in particle spacings)");
      if (!(max_principal_strain > 0))
        throw InputError("Fracture/Maximum principal strain", "must be > 0");
    }



    template <int dim>
    CrackingParticles<dim>::CrackingParticles(
      const Parameters       &parameters,
      EFG::Subdomain<dim>    &particles,
      const std::vector<int> &damage_slot)
      : parameters(parameters)
      , particles(particles)
      , damage_slot(damage_slot)
      , cracked(particles.n_particles(), 0)
      , hidden(particles.rebasing() ? 0 : particles.n_particles())
    {
      particles.set_deformation_limits(parameters.min_volume_ratio,
                                       parameters.max_volume_ratio,
                                       parameters.max_principal_strain);
      const auto &spacing = particles.particles().spacing;
      for (const double h : spacing)
        largest_spacing = std::max(largest_spacing, h);
      largest_radius = parameters.crack_radius * largest_spacing;
      // Bins about a crack's size: a query scans the cracks near its
      // segment, not those of a whole support (doc/theory.md §16).
      bin_edge             = std::max(largest_radius, 0.5 * largest_spacing);
      const auto        &X = particles.particles().position;
      dealii::Point<dim> upper;
      for (unsigned int d = 0; d < dim; ++d)
        {
          grid_origin[d] = std::numeric_limits<double>::max();
          upper[d]       = -std::numeric_limits<double>::max();
        }
      for (const auto &x : X)
        for (unsigned int d = 0; d < dim; ++d)
          {
            grid_origin[d] = std::min(grid_origin[d], x[d]);
            upper[d]       = std::max(upper[d], x[d]);
          }
      std::size_t n_bins = 1;
      for (unsigned int d = 0; d < dim; ++d)
        {
          grid_size[d] =
            X.empty() ? 1
                      : static_cast<unsigned int>(
                          std::floor((upper[d] - grid_origin[d]) / bin_edge)) +
                          1;
          n_bins *= grid_size[d];
        }
      bins.resize(n_bins);
    }



    namespace
    {
      /**
       * Whether @p crack lies between node @p J at @p XJ and the point
       * @p x. Signed distances to the crack's plane; the cracked particle
       * and the plane itself count as the positive side.
       */
      template <int dim>
      double
      signed_distance(const Crack<dim>         &crack,
                      const index_type          J,
                      const dealii::Point<dim> &XJ)
      {
        return (crack.particle == J) ? 0.0 : (XJ - crack.centre) * crack.normal;
      }

      /**
       * crack_hides() with the signed distances @p d_J of the node and
       * @p d_x of the point already known.
       */
      template <int dim>
      bool
      crack_hides(const Crack<dim>         &crack,
                  const dealii::Point<dim> &XJ,
                  const dealii::Point<dim> &x,
                  const double              d_J,
                  const double              d_x)
      {
        if ((d_J >= 0) == (d_x >= 0))
          return false;
        const double             t = d_J / (d_J - d_x);
        const dealii::Point<dim> p = XJ + t * (x - XJ);
        return (p - crack.centre).norm_square() <= crack.radius * crack.radius;
      }

      template <int dim>
      bool
      crack_hides(const Crack<dim>         &crack,
                  const index_type          J,
                  const dealii::Point<dim> &XJ,
                  const dealii::Point<dim> &x)
      {
        return crack_hides(crack,
                           XJ,
                           x,
                           signed_distance(crack, J, XJ),
                           (x - crack.centre) * crack.normal);
      }
    } // namespace



    template <int dim>
    std::array<unsigned int, dim>
    CrackingParticles<dim>::bin_of(const dealii::Point<dim> &x) const
    {
      std::array<unsigned int, dim> b;
      for (unsigned int d = 0; d < dim; ++d)
        {
          const double t = std::floor((x[d] - grid_origin[d]) / bin_edge);
          b[d]           = t <= 0                  ? 0u
                           : t >= grid_size[d] - 1 ? grid_size[d] - 1
                                                   : static_cast<unsigned int>(t);
        }
      return b;
    }



    template <int dim>
    bool
    CrackingParticles<dim>::visible(const index_type          J,
                                    const dealii::Point<dim> &x) const
    {
      if (crack_list.empty())
        return true;
      const dealii::Point<dim> &XJ = particles.particles().position[J];
      dealii::Point<dim>        lo, hi;
      for (unsigned int d = 0; d < dim; ++d)
        {
          lo[d] = std::min(XJ[d], x[d]) - largest_radius;
          hi[d] = std::max(XJ[d], x[d]) + largest_radius;
        }
      const auto first = bin_of(lo), last = bin_of(hi);
      const auto hides = [&](const Crack<dim> &crack) {
        return crack_hides(crack, J, XJ, x);
      };
      std::array<unsigned int, dim> b = first;
      while (true)
        {
          std::size_t index = 0;
          for (int d = dim - 1; d >= 0; --d)
            index = index * grid_size[d] + b[d];
          for (const unsigned int k : bins[index])
            if (hides(crack_list[k]))
              return false;
          // Next bin of the box, the first axis fastest.
          unsigned int d = 0;
          for (; d < dim; ++d)
            if (b[d] < last[d])
              {
                ++b[d];
                break;
              }
            else
              b[d] = first[d];
          if (d == dim)
            return true;
        }
    }



    template <int dim>
    typename EFG::Subdomain<dim>::Visibility
    CrackingParticles<dim>::visibility() const
    {
      return [this](const index_type J, const dealii::Point<dim> &x) {
        return visible(J, x);
      };
    }



    template <int dim>
    dealii::Tensor<1, dim>
    CrackingParticles<dim>::largest_stretch_direction(
      const unsigned int i) const
    {
      const Material::Tensor2        &F = particles.deformation_gradient()[i];
      dealii::SymmetricTensor<2, dim> C;
      for (unsigned int a = 0; a < dim; ++a)
        for (unsigned int b = a; b < dim; ++b)
          {
            double c = 0;
            for (unsigned int k = 0; k < 3; ++k)
              c += F[k][a] * F[k][b];
            C[a][b] = c;
          }
      return dealii::eigenvectors(C)[0].second;
    }



    template <int dim>
    void
    CrackingParticles<dim>::add_crack(const unsigned int            i,
                                      const dealii::Tensor<1, dim> &normal,
                                      const double                  t)
    {
      AssertIndexRange(i, particles.n_particles());
      AssertThrow(normal.norm() > 0, dealii::ExcMessage("zero crack normal"));
      if (cracked[i])
        return;
      cracked[i] = 1;
      Crack<dim> crack;
      crack.centre = particles.particles().position[i];
      crack.normal = normal / normal.norm();
      crack.radius = parameters.crack_radius * particles.particles().spacing[i];
      crack.particle = i;
      crack.time     = t;
      crack_list.push_back(crack);
      const auto  b     = bin_of(crack.centre);
      std::size_t index = 0;
      for (int d = dim - 1; d >= 0; --d)
        index = index * grid_size[d] + b[d];
      bins[index].push_back(crack_list.size() - 1);
    }



    template <int dim>
    std::vector<unsigned int>
    CrackingParticles<dim>::update(const double t)
    {
      newly_released.clear();
      for (const unsigned int i : particles.over_limit())
        if (!particles.is_released(i))
          newly_released.push_back(i);
      std::vector<unsigned int> rows = particles.release(newly_released);

      const unsigned int n_state = particles.material_state().size() /
                                   std::max(1u, particles.n_particles());
      const auto &state = particles.material_state();
      for (unsigned int i = 0; i < particles.n_particles(); ++i)
        {
          const int damage = damage_slot[particles.material_of(i)];
          if (damage >= 0 && unsigned(damage) < n_state && !cracked[i] &&
              !particles.is_released(i) &&
              state[std::size_t(i) * n_state + damage] >=
                parameters.critical_damage)
            add_crack(i, largest_stretch_direction(i), t);
        }
      // The rows a new crack can change: those of the particles whose cell
      // points lie within a support radius of it.
      const double reach =
        particles.max_support_radius() + largest_radius + largest_spacing;
      std::vector<unsigned char> near_new_crack;
      std::vector<unsigned int>  candidates;
      for (unsigned int k = n_rebuilt; k < crack_list.size(); ++k)
        {
          const auto near =
            particles.particles_within(crack_list[k].centre, reach);
          candidates.insert(candidates.end(), near.begin(), near.end());
          if (particles.rebasing())
            {
              near_new_crack.resize(particles.n_particles(), 0);
              for (const unsigned int J : near)
                near_new_crack[J] = 1;
            }
        }
      std::sort(candidates.begin(), candidates.end());
      candidates.erase(std::unique(candidates.begin(), candidates.end()),
                       candidates.end());
      // Of the rows near a new crack, only those that it separates
      // change (cracks only hide nodes). The test is against the new
      // cracks alone, and the pairs they hide join those of the older
      // cracks; re-based rows hold current neighbours and are all rebuilt.
      if (!particles.rebasing() && !candidates.empty())
        {
          const auto  &X            = particles.particles().position;
          const double reach_square = reach * reach;
          // Each new crack within reach of the row: the side of each node
          // and each point once, then the crossing of the pairs whose ends
          // lie on opposite sides.
          const auto found = particles.hidden_pairs(
            candidates,
            [&](
              const unsigned int                                        i,
              const std::vector<dealii::Point<dim>>                    &points,
              const index_type                                         *nodes,
              const unsigned int                                        n_nodes,
              std::vector<typename EFG::Subdomain<dim>::PointNodePair> &pairs) {
              std::vector<unsigned char> hides(points.size() * n_nodes, 0);
              std::vector<double> d_node(n_nodes), d_point(points.size());
              bool                any = false;
              for (unsigned int k = n_rebuilt; k < crack_list.size(); ++k)
                {
                  const Crack<dim> &crack = crack_list[k];
                  if ((X[i] - crack.centre).norm_square() > reach_square)
                    continue;
                  for (unsigned int n = 0; n < n_nodes; ++n)
                    d_node[n] = signed_distance(crack, nodes[n], X[nodes[n]]);
                  for (unsigned int p = 0; p < points.size(); ++p)
                    d_point[p] = (points[p] - crack.centre) * crack.normal;
                  for (unsigned int p = 0; p < points.size(); ++p)
                    for (unsigned int n = 0; n < n_nodes; ++n)
                      if (!hides[p * n_nodes + n] && crack_hides(crack,
                                                                 X[nodes[n]],
                                                                 points[p],
                                                                 d_node[n],
                                                                 d_point[p]))
                        hides[p * n_nodes + n] = any = true;
                }
              if (any)
                for (unsigned int p = 0; p < points.size(); ++p)
                  for (unsigned int n = 0; n < n_nodes; ++n)
                    if (hides[p * n_nodes + n])
                      pairs.push_back(
                        EFG::Subdomain<dim>::point_node_pair(p, nodes[n]));
            });
          std::vector<unsigned int> separated;
          for (std::size_t r = 0; r < candidates.size(); ++r)
            if (!found[r].empty())
              {
                auto             &list   = hidden[candidates[r]];
                const std::size_t middle = list.size();
                list.insert(list.end(), found[r].begin(), found[r].end());
                std::inplace_merge(list.begin(),
                                   list.begin() + middle,
                                   list.end());
                list.erase(std::unique(list.begin(), list.end()), list.end());
                separated.push_back(candidates[r]);
              }
          candidates.swap(separated);
        }
      rows.insert(rows.end(), candidates.begin(), candidates.end());
      // A re-based row holds the nodes near its particle now, which may
      // have come from far away in the reference configuration, where the
      // cracks are: also the rows that hold a node near a new crack.
      if (!near_new_crack.empty())
        {
          const auto holding = particles.rows_holding(near_new_crack);
          rows.insert(rows.end(), holding.begin(), holding.end());
        }
      n_rebuilt = crack_list.size();
      std::sort(rows.begin(), rows.end());
      rows.erase(std::unique(rows.begin(), rows.end()), rows.end());
      if (!rows.empty())
        {
          if (particles.rebasing())
            particles.rebuild_rows(rows, visibility());
          else
            particles.rebuild_rows(rows, hidden);
        }
      return rows;
    }



    template <int dim>
    void
    CrackingParticles<dim>::checkpoint(Checkpoint::Archive &archive)
    {
      archive.section("cracks");
      std::uint64_t n = cracked.size(), n_bins = bins.size();
      archive.expect(n, "another number of particles");
      archive.expect(n_bins, "another crack grid");
      archive(crack_list, n_rebuilt, cracked, newly_released, bins, hidden);
      if (archive.loading() && (cracked.size() != n || bins.size() != n_bins ||
                                (!hidden.empty() && hidden.size() != n) ||
                                n_rebuilt > crack_list.size()))
        throw Checkpoint::Error("the crack records are inconsistent");
    }



#define INSTANTIATE(dim) template class CrackingParticles<dim>;
    SPALL_INSTANTIATE(INSTANTIATE)
#undef INSTANTIATE
  } // namespace Fracture
} // namespace Spall
