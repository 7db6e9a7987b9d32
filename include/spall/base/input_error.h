#ifndef spall_base_input_error_h
#define spall_base_input_error_h

#include <stdexcept>
#include <string>

namespace Spall
{
  /**
   * An error in what the user asked for, as opposed to a bug. It names the
   * parameter entry responsible (as "Subsection/Entry", or empty when no
   * single entry is), so that the front end can point at the file and line
   * where that entry was set.
   */
  class InputError : public std::runtime_error
  {
  public:
    InputError(const std::string &entry, const std::string &message)
      : std::runtime_error(message)
      , entry_path(entry)
    {}

    /** The entry responsible, e.g. "EFG/Dilation"; may be empty. */
    const std::string &
    entry() const
    {
      return entry_path;
    }

  private:
    std::string entry_path;
  };
} // namespace Spall

#endif
