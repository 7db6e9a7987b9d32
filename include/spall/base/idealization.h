#ifndef spall_base_idealization_h
#define spall_base_idealization_h

#include <string>

namespace Spall
{
  /**
   * How the model's coordinates map to the physical body. In 2D, plane
   * strain has coordinates (x, y), unit thickness and F_zz = 1;
   * axisymmetric has coordinates (r, z), volumes 2 pi r dA and hoop
   * stretch F_θθ = r/R.
   */
  enum class Idealization
  {
    three_dimensional,
    plane_strain,
    axisymmetric
  };

  /** "3d", "plane strain" or "axisymmetric". */
  inline std::string
  to_string(const Idealization idealization)
  {
    switch (idealization)
      {
        case Idealization::three_dimensional:
          return "3d";
        case Idealization::plane_strain:
          return "plane strain";
        case Idealization::axisymmetric:
          return "axisymmetric";
      }
    return "";
  }
} // namespace Spall

#endif
