#include <spall/base/point_string.h>

#include <sstream>

namespace Spall
{
  std::string
  point_string(const double *x, const unsigned int n)
  {
    std::ostringstream out;
    out.precision(6);
    out << '(';
    for (unsigned int d = 0; d < n; ++d)
      out << (d > 0 ? ", " : "") << x[d];
    out << ')';
    return out.str();
  }
} // namespace Spall
