#include <deal.II/base/utilities.h>

#include <spall/base/input_error.h>
#include <spall/base/number_list.h>
#include <spall/scene/study_parameters.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>

namespace Spall
{
  void
  StudyParameters::declare_parameters(dealii::ParameterHandler &prm)
  {
    prm.enter_subsection("Study");
    {
      prm.declare_entry(
        "Discretizations",
        "",
        dealii::Patterns::List(
          dealii::Patterns::Selection("efg|fe|coupled"), 0, 3, ","),
        "The discretisations that `spall study SCENE.prm` runs, one series "
        "each (coupled: one per Zone values), comma separated. Empty: the "
        "scene's Discretization.");
      prm.declare_entry(
        "Resolution entry",
        "Geometry/Particle spacing",
        dealii::Patterns::Anything(),
        "The entry that Spacings sets, 'Sub/Entry': "
        "Geometry/Particle spacing for a box, Geometry/Mesh/Mesh size for a "
        "gmsh .geo.");
      prm.declare_entry(
        "Spacings",
        "",
        dealii::Patterns::List(dealii::Patterns::Double(0),
                               0,
                               dealii::Patterns::List::max_int_value,
                               ","),
        "The resolutions of the study: Resolution entry set to each, one run "
        "per series and value; at least 3 (the three finest give the "
        "Richardson extrapolation), each > 0, no two equal. Units: m.");
      prm.declare_entry(
        "Zone entry",
        "Coupling/Zone upper corner",
        dealii::Patterns::Anything(),
        "The entry that Zone values sets in the coupled series, "
        "'Sub/Entry'.");
      prm.declare_entry(
        "Zone values",
        "",
        dealii::Patterns::Anything(),
        "Values of Zone entry separated by ';', one coupled series each "
        "(e.g. '0.05, 1; 0.075, 1' for Zone upper corner, m). Empty: the "
        "scene's zone.");
      prm.declare_entry(
        "Quantity of interest",
        "summary:projectile.residual_velocity",
        dealii::Patterns::Anything(),
        "What the study measures: 'summary:KEY', a number of each run's "
        "summary.json (e.g. summary:projectile.residual_velocity, m/s), or "
        "'probe peak:COLUMN', the largest |COLUMN| of probes.csv (e.g. "
        "probe peak:p0_sxx, Pa). Units: those of the quantity.");
      prm.declare_entry(
        "Analytic value",
        "",
        dealii::Patterns::Anything(),
        "The exact value of the quantity of interest, if the scene has one "
        "(e.g. rho c V for the peak stress of the wave bar); empty: the "
        "error is measured against the Richardson extrapolation of the "
        "three finest runs. Units: those of the quantity.");
    }
    prm.leave_subsection();
  }



  void
  StudyParameters::parse_parameters(dealii::ParameterHandler &prm)
  {
    prm.enter_subsection("Study");
    const std::string list  = prm.get("Discretizations");
    resolution_entry        = prm.get("Resolution entry");
    const std::string h     = prm.get("Spacings");
    zone_entry              = prm.get("Zone entry");
    const std::string zones = prm.get("Zone values");
    quantity = dealii::Utilities::trim(prm.get("Quantity of interest"));
    const std::string exact =
      dealii::Utilities::trim(prm.get("Analytic value"));
    prm.leave_subsection();

    discretizations = dealii::Utilities::split_string_list(list, ',');
    discretizations.erase(std::remove(discretizations.begin(),
                                      discretizations.end(),
                                      std::string()),
                          discretizations.end());
    for (std::size_t i = 0; i < discretizations.size(); ++i)
      if (std::find(discretizations.begin(),
                    discretizations.begin() + i,
                    discretizations[i]) != discretizations.begin() + i)
        throw InputError("Study/Discretizations",
                         discretizations[i] + " is given twice");

    const std::string spacing_entry = "Study/Spacings";
    spacings                        = parse_number_list(h, spacing_entry, true);
    for (std::size_t i = 0; i < spacings.size(); ++i)
      {
        if (!(spacings[i] > 0))
          throw InputError(spacing_entry, "a spacing must be > 0 m");
        if (std::find(spacings.begin(), spacings.begin() + i, spacings[i]) !=
            spacings.begin() + i)
          throw InputError(spacing_entry,
                           "a spacing is given twice; give each once");
      }
    if (spacings.size() < 3)
      throw InputError(spacing_entry,
                       "spall study needs at least 3 spacings (the three "
                       "finest give the Richardson extrapolation and the "
                       "observed order), " +
                         std::to_string(spacings.size()) + " given");

    zone_values.clear();
    for (const std::string &z :
         dealii::Utilities::split_string_list(zones, ';'))
      if (!z.empty())
        zone_values.push_back(z);

    if (quantity.rfind("summary:", 0) != 0 &&
        quantity.rfind("probe peak:", 0) != 0)
      throw InputError("Study/Quantity of interest",
                       "'" + quantity +
                         "' is neither 'summary:KEY' nor 'probe peak:COLUMN'");
    if (quantity.substr(quantity.find(':') + 1).empty())
      throw InputError("Study/Quantity of interest",
                       "'" + quantity + "' names no key or column");

    analytic_value.reset();
    if (!exact.empty())
      {
        char        *end   = nullptr;
        const double value = std::strtod(exact.c_str(), &end);
        if (end != exact.c_str() + exact.size() || !std::isfinite(value))
          throw InputError("Study/Analytic value",
                           "'" + exact + "' is not a finite number");
        analytic_value = value;
      }
  }
} // namespace Spall
