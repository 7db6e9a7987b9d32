#include <spall/checkpoint/store.h>

#include <fcntl.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <sstream>

namespace Spall
{
  namespace Checkpoint
  {
    namespace
    {
      /** Flush @p path's data to the disk (a file or a folder). */
      void
      sync(const std::string &path)
      {
        const int fd = ::open(path.c_str(), O_RDONLY);
        if (fd < 0)
          return;
        ::fsync(fd);
        ::close(fd);
      }



      /** Rename @p from to @p to, or throw Error. */
      void
      rename_or_throw(const std::string &from, const std::string &to)
      {
        if (std::rename(from.c_str(), to.c_str()) != 0)
          throw Error("could not rename <" + from + "> to <" + to + ">");
      }
    } // namespace



    Store::Store(const std::string &directory, const MPI_Comm communicator)
      : root(directory + "/checkpoint")
      , communicator(communicator)
      , rank(dealii::Utilities::MPI::this_mpi_process(communicator))
      , n_ranks(dealii::Utilities::MPI::n_mpi_processes(communicator))
    {
      if (const char *n = std::getenv("SPALL_TEST_INTERRUPT_CHECKPOINT"))
        interrupt_at = std::atoi(n);
    }



    std::string
    Store::folder_of(const unsigned long long step) const
    {
      std::ostringstream s;
      s << root << "/step-" << std::setw(9) << std::setfill('0') << step;
      return s.str();
    }



    std::string
    Store::file_of(const unsigned long long step) const
    {
      std::ostringstream s;
      s << folder_of(step) << "/rank-" << std::setw(4) << std::setfill('0')
        << rank << ".bin";
      return s.str();
    }



    void
    Store::write(const unsigned int                    step,
                 const std::function<void(Archive &)> &fill)
    {
      namespace fs             = std::filesystem;
      const std::string folder = folder_of(step), file = file_of(step);
      std::string       error;
      if (rank == 0)
        {
          std::error_code code;
          fs::create_directories(folder, code);
          if (code)
            error = "could not create <" + folder + ">: " + code.message();
        }
      MPI_Barrier(communicator);
      if (error.empty())
        try
          {
            const std::string tmp = file + ".tmp";
            {
              std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
              if (!out)
                throw Error("could not open <" + tmp + "> for writing");
              Archive archive(out);
              if (interrupt_at > 0 && written + 1 == interrupt_at)
                archive.exit_after(last_size > 0 ? last_size / 2 : 1000);
              fill(archive);
              archive.finish();
              last_size = archive.size();
              out.close();
              if (!out)
                throw Error("could not write <" + tmp + "> (disk full?)");
            }
            sync(tmp);
            rename_or_throw(tmp, file);
            sync(folder);
          }
        catch (const std::exception &e)
          {
            error = e.what();
          }
      // Every rank's file is whole before `last` names the folder.
      const bool failed =
        dealii::Utilities::MPI::max(int(!error.empty()), communicator) != 0;
      if (failed)
        throw Error(error.empty() ? "another rank could not write its part"
                                  : error);
      if (rank == 0)
        {
          const std::string last = root + "/last", tmp = last + ".tmp";
          {
            std::ofstream out(tmp, std::ios::trunc);
            out << fs::path(folder).filename().string() << "\n";
            out.close();
            if (!out)
              throw Error("could not write <" + tmp + "> (disk full?)");
          }
          sync(tmp);
          rename_or_throw(tmp, last);
          sync(root);
          // Only now are the older checkpoints superfluous.
          for (const auto &entry : fs::directory_iterator(root))
            if (entry.is_directory() && entry.path() != fs::path(folder) &&
                entry.path().filename().string().rfind("step-", 0) == 0)
              {
                std::error_code ignored;
                fs::remove_all(entry.path(), ignored);
              }
        }
      MPI_Barrier(communicator);
      ++written;
    }



    long long
    Store::last_step() const
    {
      long long step = -1;
      if (rank == 0)
        {
          std::ifstream in(root + "/last");
          std::string   name;
          if (in >> name && name.rfind("step-", 0) == 0)
            {
              try
                {
                  step = std::stoll(name.substr(5));
                }
              catch (...)
                {
                  step = -1;
                }
            }
        }
      return dealii::Utilities::MPI::broadcast(communicator, step, 0);
    }



    void
    Store::read(const std::function<void(Archive &)> &reader) const
    {
      const long long step = last_step();
      if (step < 0)
        throw Error("there is no checkpoint in " + root);
      const std::string file = file_of(step);
      std::ifstream     in(file, std::ios::binary);
      if (!in)
        throw Error("the checkpoint of step " + std::to_string(step) +
                    " has no file for rank " + std::to_string(rank) + " (" +
                    file + "): was it written by " + std::to_string(n_ranks) +
                    " ranks?");
      Archive archive(in, file);
      reader(archive);
    }
  } // namespace Checkpoint
} // namespace Spall
