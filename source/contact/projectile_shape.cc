#include <spall/contact/projectile_shape.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace Spall
{
  namespace Contact
  {
    NoseShape
    parse_nose_shape(const std::string &name)
    {
      if (name == "ogive")
        return NoseShape::ogive;
      if (name == "hemispherical")
        return NoseShape::hemispherical;
      if (name == "flat")
        return NoseShape::flat;
      if (name == "sphere")
        return NoseShape::sphere;
      throw std::invalid_argument("unknown nose shape '" + name +
                                  "'; allowed: ogive, hemispherical, flat, "
                                  "sphere");
    }



    std::string
    to_string(const NoseShape shape)
    {
      switch (shape)
        {
          case NoseShape::ogive:
            return "ogive";
          case NoseShape::hemispherical:
            return "hemispherical";
          case NoseShape::flat:
            return "flat";
          default:
            return "sphere";
        }
    }



    ProjectileShape::ProjectileShape(const NoseShape nose_shape,
                                     const double    diameter,
                                     const double    length,
                                     const double    caliber_radius_head)
      : shape(nose_shape)
      , a(0.5 * diameter)
    {
      if (!(diameter > 0))
        throw std::invalid_argument("the diameter must be positive");
      switch (shape)
        {
          case NoseShape::ogive:
            if (!(caliber_radius_head >= 0.5))
              throw std::invalid_argument(
                "an ogive nose needs a caliber-radius-head of at least 0.5 "
                "(0.5 is a hemisphere)");
            s    = caliber_radius_head * diameter;
            nose = std::sqrt(s * s - (s - a) * (s - a));
            break;
          case NoseShape::hemispherical:
          case NoseShape::sphere:
            s    = a;
            nose = a;
            break;
          case NoseShape::flat:
            s    = 0;
            nose = 0;
            break;
        }
      total_length = (shape == NoseShape::sphere ? diameter : length);
      if (!(total_length >= nose) || !(total_length > 0))
        throw std::invalid_argument("the length must be at least the nose "
                                    "length, " +
                                    std::to_string(nose) + " m");
    }



    namespace
    {
      /** A candidate closest point and the outward normal there. */
      struct Candidate
      {
        double zeta, rho, n_zeta, n_rho;
      };

      double
      distance2(const double z, const double r, const Candidate &c)
      {
        return (z - c.zeta) * (z - c.zeta) + (r - c.rho) * (r - c.rho);
      }

      /** Closest point of the segment from (z0, r0) to (z1, r1), normal n. */
      Candidate
      on_segment(const double z,
                 const double r,
                 const double z0,
                 const double r0,
                 const double z1,
                 const double r1,
                 const double n_zeta,
                 const double n_rho)
      {
        const double dz = z1 - z0, dr = r1 - r0;
        const double l2 = dz * dz + dr * dr;
        const double t =
          l2 > 0 ? std::clamp(((z - z0) * dz + (r - r0) * dr) / l2, 0.0, 1.0)
                 : 0.0;
        return {z0 + t * dz, r0 + t * dr, n_zeta, n_rho};
      }

      /**
       * Closest point of the arc of the circle (centre (zc, rc), radius s)
       * between the angles [theta0, theta1] (radians, theta0 < theta1).
       */
      Candidate
      on_arc(const double z,
             const double r,
             const double zc,
             const double rc,
             const double s,
             const double theta0,
             const double theta1)
      {
        double theta = std::atan2(r - rc, z - zc);
        if (!(theta >= theta0 && theta <= theta1))
          {
            // The nearer end of the arc.
            const Candidate c0 = {zc + s * std::cos(theta0),
                                  rc + s * std::sin(theta0),
                                  std::cos(theta0),
                                  std::sin(theta0)};
            const Candidate c1 = {zc + s * std::cos(theta1),
                                  rc + s * std::sin(theta1),
                                  std::cos(theta1),
                                  std::sin(theta1)};
            return distance2(z, r, c0) <= distance2(z, r, c1) ? c0 : c1;
          }
        return {zc + s * std::cos(theta),
                rc + s * std::sin(theta),
                std::cos(theta),
                std::sin(theta)};
      }
    } // namespace



    double
    ProjectileShape::radius(const double zeta) const
    {
      if (zeta < 0 || zeta > total_length)
        return 0;
      if (zeta < nose)
        {
          const double t = nose - zeta;
          return std::sqrt(std::max(0.0, s * s - t * t)) - (s - a);
        }
      if (shape == NoseShape::sphere && zeta > total_length - a)
        {
          const double t = zeta - (total_length - a);
          return std::sqrt(std::max(0.0, a * a - t * t));
        }
      return a;
    }



    SurfacePoint
    ProjectileShape::closest(const double z, const double r) const
    {
      Candidate best{0, 0, -1, 0};
      double    best_d2  = std::numeric_limits<double>::max();
      auto      consider = [&](const Candidate &c) {
        const double d2 = distance2(z, r, c);
        if (d2 < best_d2)
          {
            best_d2 = d2;
            best    = c;
          }
      };
      // Nose: an arc from the tip (angle pi - theta_t) up to the shank
      // (angle pi / 2), or the flat face.
      if (shape == NoseShape::flat)
        consider(on_segment(z, r, 0, 0, 0, a, -1, 0));
      else
        {
          const double rc      = a - s;
          const double theta_t = std::atan2(0 - rc, 0 - nose);
          consider(on_arc(z, r, nose, rc, s, 0.5 * M_PI, theta_t));
        }
      // Shank and base (a sphere's tail is an arc).
      const double tail = (shape == NoseShape::sphere ? a : 0.0);
      if (total_length - tail > nose)
        consider(on_segment(z, r, nose, a, total_length - tail, a, 0, 1));
      if (shape == NoseShape::sphere)
        consider(on_arc(z, r, total_length - a, 0, a, 0, 0.5 * M_PI));
      else
        consider(on_segment(z, r, total_length, 0, total_length, a, 1, 0));

      const bool   inside = z >= 0 && z <= total_length && r <= radius(z);
      const double d      = std::sqrt(best_d2);
      SurfacePoint result{inside ? -d : d, best.n_zeta, best.n_rho};
      // Outside a corner the normal is the direction to the point.
      if (!inside && d > 1e-12 * a)
        {
          result.normal_zeta = (z - best.zeta) / d;
          result.normal_rho  = (r - best.rho) / d;
        }
      return result;
    }



    double
    ProjectileShape::volume() const
    {
      // Nose: pi int_0^n (sqrt(s^2 - t^2) - (s - a))^2 dt, t = n - zeta.
      const double n = nose;
      double       v = 0;
      if (n > 0)
        v = M_PI * (s * s * n - n * n * n / 3 -
                    (s - a) * (n * (s - a) + s * s * std::asin(n / s)) +
                    (s - a) * (s - a) * n);
      const double tail = (shape == NoseShape::sphere ? a : 0.0);
      v += M_PI * a * a * (total_length - tail - n);
      if (shape == NoseShape::sphere)
        v += 2.0 / 3.0 * M_PI * a * a * a;
      return v;
    }



    double
    ProjectileShape::profile_area() const
    {
      // Nose: int_0^n (sqrt(s^2 - t^2) - (s - a)) dt, t = n - zeta.
      const double n    = nose;
      double       half = 0;
      if (n > 0)
        half = 0.5 * (n * (s - a) + s * s * std::asin(n / s)) - (s - a) * n;
      const double tail = (shape == NoseShape::sphere ? a : 0.0);
      half += a * (total_length - tail - n);
      if (shape == NoseShape::sphere)
        half += 0.25 * M_PI * a * a;
      return 2 * half;
    }
  } // namespace Contact
} // namespace Spall
