#ifndef spall_scene_scene_h
#define spall_scene_scene_h

#include <deal.II/base/parameter_handler.h>

#include <spall/base/input_error.h>

#include <string>
#include <vector>

namespace Spall
{
  /**
   * Everything a run needs, parsed once from a parameter file (DESIGN.md
   * §2). The Scene declares the entries of every configurable class through
   * their static declare_parameters(), parses the file and the command-line
   * overrides, and can say where in the file an entry was set, so that
   * errors found later still point at a file and a line.
   */
  class Scene
  {
  public:
    /**
     * Parse @p filename, or the embedded default scene when it is empty,
     * then apply @p overrides ("Subsection/Entry=value", applied in order).
     * Throws InputError with a message that names the file, the line and
     * the entry.
     */
    Scene(const std::string              &filename,
          const std::vector<std::string> &overrides);

    /** Declare every entry of every subsystem. */
    static void declare_parameters(dealii::ParameterHandler &prm);

    /** The embedded default scene (a parameter file). */
    static const std::string &default_scene_text();

    /** The name of the file read, or "<default scene>". */
    const std::string &
    name() const
    {
      return filename;
    }

    /** The file's text, as read (copied verbatim into the output). */
    const std::string &
    text() const
    {
      return input_text;
    }

    /** The overrides given with --set. */
    const std::vector<std::string> &
    overrides() const
    {
      return set_overrides;
    }

    /** Top-level "Dimension". */
    unsigned int
    dimension() const
    {
      return dim;
    }

    /** Top-level "Discretization". */
    const std::string &
    discretization() const
    {
      return discretization_name;
    }

    /**
     * "file:line" where @p entry ("Subsection/Entry") was set, "--set" if an
     * override set it last, or "file (default value)" if it was not set.
     */
    std::string location(const std::string &entry) const;

    /** Format @p error as "location: entry: message". */
    std::string describe(const InputError &error) const;

    /** The parameters; subsystems parse their part from here. */
    mutable dealii::ParameterHandler prm;

  private:
    std::string              filename;
    std::string              input_text;
    std::vector<std::string> set_overrides;
    unsigned int             dim = 3;
    std::string              discretization_name;
  };
} // namespace Spall

#endif
