#ifndef spall_checkpoint_store_h
#define spall_checkpoint_store_h

#include <deal.II/base/mpi.h>

#include <spall/checkpoint/archive.h>

#include <cstdint>
#include <functional>
#include <string>

namespace Spall
{
  namespace Checkpoint
  {
    /**
     * The checkpoints of a run in <directory>/checkpoint/: one folder per
     * checkpoint, step-NNNNNNNNN/, with a file per rank, rank-RRRR.bin,
     * and the file `last` that names the last complete folder. A write
     * goes to rank-RRRR.bin.tmp, is flushed to the disk (fsync) and
     * renamed; when every rank has done so, rank 0 rewrites `last` the
     * same way and only then removes the older folders. A write
     * interrupted at any point (the process killed, the disk full) leaves
     * `last` naming the previous checkpoint, whole.
     *
     * Implemented in source/checkpoint/store.cc.
     */
    class Store
    {
    public:
      /** The checkpoints in @p directory (created on the first write). */
      Store(const std::string &directory, const MPI_Comm communicator);

      /**
       * Write the checkpoint of @p step: @p fill writes this rank's state
       * into the archive. Collective. Throws Error if any rank failed, in
       * which case the previous checkpoint stays the last.
       */
      void write(const unsigned int                    step,
                 const std::function<void(Archive &)> &fill);

      /**
       * The step of the last complete checkpoint, or -1 if there is none.
       * Collective (rank 0 reads `last`).
       */
      long long last_step() const;

      /**
       * Read this rank's file of the last complete checkpoint with @p reader
       * (which ends with Archive::finish()). Throws Error if it is missing
       * or corrupt.
       */
      void read(const std::function<void(Archive &)> &reader) const;

      /** The folder of the checkpoints. */
      const std::string &
      folder() const
      {
        return root;
      }

      /** Checkpoints written by this object. */
      unsigned int
      n_written() const
      {
        return written;
      }

    private:
      std::string folder_of(const unsigned long long step) const;
      std::string file_of(const unsigned long long step) const;

      const std::string  root;
      const MPI_Comm     communicator;
      const unsigned int rank, n_ranks;
      unsigned int       written = 0;
      /** Size of this rank's last file (for the interruption test). */
      std::uint64_t last_size = 0;
      /**
       * The write that the test hook SPALL_TEST_INTERRUPT_CHECKPOINT=N
       * interrupts (the N-th of this run, halfway: the process exits), or
       * 0.
       */
      unsigned int interrupt_at = 0;
    };
  } // namespace Checkpoint
} // namespace Spall

#endif
