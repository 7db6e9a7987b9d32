#ifndef spall_scene_study_parameters_h
#define spall_scene_study_parameters_h

#include <deal.II/base/parameter_handler.h>

#include <optional>
#include <string>
#include <vector>

namespace Spall
{
  /**
   * Parameters of subsection "Study": what `spall study` (the
   * accuracy-cost study) runs and measures. A normal run accepts and
   * ignores them.
   *
   * Declared here, with the scene, for the reason SweepParameters is: the
   * scene declares every entry a scene file may hold, and study/ is above
   * scene/ (doc/architecture.md).
   */
  struct StudyParameters
  {
    /** The discretisations, each one series; empty: the scene's own. */
    std::vector<std::string> discretizations;
    /** The entry that sets the resolution, "Sub/Entry". */
    std::string resolution_entry;
    /** Its values, one run each per series; >= 3, each > 0. Units: m. */
    std::vector<double> spacings;
    /** The entry that sets the EFG zone of a coupled run; empty: none. */
    std::string zone_entry;
    /**
     * Values of the zone entry, one series each for Discretization =
     * coupled; empty: the scene's zone only.
     */
    std::vector<std::string> zone_values;
    /**
     * What is measured: "summary:KEY" (a number of summary.json, e.g.
     * summary:projectile.residual_velocity) or "probe peak:COLUMN" (the
     * largest |COLUMN| of probes.csv, e.g. probe peak:p0_sxx).
     */
    std::string quantity;
    /** The exact value of the quantity; none: Richardson extrapolation. */
    std::optional<double> analytic_value;

    static void declare_parameters(dealii::ParameterHandler &prm);

    /**
     * Read subsection "Study" of @p prm. Throws InputError naming the entry
     * for fewer than three spacings or one that is not positive or given
     * twice, an unknown discretisation, a quantity of neither form, or an
     * analytic value that is not a finite number.
     */
    void parse_parameters(dealii::ParameterHandler &prm);
  };
} // namespace Spall

#endif
