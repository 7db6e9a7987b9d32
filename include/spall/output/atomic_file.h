#ifndef spall_output_atomic_file_h
#define spall_output_atomic_file_h

#include <functional>
#include <ostream>
#include <string>

namespace Spall
{
  namespace Output
  {
    /**
     * Write a file through @p writer into `filename + ".tmp"`, then rename
     * it to @p filename, so that an interrupted write never leaves a half
     * file (deal.II step-83's checkpoints). On any failure the temporary
     * file is removed, the previous @p filename, if any, is left untouched,
     * and std::runtime_error says what failed. The stream uses the classic
     * locale.
     */
    void write_atomically(const std::string                         &filename,
                          const std::function<void(std::ostream &)> &writer);
  } // namespace Output
} // namespace Spall

#endif
