#include <deal.II/base/exceptions.h>

#include <spall/efg/kernel.h>

#include <cmath>
#include <stdexcept>

namespace Spall
{
  namespace EFG
  {
    KernelType
    kernel_type_from_name(const std::string &name)
    {
      if (name == "exponential")
        return KernelType::exponential;
      if (name == "cubic spline")
        return KernelType::cubic_spline;
      throw std::invalid_argument(
        "Unknown MLS kernel \"" + name +
        "\". The allowed names are: " + kernel_type_names() + ".");
    }



    std::string
    kernel_type_names()
    {
      return "exponential|cubic spline";
    }



    void
    Kernel::evaluate(const double q, double &w, double &dw_dq) const
    {
      Assert(q >= 0,
             dealii::ExcMessage("The normalised distance q must be >= 0."));
      w     = 0;
      dw_dq = 0;
      if (!(q < 1))
        return;

      switch (type)
        {
          case KernelType::exponential:
            {
              Assert(exponential_shape > 0,
                     dealii::ExcMessage("The exponential kernel's shape "
                                        "parameter must be > 0."));
              const double inv_alpha2 =
                1. / (exponential_shape * exponential_shape);
              // The offset exp(-1/alpha^2) makes w vanish at q = 1; dividing
              // by 1 - offset makes w(0) = 1.
              const double offset = std::exp(-inv_alpha2);
              const double scale  = 1. / (1. - offset);
              const double e      = std::exp(-q * q * inv_alpha2);
              w                   = (e - offset) * scale;
              dw_dq               = -2. * q * inv_alpha2 * e * scale;
              break;
            }
          case KernelType::cubic_spline:
            {
              if (q <= 0.5)
                {
                  w     = 2. / 3. - 4. * q * q + 4. * q * q * q;
                  dw_dq = -8. * q + 12. * q * q;
                }
              else
                {
                  const double t = 1. - q;
                  // 4/3 (1 - q)^3, the same polynomial as in the header.
                  w     = 4. / 3. * t * t * t;
                  dw_dq = -4. * t * t;
                }
              break;
            }
        }
    }
  } // namespace EFG
} // namespace Spall
