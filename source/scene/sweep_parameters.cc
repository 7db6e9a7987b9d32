#include <deal.II/base/utilities.h>

#include <spall/base/input_error.h>
#include <spall/base/number_list.h>
#include <spall/scene/sweep_parameters.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <sstream>

namespace Spall
{
  void
  SweepParameters::declare_parameters(dealii::ParameterHandler &prm)
  {
    prm.enter_subsection("Sweep");
    {
      prm.declare_entry(
        "Striking velocities",
        "",
        dealii::Patterns::List(dealii::Patterns::Double(0),
                               0,
                               dealii::Patterns::List::max_int_value,
                               ","),
        "The striking velocities of `spall sweep SCENE.prm`, comma "
        "separated: one run of the scene per velocity, with "
        "Projectile/Striking velocity set to it, into "
        "<Output directory>/v<velocity>/. Each > 0, no two equal. Empty: "
        "none (spall sweep refuses such a scene; a normal run ignores this "
        "subsection). Units: m/s.");
      prm.declare_entry(
        "Experimental data",
        "",
        dealii::Patterns::Anything(),
        "A CSV file of measured points to draw in sweep.png beside the "
        "runs (they do not enter the fit): a header line with the columns "
        "striking_velocity, residual_velocity, citation (in any order, "
        "other columns ignored; a unit in brackets after the name is "
        "allowed), then one point per line, velocities in m/s, the "
        "citation of its source in the legend. A relative path is taken "
        "relative to the scene file. None is shipped with Spall. Empty: "
        "none.");
      prm.declare_entry(
        "Reference ballistic limit band",
        "",
        dealii::Patterns::List(dealii::Patterns::Double(0), 0, 2, ","),
        "Two numbers, lower, upper: a reference ballistic-limit band drawn "
        "as a labelled shaded band in sweep.png and written to sweep.json; "
        "empty: none. For the Hanchak et al. (1992) 48 MPa slab (178 mm, "
        "struck by the 25.4 mm, 0.50 kg, CRH 3.0 projectile) the empirical "
        "formulas of DOE-STD-3014 appendix C (modified NDRC penetration, "
        "modified NDRC and Degen perforation thickness) give a ballistic "
        "limit of roughly 350-375 m/s: set 350, 375 (such formulas scatter "
        "by about 20-30 %). Units: m/s.");
      prm.declare_entry("Reference band label",
                        "reference ballistic limit",
                        dealii::Patterns::Anything(),
                        "The legend label of the reference band in "
                        "sweep.png, e.g. 'Hanchak 48 MPa, modified NDRC / "
                        "Degen (DOE-STD-3014)'.");
    }
    prm.leave_subsection();
  }



  namespace
  {
    /**
     * The numbers of the comma-separated list @p text of @p entry (its
     * pattern has checked that each is a number >= 0).
     */
    std::vector<double>
    numbers(const std::string &text, const std::string &entry)
    {
      return parse_number_list(text, entry, true);
    }



    std::string
    velocity_string(const double v)
    {
      std::ostringstream s;
      s << v;
      return s.str();
    }
  } // namespace



  void
  SweepParameters::parse_parameters(dealii::ParameterHandler &prm,
                                    const std::string        &scene_directory)
  {
    prm.enter_subsection("Sweep");
    const std::string velocities = prm.get("Striking velocities");
    const std::string data       = prm.get("Experimental data");
    const std::string band       = prm.get("Reference ballistic limit band");
    reference_band_label         = prm.get("Reference band label");
    prm.leave_subsection();

    const std::string velocity_entry = "Sweep/Striking velocities";
    striking_velocities              = numbers(velocities, velocity_entry);
    for (std::size_t i = 0; i < striking_velocities.size(); ++i)
      {
        const double v = striking_velocities[i];
        if (!(v > 0))
          throw InputError(velocity_entry,
                           "a striking velocity must be > 0 m/s, not " +
                             velocity_string(v));
        if (std::find(striking_velocities.begin(),
                      striking_velocities.begin() + i,
                      v) != striking_velocities.begin() + i)
          throw InputError(velocity_entry,
                           velocity_string(v) +
                             " m/s is given twice; give each velocity once");
      }

    const std::string band_entry = "Sweep/Reference ballistic limit band";
    const auto        limits     = numbers(band, band_entry);
    reference_band.reset();
    if (limits.size() == 1)
      throw InputError(band_entry,
                       "give two numbers, lower, upper (m/s), or nothing");
    if (limits.size() == 2)
      {
        if (!(limits[0] < limits[1]))
          throw InputError(band_entry,
                           "the lower limit " + velocity_string(limits[0]) +
                             " m/s must be below the upper one " +
                             velocity_string(limits[1]) + " m/s");
        reference_band = std::make_pair(limits[0], limits[1]);
      }

    experimental_data.clear();
    const std::string file = dealii::Utilities::trim(data);
    if (!file.empty())
      {
        std::filesystem::path path(file);
        if (path.is_relative() && !scene_directory.empty())
          path = std::filesystem::path(scene_directory) / path;
        if (!std::filesystem::is_regular_file(path))
          throw InputError("Sweep/Experimental data",
                           "cannot open the CSV file '" + path.string() +
                             "' (a relative path is taken relative to the "
                             "scene file)");
        experimental_data = path.string();
      }
  }
} // namespace Spall
