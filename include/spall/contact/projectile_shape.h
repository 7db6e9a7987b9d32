#ifndef spall_contact_projectile_shape_h
#define spall_contact_projectile_shape_h

#include <string>

namespace Spall
{
  namespace Contact
  {
    /** The nose of a projectile. */
    enum class NoseShape
    {
      /** Tangent ogive of caliber-radius-head psi (CRH). */
      ogive,
      /** Half sphere (an ogive of psi = 0.5). */
      hemispherical,
      /** Flat face. */
      flat,
      /** A sphere of the projectile's diameter (nose and tail half spheres;
       * the length is the diameter). */
      sphere
    };

    NoseShape   parse_nose_shape(const std::string &name);
    std::string to_string(const NoseShape shape);

    /**
     * The closest point of a projectile's surface to a point, in the
     * meridian half-plane of the body of revolution: zeta is the distance
     * behind the nose tip along the axis, rho the distance from the axis.
     */
    struct SurfacePoint
    {
      /** Signed distance to the surface: negative inside. Units: m. */
      double distance;
      /** Outward unit normal of the surface at the closest point,
       * (zeta, rho) components. */
      double normal_zeta, normal_rho;
    };

    /**
     * A rigid projectile's shape: a body of revolution of diameter D and
     * length L (nose tip to base) with a tangent-ogive (caliber-radius-head
     * psi: ogive radius s = psi D, nose length sqrt(s^2 - (s - D/2)^2)),
     * hemispherical or flat nose and a cylindrical shank, or a sphere. No
     * deal.II here: the contact search calls it for every candidate point.
     */
    class ProjectileShape
    {
    public:
      /**
       * Throws std::invalid_argument for D <= 0, L shorter than the nose
       * (or, for a sphere, L != D is ignored: the length is D), or an ogive
       * with psi < 0.5.
       */
      ProjectileShape(const NoseShape nose,
                      const double    diameter,
                      const double    length,
                      const double    caliber_radius_head);

      /** The signed distance and normal at (zeta, rho), rho >= 0. */
      SurfacePoint closest(const double zeta, const double rho) const;

      /** Radius of the body at @p zeta in [0, length], 0 outside. */
      double radius(const double zeta) const;

      /** Volume of the body. Units: m^3. */
      double volume() const;

      /** Area of the body's outline in a plane through its axis,
       * 2 int R(zeta) dzeta (a plane-strain projectile's area). Units:
       * m^2. */
      double profile_area() const;

      double
      length() const
      {
        return total_length;
      }
      double
      diameter() const
      {
        return 2 * a;
      }
      /** Axial length of the nose (0 for a flat nose). Units: m. */
      double
      nose_length() const
      {
        return nose;
      }
      NoseShape
      nose_shape() const
      {
        return shape;
      }

    private:
      NoseShape shape;
      /** Shank radius, ogive radius, nose length, total length. */
      double a, s, nose, total_length;
    };
  } // namespace Contact
} // namespace Spall

#endif
