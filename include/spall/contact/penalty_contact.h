#ifndef spall_contact_penalty_contact_h
#define spall_contact_penalty_contact_h

#include <deal.II/base/point.h>
#include <deal.II/base/tensor.h>

#include <spall/base/config.h>
#include <spall/contact/projectile.h>

#include <vector>

namespace Spall
{
  namespace Checkpoint
  {
    class Archive;
  }

  namespace Contact
  {
    /**
     * The points of a target that can touch the projectile. The
     * displacement and velocity of point p are sum_k coefficient[k]
     * u[node[k]] over k in [start[p], start[p+1]) (an MLS row for a
     * particle's physical position, x = X + sum_J N_J u_J; one FE vertex
     * with coefficient 1), with node indices into the model's node set.
     */
    template <int dim>
    struct TargetPoints
    {
      /** Reference position. Units: m. */
      std::vector<dealii::Point<dim>> position;
      /** Mass the penalty of the point acts on. Units: kg. */
      std::vector<double> mass;
      /** A node whose own displacement stands for the point's in the
       * search (the particle, the vertex). */
      std::vector<index_type>   anchor;
      std::vector<unsigned int> start = {0};
      std::vector<index_type>   node;
      std::vector<double>       coefficient;

      unsigned int
      size() const
      {
        return position.size();
      }

      /**
       * Replace the rows and masses of the points @p which (ascending):
       * point which[k] gets the nodes and coefficients [start[k],
       * start[k+1]) of @p nodes and @p coefficients and the mass
       * masses[k] (0: the point takes no part in the contact any more).
       */
      void replace(const std::vector<unsigned int> &which,
                   const std::vector<unsigned int> &start,
                   const std::vector<index_type>   &nodes,
                   const std::vector<double>       &coefficients,
                   const std::vector<double>       &masses);

      /** Add a point. */
      void add(const dealii::Point<dim>      &x,
               const double                   m,
               const index_type               anchor_node,
               const std::vector<index_type> &nodes,
               const std::vector<double>     &coefficients);
    };



    /**
     * Penalty contact between a rigid projectile (one node of the model:
     * its displacement is the nose tip's) and the target points: a point
     * at signed distance d < 0 from the projectile's surface gets the force
     * k (-d) n along the outward normal n of the surface, k = factor m /
     * dt^2 (bounded by the stable step, see ProjectileParameters), and the
     * projectile the opposite force, so that momentum is exchanged exactly.
     * With a friction coefficient mu, a regularised Coulomb force opposes
     * the tangential relative velocity: at most mu |f_n|, and at most the
     * viscous force m |v_t| factor / dt that stops it within a few steps.
     *
     * The forces enter the model's internal force; the energy the contact
     * absorbs (minus the work of the contact forces on target and
     * projectile: the penalty energy stored plus friction dissipated) is
     * accumulated with the same trapezoidal rule as the loop's works.
     */
    template <int dim>
    class PenaltyContact
    {
    public:
      using Vector = std::vector<dealii::Tensor<1, dim>>;

      /**
       * Contact of @p projectile (node @p projectile_node) with @p points.
       * A point is searched exactly only if its anchor node, displaced,
       * lies within the projectile's bounding sphere plus
       * @p search_margin, which must bound how far a point's displacement
       * can differ from its anchor's (e.g. two support radii). Units: m.
       */
      PenaltyContact(const Projectile<dim>      &projectile,
                     const ProjectileParameters &parameters,
                     TargetPoints<dim>         &&points,
                     const index_type            projectile_node,
                     const double                search_margin);

      /**
       * Add the contact forces at the displacement @p u to @p force (every
       * node, the projectile's included), for the step @p dt just taken
       * with the velocity @p v (v^{n+1/2}: u^{n+1} = u^n + dt v). With
       * @p probe nothing is computed (the stable-step estimate is made
       * without the penalty, which ProjectileParameters bounds instead).
       */
      void add_forces(const Vector &u,
                      const Vector &v,
                      const double  dt,
                      Vector       &force,
                      const bool    probe);

      const Projectile<dim> &
      projectile() const
      {
        return body;
      }
      /** The target points. */
      const TargetPoints<dim> &
      target() const
      {
        return points;
      }
      /** Node of the projectile in the model's node set. */
      index_type
      node() const
      {
        return projectile_node;
      }
      /** Position of the nose tip for the displacement @p u. */
      dealii::Point<dim>
      tip(const Vector &u) const
      {
        return body.initial_tip() + u[projectile_node];
      }
      /** Contact force on the projectile at the last call. Units: N. */
      const dealii::Tensor<1, dim> &
      force_on_projectile() const
      {
        return resultant;
      }
      /** The nodes the contact force acted on at the last call. */
      const std::vector<index_type> &
      touched_nodes() const
      {
        return touched;
      }
      /** Target points in contact at the last call. */
      unsigned int
      n_active() const
      {
        return n_in_contact;
      }
      /** Energy absorbed by the contact so far (penalty energy stored and
       * friction dissipated). Units: J. */
      double
      absorbed_energy() const
      {
        return absorbed;
      }
      /** Energy dissipated by friction so far. Units: J. */
      double
      friction_dissipation() const
      {
        return friction_work;
      }
      /**
       * The target points after fracture has changed the shape functions
       * of some of them (TargetPoints::replace()).
       */
      TargetPoints<dim> &
      target_for_update()
      {
        return points;
      }

      /**
       * The target points (fracture changes them), the forces of the last
       * call and the energy records into or from @p archive
       * (Checkpoint::Archive).
       */
      void checkpoint(Checkpoint::Archive &archive);

    private:
      const Projectile<dim> body;
      const double          factor;
      const double          mu;
      /** Normal damping, a fraction of critical. */
      const double damping;
      /** Axisymmetric: the projectile feels the axial force only. */
      const bool        axial_only;
      TargetPoints<dim> points;
      const index_type  projectile_node;
      const double      margin;

      /** Contact force of the last call on each node (only the nodes in
       * touched are non-zero). */
      Vector                  nodal_force;
      std::vector<index_type> touched;
      std::vector<bool>       is_touched;
      /** Target points in contact at the last call. */
      unsigned int           n_in_contact = 0;
      dealii::Tensor<1, dim> resultant;
      double                 absorbed = 0, friction_work = 0;
      bool                   started = false;
      /** The largest step so far, for the penalty. Units: s. */
      double dt_penalty = 0;
    };
  } // namespace Contact
} // namespace Spall

#endif
