#include <deal.II/base/utilities.h>

#include <spall/base/input_error.h>
#include <spall/base/number_list.h>
#include <spall/contact/projectile.h>

#include <algorithm>
#include <cmath>
#include <sstream>

namespace Spall
{
  namespace Contact
  {
    double
    ProjectileParameters::stable_damping(const double step_ratio) const
    {
      const double r = step_ratio;
      return std::max(0.0,
                      (4 - 4 * r * r - penalty_factor) /
                        (4 * std::sqrt(penalty_factor)));
    }



    double
    ProjectileParameters::stable_step_ratio() const
    {
      return std::sqrt(std::max(
        0.0,
        (4 - penalty_factor - 4 * contact_damping * std::sqrt(penalty_factor)) /
          4));
    }



    void
    ProjectileParameters::declare_parameters(dealii::ParameterHandler &prm)
    {
      prm.enter_subsection("Projectile");
      {
        prm.declare_entry(
          "Nose shape",
          "ogive",
          dealii::Patterns::Selection("ogive|hemispherical|flat|sphere"),
          "Shape of the rigid projectile: a body of revolution with a "
          "tangent-ogive (Caliber radius head), hemispherical or flat nose "
          "and a cylindrical shank, or a sphere of the Diameter (its "
          "Length is then the diameter). Read when Effects/Contact = true.");
        prm.declare_entry("Diameter",
                          "0.0254",
                          dealii::Patterns::Double(0),
                          "Shank diameter. Units: m.");
        prm.declare_entry("Length",
                          "0.1436",
                          dealii::Patterns::Double(0),
                          "Length from the nose tip to the base, at least "
                          "the nose length. Units: m.");
        prm.declare_entry(
          "Caliber radius head",
          "3.0",
          dealii::Patterns::Double(0.5),
          "Ogive radius over the diameter (CRH, psi) of an ogive nose; 0.5 "
          "is a hemisphere. Dimensionless.");
        prm.declare_entry(
          "Mass",
          "0.5",
          dealii::Patterns::Double(0),
          "Mass of the projectile; 0: Density times the volume. In plane "
          "strain, per metre of thickness (the projectile is then a rod of "
          "this profile). Units: kg (plane strain: kg/m).");
        prm.declare_entry("Density",
                          "7850",
                          dealii::Patterns::Double(0),
                          "Density, used when Mass = 0. Units: kg/m^3.");
        prm.declare_entry(
          "Striking velocity",
          "434",
          dealii::Patterns::Double(0),
          "Speed of the projectile at t = 0, along the flight direction "
          "turned by the obliquity. Units: m/s.");
        prm.declare_entry(
          "Nose position",
          "",
          dealii::Patterns::Anything(),
          "Position of the nose tip at t = 0, dim values (x, y[, z]); empty: "
          "the origin (the impact point of the shipped slab meshes). "
          "Units: m.");
        prm.declare_entry(
          "Flight direction",
          "",
          dealii::Patterns::Anything(),
          "Direction of flight at zero obliquity (normally the inward "
          "normal of the struck face), dim values; empty: +z in 3D, +y in "
          "2D (the axis of an axisymmetric model). Dimensionless.");
        prm.declare_entry(
          "Obliquity",
          "0",
          dealii::Patterns::Double(-89, 89),
          "Angle between the velocity and the flight direction, turned "
          "towards +x (towards +y if the flight direction is along x); 0 in "
          "an axisymmetric model. Units: degrees.");
        prm.declare_entry(
          "Yaw",
          "0",
          dealii::Patterns::Double(-89, 89),
          "Angle between the projectile's axis and its velocity, in the "
          "plane of the obliquity; 0 in an axisymmetric model. Units: "
          "degrees.");
        prm.declare_entry(
          "Prescribed path",
          "false",
          dealii::Patterns::Bool(),
          "Move the projectile at its initial velocity whatever the forces "
          "(a benchmark mode: the contact forces still act on the target, "
          "their work on the projectile is external work).");
        prm.declare_entry(
          "Penalty factor",
          "0.5",
          dealii::Patterns::Double(0, 0.5),
          "Contact stiffness of a target point of mass m at the step dt: "
          "k = factor * m / dt^2. The step's stability allows the sum "
          "(omega_max dt)^2 + factor < 4; the automatic step has "
          "(omega_max dt)^2 <= 3.24; a particle's contact points share its "
          "mass, so their springs add up to one. Larger is stiffer (less "
          "interpenetration). Dimensionless.");
        prm.declare_entry(
          "Contact damping",
          "0",
          dealii::Patterns::Double(0, 1),
          "Viscous damping of the normal contact, as a fraction of the "
          "critical damping 2 sqrt(k m) of each target point's penalty "
          "spring: 0 is an elastic contact (a free point rebounds from the "
          "projectile at twice their relative speed: right for the rebound "
          "of a sphere), 1 a perfectly plastic one (the point is pushed "
          "ahead at the projectile's speed instead of bouncing off it, as "
          "the crushed material in front of a penetrator is). The normal "
          "force never pulls. The damping's work is part of the contact "
          "energy. Dimensionless, in [0, 1].");
        prm.declare_entry(
          "End at exit",
          "false",
          dealii::Patterns::Bool(),
          "End the run (status 'completed') at the first step at which the "
          "projectile has perforated the target: its base has passed the "
          "back face and no target point touches it. The residual velocity "
          "is then final (a rigid body in free flight), and the time to End "
          "time is not spent on the debris. The summary says when the run "
          "ended.");
        prm.declare_entry(
          "Friction coefficient",
          "0",
          dealii::Patterns::Double(0),
          "Coulomb friction coefficient between projectile and target, "
          "used when Effects/Friction = true. Dimensionless.");
      }
      prm.leave_subsection();
    }



    namespace
    {
      std::vector<double>
      parse_vector(const std::string &text,
                   const unsigned int dim,
                   const std::string &entry)
      {
        const std::vector<double> x = parse_number_list(text, entry);
        if (x.size() != dim)
          throw InputError(entry,
                           "expected " + std::to_string(dim) + " values (x, y" +
                             (dim == 3 ? ", z" : "") + "), got " +
                             std::to_string(x.size()));
        return x;
      }
    } // namespace



    void
    ProjectileParameters::parse_parameters(dealii::ParameterHandler &prm,
                                           const unsigned int        dim,
                                           const bool axisymmetric,
                                           const bool friction_on)
    {
      prm.enter_subsection("Projectile");
      nose_shape                 = parse_nose_shape(prm.get("Nose shape"));
      diameter                   = prm.get_double("Diameter");
      length                     = prm.get_double("Length");
      caliber_radius_head        = prm.get_double("Caliber radius head");
      mass                       = prm.get_double("Mass");
      density                    = prm.get_double("Density");
      striking_velocity          = prm.get_double("Striking velocity");
      const std::string position = prm.get("Nose position");
      const std::string flight   = prm.get("Flight direction");
      obliquity                  = prm.get_double("Obliquity");
      yaw                        = prm.get_double("Yaw");
      prescribed_path            = prm.get_bool("Prescribed path");
      penalty_factor             = prm.get_double("Penalty factor");
      contact_damping            = prm.get_double("Contact damping");
      end_at_exit                = prm.get_bool("End at exit");
      friction = friction_on ? prm.get_double("Friction coefficient") : 0.0;
      prm.leave_subsection();
      this->axisymmetric = axisymmetric;

      if (!(diameter > 0))
        throw InputError("Projectile/Diameter", "must be positive");
      if (!(mass > 0) && !(density > 0))
        throw InputError("Projectile/Mass",
                         "Mass = 0 takes the mass from Density, which is 0 "
                         "too; set one of them");
      if (!(penalty_factor > 0))
        throw InputError("Projectile/Penalty factor",
                         "must be positive (allowed: (0, 0.5])");
      nose_position =
        position.empty()
          ? std::vector<double>(dim, 0.0)
          : parse_vector(position, dim, "Projectile/Nose position");
      if (flight.empty())
        {
          direction          = std::vector<double>(dim, 0.0);
          direction[dim - 1] = dim == 3 ? 1.0 : 0.0;
          direction[1]       = dim == 2 ? 1.0 : direction[1];
        }
      else
        direction = parse_vector(flight, dim, "Projectile/Flight direction");
      double norm = 0;
      for (const double d : direction)
        norm += d * d;
      if (!(norm > 0))
        throw InputError("Projectile/Flight direction",
                         "must not be the zero vector");
      for (double &d : direction)
        d /= std::sqrt(norm);
      if (axisymmetric)
        {
          if (obliquity != 0 || yaw != 0)
            throw InputError("Projectile/Obliquity",
                             "an axisymmetric model is struck along its "
                             "axis: Obliquity and Yaw must be 0 (use a 3D "
                             "model for oblique impact)");
          if (std::abs(direction[1]) != 1.0 || nose_position[0] != 0)
            throw InputError("Projectile/Flight direction",
                             "an axisymmetric projectile flies along the "
                             "axis r = 0: Flight direction = 0, 1 (or 0, "
                             "-1) and a Nose position with r = 0");
        }
      try
        {
          ProjectileShape(nose_shape, diameter, length, caliber_radius_head);
        }
      catch (const std::invalid_argument &e)
        {
          throw InputError("Projectile/Length", e.what());
        }
    }



    template <int dim>
    Projectile<dim>::Projectile(const ProjectileParameters &p)
      : body(p.nose_shape, p.diameter, p.length, p.caliber_radius_head)
    {
      dealii::Tensor<1, dim> d, q;
      for (unsigned int i = 0; i < dim; ++i)
        {
          d[i]     = p.direction[i];
          tip_0[i] = p.nose_position[i];
        }
      // The plane of obliquity and yaw: the flight direction and the
      // coordinate axis x (y if the flight is along x) made normal to it.
      q[std::abs(d[0]) > 0.9 ? 1 : 0] = 1.0;
      q -= (q * d) * d;
      q /= q.norm();
      const double theta = p.obliquity * M_PI / 180;
      const double psi   = (p.obliquity + p.yaw) * M_PI / 180;
      v_0 = p.striking_velocity * (std::cos(theta) * d + std::sin(theta) * q);
      e   = std::cos(psi) * d + std::sin(psi) * q;
      // Plane strain: a rod of this outline, per metre of thickness.
      total_mass = p.mass > 0 ? p.mass
                   : (dim == 2 && !p.axisymmetric)
                     ? p.density * body.profile_area()
                     : p.density * body.volume();
    }



    template <int dim>
    double
    Projectile<dim>::bounding_radius() const
    {
      return std::hypot(0.5 * body.length(), 0.5 * body.diameter());
    }



    template <int dim>
    dealii::Point<dim>
    Projectile<dim>::centre(const dealii::Point<dim> &tip) const
    {
      return tip - 0.5 * body.length() * e;
    }



    template <int dim>
    double
    Projectile<dim>::signed_distance(const dealii::Point<dim> &x,
                                     const dealii::Point<dim> &tip,
                                     dealii::Tensor<1, dim>   &normal) const
    {
      const dealii::Tensor<1, dim> r      = x - tip;
      const double                 zeta   = -(r * e);
      dealii::Tensor<1, dim>       radial = r + zeta * e;
      const double                 rho    = radial.norm();
      const SurfacePoint           s      = body.closest(zeta, rho);
      if (rho > 1e-14 * body.diameter())
        radial /= rho;
      else
        radial = dealii::Tensor<1, dim>();
      normal = -s.normal_zeta * e + s.normal_rho * radial;
      return s.distance;
    }



    template class Projectile<2>;
    template class Projectile<3>;
  } // namespace Contact
} // namespace Spall
