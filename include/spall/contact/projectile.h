#ifndef spall_contact_projectile_h
#define spall_contact_projectile_h

#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/point.h>
#include <deal.II/base/tensor.h>

#include <spall/contact/projectile_shape.h>

#include <string>
#include <vector>

namespace Spall
{
  namespace Contact
  {
    /**
     * Parameters of subsection "Projectile": the rigid projectile of a
     * scene with Effects/Contact = true.
     */
    struct ProjectileParameters
    {
      NoseShape           nose_shape          = NoseShape::ogive;
      double              diameter            = 0.0254;
      double              length              = 0.1436;
      double              caliber_radius_head = 3.0;
      double              mass                = 0.5;
      double              density             = 7850;
      double              striking_velocity   = 434;
      std::vector<double> nose_position;
      std::vector<double> direction;
      double              obliquity       = 0;
      double              yaw             = 0;
      bool                prescribed_path = false;
      double              penalty_factor  = 0.5;
      double              friction        = 0;
      /** Normal damping, a fraction of critical (Contact damping). */
      double contact_damping = 0;
      /** End the run once the projectile has left the target (End at exit). */
      bool end_at_exit = false;
      /** Whether the model is axisymmetric (the projectile's mass is then
       * its whole volume's; in plane strain, per metre of thickness). */
      bool axisymmetric = false;

      /**
       * The largest Contact damping that a step of @p step_ratio times the
       * stable one keeps stable with this Penalty factor, for a node that
       * carries a whole contact point (an FE vertex): with the largest
       * material frequency omega_max = 2 / dt_stable, the penalty k =
       * factor m / dt^2 and the damping c = 2 zeta sqrt(k m) acting on the
       * half-step velocity, central differences are stable iff (omega_max
       * dt)^2 + factor + 4 zeta sqrt(factor) < 4.
       */
      double stable_damping(const double step_ratio) const;
      /** The largest step ratio (step / stable step) that keeps Contact
       * damping stable in that sense; 0 if none does. */
      double stable_step_ratio() const;

      static void declare_parameters(dealii::ParameterHandler &prm);
      /**
       * Read the subsection for a scene of dimension @p dim (and its
       * idealisation: axisymmetric scenes fly along the axis y, without
       * obliquity or yaw). With @p friction_on the friction coefficient is
       * used, otherwise it must be 0 or is ignored. Throws InputError naming
       * the entry.
       */
      void parse_parameters(dealii::ParameterHandler &prm,
                            const unsigned int        dim,
                            const bool                axisymmetric,
                            const bool                friction_on);
    };



    /**
     * A rigid projectile: its shape, mass and where it is. Translation
     * only: the axis keeps the orientation it starts with (obliquity and
     * yaw set it); the rotation of the rigid body is not integrated.
     */
    template <int dim>
    class Projectile
    {
    public:
      explicit Projectile(const ProjectileParameters &parameters);

      const ProjectileShape &
      shape() const
      {
        return body;
      }
      /** Mass. Units: kg. */
      double
      mass() const
      {
        return total_mass;
      }
      /** Unit vector from the base to the nose tip. */
      const dealii::Tensor<1, dim> &
      axis() const
      {
        return e;
      }
      /** Initial position of the nose tip. Units: m. */
      const dealii::Point<dim> &
      initial_tip() const
      {
        return tip_0;
      }
      /** Initial velocity (striking velocity along the flight direction).
       * Units: m/s. */
      const dealii::Tensor<1, dim> &
      initial_velocity() const
      {
        return v_0;
      }
      /** Radius of a sphere about the body's middle that holds it. */
      double bounding_radius() const;

      /**
       * Signed distance of @p x to the surface of the projectile whose nose
       * tip is at @p tip (negative inside) and the outward unit normal at
       * the closest surface point.
       */
      double signed_distance(const dealii::Point<dim> &x,
                             const dealii::Point<dim> &tip,
                             dealii::Tensor<1, dim>   &normal) const;

      /** The body's middle on the axis, for tip @p tip. */
      dealii::Point<dim> centre(const dealii::Point<dim> &tip) const;

    private:
      ProjectileShape        body;
      double                 total_mass;
      dealii::Tensor<1, dim> e, v_0;
      dealii::Point<dim>     tip_0;
    };
  } // namespace Contact
} // namespace Spall

#endif
