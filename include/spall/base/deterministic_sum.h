#ifndef spall_base_deterministic_sum_h
#define spall_base_deterministic_sum_h

#include <deal.II/base/mpi.h>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <vector>

namespace Spall
{
  /**
   * Sum of fn(i) over [0, n) on this process, in fixed chunks of 8192 terms
   * combined in order, so that the result does not depend on the number of
   * threads (bit for bit).
   */
  template <typename Function>
  double
  local_deterministic_sum(const unsigned int n, const Function &fn)
  {
    constexpr unsigned int chunk    = 8192;
    const unsigned int     n_chunks = (n + chunk - 1) / chunk;
    std::vector<double>    partial(n_chunks, 0.0);
    tbb::parallel_for(tbb::blocked_range<unsigned int>(0, n_chunks, 1),
                      [&](const tbb::blocked_range<unsigned int> &r) {
                        for (unsigned int c = r.begin(); c < r.end(); ++c)
                          {
                            double     s   = 0;
                            const auto end = std::min(n, (c + 1) * chunk);
                            for (unsigned int i = c * chunk; i < end; ++i)
                              s += fn(i);
                            partial[c] = s;
                          }
                      });
    double sum = 0;
    for (const double s : partial)
      sum += s;
    return sum;
  }



  /**
   * The same over all ranks of @p communicator: each rank's sum in its fixed
   * order, the ranks' sums combined by MPI.
   */
  template <typename Function>
  double
  deterministic_sum(const unsigned int n,
                    const Function    &fn,
                    const MPI_Comm     communicator)
  {
    return dealii::Utilities::MPI::sum(local_deterministic_sum(n, fn),
                                       communicator);
  }
} // namespace Spall

#endif
