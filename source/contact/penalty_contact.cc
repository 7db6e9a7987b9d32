#include <deal.II/base/exceptions.h>

#include <spall/checkpoint/archive.h>
#include <spall/contact/penalty_contact.h>

#include <algorithm>
#include <cmath>

namespace Spall
{
  namespace Contact
  {
    template <int dim>
    void
    TargetPoints<dim>::add(const dealii::Point<dim>      &x,
                           const double                   m,
                           const index_type               anchor_node,
                           const std::vector<index_type> &nodes,
                           const std::vector<double>     &coefficients)
    {
      position.push_back(x);
      mass.push_back(m);
      anchor.push_back(anchor_node);
      node.insert(node.end(), nodes.begin(), nodes.end());
      coefficient.insert(coefficient.end(),
                         coefficients.begin(),
                         coefficients.end());
      start.push_back(node.size());
    }



    template <int dim>
    void
    TargetPoints<dim>::replace(const std::vector<unsigned int> &which,
                               const std::vector<unsigned int> &new_start,
                               const std::vector<index_type>   &new_nodes,
                               const std::vector<double> &new_coefficients,
                               const std::vector<double> &masses)
    {
      AssertDimension(new_start.size(), which.size() + 1);
      AssertDimension(masses.size(), which.size());
      std::vector<unsigned int> s = {0};
      std::vector<index_type>   n;
      std::vector<double>       c;
      n.reserve(node.size());
      c.reserve(node.size());
      std::size_t k = 0;
      for (unsigned int p = 0; p < size(); ++p)
        {
          if (k < which.size() && which[k] == p)
            {
              n.insert(n.end(),
                       new_nodes.begin() + new_start[k],
                       new_nodes.begin() + new_start[k + 1]);
              c.insert(c.end(),
                       new_coefficients.begin() + new_start[k],
                       new_coefficients.begin() + new_start[k + 1]);
              mass[p] = masses[k];
              ++k;
            }
          else
            {
              n.insert(n.end(),
                       node.begin() + start[p],
                       node.begin() + start[p + 1]);
              c.insert(c.end(),
                       coefficient.begin() + start[p],
                       coefficient.begin() + start[p + 1]);
            }
          s.push_back(n.size());
        }
      Assert(k == which.size(), dealii::ExcMessage("unsorted points"));
      start       = std::move(s);
      node        = std::move(n);
      coefficient = std::move(c);
    }



    template <int dim>
    PenaltyContact<dim>::PenaltyContact(const Projectile<dim>      &projectile,
                                        const ProjectileParameters &parameters,
                                        TargetPoints<dim>         &&target,
                                        const index_type projectile_node,
                                        const double     search_margin)
      : body(projectile)
      , factor(parameters.penalty_factor)
      , mu(parameters.friction)
      , damping(parameters.contact_damping)
      , axial_only(parameters.axisymmetric)

      , points(std::move(target))
      , projectile_node(projectile_node)
      , margin(search_margin)
    {}



    template <int dim>
    void
    PenaltyContact<dim>::add_forces(const Vector &u,
                                    const Vector &v,
                                    const double  dt,
                                    Vector       &force,
                                    const bool    probe)
    {
      if (probe)
        return;
      if (nodal_force.size() != u.size())
        {
          nodal_force.assign(u.size(), dealii::Tensor<1, dim>());
          is_touched.assign(u.size(), false);
        }

      // Work of the forces of t^n over the step, with v = v^{n+1/2}.
      double work = 0;
      for (const index_type i : touched)
        {
          work += nodal_force[i] * v[i];
          nodal_force[i] = dealii::Tensor<1, dim>();
          is_touched[i]  = false;
        }
      touched.clear();
      resultant    = dealii::Tensor<1, dim>();
      n_in_contact = 0;
      // The penalty of the largest step so far: the loop shortens its last
      // step to land on the end time, and k = factor m / dt^2 of that step
      // would kick the points apart. The steps never grow, so this is the
      // first one's, and k dt^2 <= factor m keeps every step stable.
      dt_penalty = std::max(dt_penalty, dt);

      const dealii::Point<dim>     tip    = this->tip(u);
      const dealii::Point<dim>     centre = body.centre(tip);
      const double                 reach  = body.bounding_radius() + margin;
      const dealii::Tensor<1, dim> v_projectile   = v[projectile_node];
      double                       friction_power = 0;
      auto add = [&](const index_type i, const dealii::Tensor<1, dim> &f) {
        if (!is_touched[i])
          {
            is_touched[i] = true;
            touched.push_back(i);
          }
        nodal_force[i] += f;
      };
      for (unsigned int p = 0; p < points.size(); ++p)
        {
          const dealii::Point<dim> near =
            points.position[p] + u[points.anchor[p]];
          if ((near - centre).norm_square() > reach * reach)
            continue;
          dealii::Point<dim>     x = points.position[p];
          dealii::Tensor<1, dim> n;
          for (unsigned int k = points.start[p]; k < points.start[p + 1]; ++k)
            x += points.coefficient[k] * u[points.node[k]];
          const double d = body.signed_distance(x, tip, n);
          // (A point of mass 0 has left the contact: a released particle;
          // before the first step there is no penalty.)
          if (!(d < 0) || points.mass[p] == 0 || !(dt_penalty > 0))
            continue;
          ++n_in_contact;
          const double k = factor * points.mass[p] / (dt_penalty * dt_penalty);
          dealii::Tensor<1, dim> f = (k * -d) * n;
          dealii::Tensor<1, dim> v_rel;
          if (mu > 0 || damping > 0)
            {
              dealii::Tensor<1, dim> v_point;
              for (unsigned int j = points.start[p]; j < points.start[p + 1];
                   ++j)
                v_point += points.coefficient[j] * v[points.node[j]];
              v_rel = v_point - v_projectile;
            }
          if (damping > 0)
            {
              // c = 2 zeta sqrt(k m) on the normal approach speed (v_rel n
              // < 0 when the point moves into the projectile); the normal
              // force stays a push.
              const double c = 2 * damping * std::sqrt(k * points.mass[p]);
              f              = std::max(0.0, k * -d - c * (v_rel * n)) * n;
            }
          if (mu > 0)
            {
              const dealii::Tensor<1, dim> v_t   = v_rel - (v_rel * n) * n;
              const double                 speed = v_t.norm();
              if (speed > 0)
                {
                  const double magnitude =
                    std::min(mu * f.norm(),
                             factor * points.mass[p] / dt_penalty * speed);
                  const dealii::Tensor<1, dim> f_t = -magnitude / speed * v_t;
                  friction_power += f_t * v_t;
                  f += f_t;
                }
            }
          for (unsigned int j = points.start[p]; j < points.start[p + 1]; ++j)
            add(points.node[j], points.coefficient[j] * f);
          resultant -= f;
        }
      // Axisymmetric: the target points are rings around the axis, whose
      // radial forces on the projectile cancel; only the axial part acts.
      if (axial_only)
        resultant = (resultant * body.axis()) * body.axis();
      if (n_in_contact > 0)
        add(projectile_node, resultant);

      for (const index_type i : touched)
        {
          force[i] += nodal_force[i];
          work += nodal_force[i] * v[i];
        }
      if (started)
        {
          absorbed -= 0.5 * dt * work;
          friction_work -= dt * friction_power;
        }
      started = true;
    }



    template <int dim>
    void
    PenaltyContact<dim>::checkpoint(Checkpoint::Archive &archive)
    {
      archive.section("contact");
      archive(points.position, points.mass, points.anchor, points.start);
      archive(points.node, points.coefficient);
      // The forces of the last call at the nodes they touched: their work
      // over the next step belongs to the next call.
      std::uint64_t n_nodes = nodal_force.size();
      archive(n_nodes, touched);
      std::vector<dealii::Tensor<1, dim>> touched_force;
      if (!archive.loading())
        for (const index_type i : touched)
          touched_force.push_back(nodal_force[i]);
      archive(touched_force, n_in_contact, resultant, absorbed, friction_work);
      archive(started, dt_penalty);
      if (!archive.loading())
        return;
      if (touched_force.size() != touched.size() ||
          points.start.size() != points.size() + 1)
        throw Checkpoint::Error("the contact records are inconsistent");
      nodal_force.assign(n_nodes, dealii::Tensor<1, dim>());
      is_touched.assign(n_nodes, false);
      for (std::size_t k = 0; k < touched.size(); ++k)
        {
          if (touched[k] >= n_nodes)
            throw Checkpoint::Error("the contact records are inconsistent");
          nodal_force[touched[k]] = touched_force[k];
          is_touched[touched[k]]  = true;
        }
    }



    template struct TargetPoints<2>;
    template struct TargetPoints<3>;
    template class PenaltyContact<2>;
    template class PenaltyContact<3>;
  } // namespace Contact
} // namespace Spall
