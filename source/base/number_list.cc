#include <deal.II/base/utilities.h>

#include <spall/base/input_error.h>
#include <spall/base/number_list.h>

#include <cmath>

namespace Spall
{
  std::vector<double>
  parse_number_list(const std::string &text,
                    const std::string &entry,
                    const bool         skip_empty)
  {
    std::vector<double> values;
    for (const std::string &part :
         dealii::Utilities::split_string_list(text, ','))
      {
        if (skip_empty && part.empty())
          continue;
        double value = 0;
        try
          {
            value = dealii::Utilities::string_to_double(part);
          }
        catch (...)
          {
            throw InputError(entry, "'" + part + "' is not a number");
          }
        if (!std::isfinite(value))
          throw InputError(entry, "'" + part + "' is not finite");
        values.push_back(value);
      }
    return values;
  }
} // namespace Spall
