#ifndef spall_scene_sweep_parameters_h
#define spall_scene_sweep_parameters_h

#include <deal.II/base/parameter_handler.h>

#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace Spall
{
  /**
   * Parameters of subsection "Sweep": what `spall sweep` runs and draws.
   * A normal run accepts and ignores them.
   *
   * They are declared here, with the scene, rather than in study/ beside the
   * sweep driver that reads them: the scene declares every entry a scene
   * file may hold, and study/ is above scene/ (an include from scene/ into
   * study/ would close a loop, see doc/architecture.md).
   */
  struct SweepParameters
  {
    /**
     * The striking velocities, one run each, in the order given; empty if
     * the scene has none. Each > 0 and no two equal. Units: m/s.
     */
    std::vector<double> striking_velocities;

    /**
     * A CSV file of experimental points (striking_velocity,
     * residual_velocity, citation), resolved against the scene file's
     * directory; empty: none.
     */
    std::string experimental_data;

    /**
     * A reference ballistic-limit band (lower, upper), lower < upper, drawn
     * in sweep.png; none if not set. Units: m/s.
     */
    std::optional<std::pair<double, double>> reference_band;

    /** The band's legend label. */
    std::string reference_band_label;

    static void declare_parameters(dealii::ParameterHandler &prm);

    /**
     * Read subsection "Sweep" of @p prm; a relative Experimental data path
     * is taken relative to @p scene_directory (empty: the working
     * directory). Throws InputError naming the entry for a velocity that is
     * not positive or given twice, a band that is not two increasing
     * numbers, or a data file that does not exist.
     */
    void parse_parameters(dealii::ParameterHandler &prm,
                          const std::string        &scene_directory);
  };
} // namespace Spall

#endif
