#ifndef spall_study_material_point_h
#define spall_study_material_point_h

#include <deal.II/base/parameter_handler.h>

#include <spall/scene/scene.h>

#include <iosfwd>
#include <string>

namespace Spall
{
  namespace Study
  {
    /**
     * Declare every entry of a `spall material-point` parameter file:
     * subsection "Material" (as in a scene), "Effects" and "Material point"
     * (PointPathParameters).
     */
    void declare_point_test_parameters(dealii::ParameterHandler &prm);

    /** The kind of parameter file `spall material-point` reads. */
    const ParameterFileKind &point_test_file_kind();

    /**
     * Dynamic increase factor of the strength of concrete of compressive
     * strength @p fc (units: Pa) at @p strain_rate (units: 1/s), CEB-FIP
     * Model Code 1990 as quoted in data/README.md: relative to
     * the static rate 30e-6 /s in compression, 3e-6 /s in tension
     * (@p tension), with the steeper branch above 30 /s. Dimensionless.
     */
    double ceb_fip_dif(double strain_rate, double fc, bool tension);

    /** How a material-point test ended. */
    struct PointTestResult
    {
      /** false: a step failed; the rows computed before it are written. */
      bool completed = true;
      /** Why it failed. */
      std::string message;
    };

    /**
     * Run the material-point test that @p file describes: create the model
     * and check every entry first (InputError, naming the entry, before
     * anything is written), then drive the point along the path at each
     * strain rate and write <prefix>.csv, for a rate sweep
     * <prefix>-dif.csv, and the plots (scripts/plot_material_point.py, run
     * with $SPALL_PYTHON, else /usr/bin/python3, else python3 from the
     * PATH). If no interpreter can import matplotlib, says so on @p err
     * and makes no plot. Progress goes to @p out. Throws
     * std::runtime_error if an output cannot be written or the plot script
     * fails.
     */
    PointTestResult run_point_test(const ParameterFile &file,
                                   std::ostream        &out,
                                   std::ostream        &err);
  } // namespace Study
} // namespace Spall

#endif
