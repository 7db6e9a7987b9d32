#ifndef spall_base_plausibility_h
#define spall_base_plausibility_h

#include <spall/base/input_error.h>

#include <string>
#include <vector>

namespace Spall
{
  /**
   * Warnings about input that is valid but implausible: a value the solver
   * can run, outside the range usual for what it describes (a density of
   * 2.4 kg/m^3 for concrete is a unit slip, not a material). Each warning is
   * an InputError, so that it names its entry and can be located in the
   * scene like an error, and so that Output/Strict = true can throw it as
   * one.
   */
  using Warnings = std::vector<InputError>;

  /**
   * Append to @p warnings a warning for @p entry if @p value lies outside
   * [@p lower, @p upper]: "<value> <unit> is outside the usual range for
   * <of_what>, <lower> to <upper> <unit>" (the entry is named where the
   * warning is printed, as for errors).
   */
  void check_usual_range(Warnings          &warnings,
                         const std::string &entry,
                         const double       value,
                         const double       lower,
                         const double       upper,
                         const std::string &unit,
                         const std::string &of_what);
} // namespace Spall

#endif
