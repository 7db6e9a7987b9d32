#ifndef spall_base_number_list_h
#define spall_base_number_list_h

#include <string>
#include <vector>

namespace Spall
{
  /**
   * The comma-separated numbers of @p text, the value of the entry
   * @p entry. Throws InputError naming the entry for a part that is not a
   * finite number; with @p skip_empty, empty parts (a trailing comma) are
   * left out instead.
   */
  std::vector<double> parse_number_list(const std::string &text,
                                        const std::string &entry,
                                        const bool         skip_empty = false);
} // namespace Spall

#endif
