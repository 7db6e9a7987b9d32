#include <spall/material/kinematics.h>

#include <sstream>
#include <stdexcept>

namespace Spall
{
  namespace Material
  {
    void
    throw_inverted(const char *who, const double J, const std::size_t point)
    {
      std::ostringstream message;
      message << who << ": inverted material point (det F = " << J << " <= 0)";
      if (point != no_index)
        message << " at index " << point << " of the batch";
      message << "; the mesh or particle arrangement has tangled, usually "
                 "because the time step is too large.";
      throw std::runtime_error(message.str());
    }
  } // namespace Material
} // namespace Spall
