#ifndef spall_scene_scene_h
#define spall_scene_scene_h

#include <deal.II/base/parameter_handler.h>

#include <spall/base/input_error.h>

#include <functional>
#include <string>
#include <vector>

namespace Spall
{
  /**
   * What kind of parameter file a ParameterFile reads: the entries it may
   * hold, and how its messages name it. A scene is one kind; the parameter
   * file of `spall material-point` is another.
   */
  struct ParameterFileKind
  {
    /** Declares every entry such a file may hold. */
    std::function<void(dealii::ParameterHandler &)> declare_parameters;
    /** What messages call such a file, e.g. "scene file". */
    std::string description;
    /**
     * The command that lists every entry, named in messages about unknown
     * entries, e.g. "spall --print-parameters".
     */
    std::string listing_command;
    /**
     * Declares the entries that depend on values of the file (the
     * subsections of the regions Material/Regions names), or empty. The
     * file is then parsed twice: once leniently to read those values, and
     * strictly after this has declared what they call for.
     */
    std::function<void(dealii::ParameterHandler &)> declare_dependent;
  };

  /**
   * A parameter file parsed once, with the command-line overrides, against
   * the entries of a ParameterFileKind. It can say where in the file an
   * entry was set, so that errors found later, by the classes that parse
   * their part, still point at a file and a line.
   */
  class ParameterFile
  {
  public:
    /**
     * Read and parse @p filename, then apply @p overrides
     * ("Subsection/Entry=value", applied in order). Throws InputError with
     * a message that names the file, the line and the entry.
     */
    ParameterFile(const ParameterFileKind        &kind,
                  const std::string              &filename,
                  const std::vector<std::string> &overrides);

    /**
     * Parse @p text, called @p name in messages (e.g. an embedded file),
     * then apply @p overrides. Throws as the constructor above.
     */
    ParameterFile(const ParameterFileKind        &kind,
                  const std::string              &name,
                  const std::string              &text,
                  const std::vector<std::string> &overrides);

    /**
     * The text of @p filename. Throws InputError, calling the file
     * @p description ("scene file"), if it cannot be read.
     */
    static std::string read_text(const std::string &filename,
                                 const std::string &description);

    /** The name of the file read. */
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

    /**
     * "file:line" where @p entry ("Subsection/Entry") was set, "--set" if an
     * override set it last, or "file (default value)" if it was not set.
     */
    std::string location(const std::string &entry) const;

    /** Format @p error as "location: entry: message". */
    std::string describe(const InputError &error) const;

    /**
     * Every entry as "Subsection/Entry = value", defaults included, in
     * declaration order: what the run is, whatever file and overrides
     * said it (a checkpoint compares them with the resuming run's).
     */
    std::vector<std::string> entries() const;

    /** The parameters; subsystems parse their part from here. */
    mutable dealii::ParameterHandler prm;

  private:
    /**
     * Apply @p overrides to prm; with @p lenient skip those that name no
     * declared entry or give a bad value.
     */
    void apply_overrides(const ParameterFileKind        &kind,
                         const std::vector<std::string> &overrides,
                         const bool                      lenient);

    /** Whether Material/Regions names the region @p name. */
    bool region_is_named(const std::string &name) const;

    std::string              filename;
    std::string              input_text;
    std::vector<std::string> set_overrides;
  };



  /**
   * Everything a run needs, parsed once from a parameter file (doc/design.md
   * §2). The Scene declares the entries of every configurable class through
   * their static declare_parameters(), parses the file and the command-line
   * overrides, and can say where in the file an entry was set.
   */
  class Scene : public ParameterFile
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

    /** The kind of file a scene is: its entries, "scene file". */
    static const ParameterFileKind &file_kind();

    /** The embedded default scene (a parameter file). */
    static const std::string &default_scene_text();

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

  private:
    unsigned int dim = 3;
    std::string  discretization_name;
  };
} // namespace Spall

#endif
