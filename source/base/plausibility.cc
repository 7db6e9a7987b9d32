#include <spall/base/plausibility.h>

#include <sstream>

namespace Spall
{
  void
  check_usual_range(Warnings          &warnings,
                    const std::string &entry,
                    const double       value,
                    const double       lower,
                    const double       upper,
                    const std::string &unit,
                    const std::string &of_what)
  {
    if (value >= lower && value <= upper)
      return;
    const std::string  space = unit.empty() ? "" : " ";
    std::ostringstream message;
    message << value << space << unit << " is outside the usual range for "
            << of_what << ", " << lower << " to " << upper << space << unit;
    warnings.emplace_back(entry, message.str());
  }
} // namespace Spall
