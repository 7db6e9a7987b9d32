#include <spall/output/atomic_file.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <locale>
#include <stdexcept>

namespace Spall
{
  namespace Output
  {
    void
    write_atomically(const std::string                         &filename,
                     const std::function<void(std::ostream &)> &writer)
    {
      const std::string tmp_filename = filename + ".tmp";
      try
        {
          std::ofstream out(tmp_filename, std::ios::binary | std::ios::trunc);
          if (!out)
            throw std::runtime_error("Could not open <" + tmp_filename +
                                     "> for writing: " + std::strerror(errno));
          // Numbers in the file must not depend on a global locale.
          out.imbue(std::locale::classic());
          writer(out);
          out.close();
          if (!out)
            throw std::runtime_error("Could not write <" + tmp_filename +
                                     "> (disk full?)");
        }
      catch (...)
        {
          std::remove(tmp_filename.c_str());
          throw;
        }
      if (std::rename(tmp_filename.c_str(), filename.c_str()) != 0)
        {
          const int error = errno;
          std::remove(tmp_filename.c_str());
          throw std::runtime_error("Could not rename <" + tmp_filename +
                                   "> to <" + filename +
                                   ">: " + std::strerror(error));
        }
    }
  } // namespace Output
} // namespace Spall
