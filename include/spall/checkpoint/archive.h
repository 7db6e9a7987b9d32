#ifndef spall_checkpoint_archive_h
#define spall_checkpoint_archive_h

#include <cstdint>
#include <istream>
#include <ostream>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

namespace Spall
{
  namespace Checkpoint
  {
    /**
     * A checkpoint that cannot be read: wrong format or version, written
     * by another scene or rank count, truncated, or corrupt (checksum).
     */
    class Error : public std::runtime_error
    {
    public:
      using std::runtime_error::runtime_error;
    };

    /**
     * The binary stream of one rank's checkpoint, written and read by the
     * same code: each subsystem has one member `checkpoint(Archive &)`
     * that names its state in order, and the archive either writes it or
     * reads it back into it (loading()), so that what is saved and what is
     * restored cannot drift apart. Values are raw bytes of trivially
     * copyable types (doubles, Tensors, Points: a checkpoint is read on the
     * machine type that wrote it); vectors carry their length; sections
     * carry their name, so that a reader out of step says where. A 64-bit
     * FNV-1a checksum of everything closes the stream (finish()).
     *
     * Implemented in source/checkpoint/archive.cc.
     */
    class Archive
    {
    public:
      /** An archive writing to @p out. */
      explicit Archive(std::ostream &out);
      /** An archive reading @p in, named @p source in its errors. */
      Archive(std::istream &in, const std::string &source);

      Archive(const Archive &)            = delete;
      Archive &operator=(const Archive &) = delete;

      /** Whether this archive reads (restores) rather than writes. */
      bool
      loading() const
      {
        return in != nullptr;
      }

      /**
       * Start section @p name: written, or checked when loading (throws
       * Error naming the section expected and the one found).
       */
      void section(const std::string &name);

      /** A trivially copyable value. */
      template <typename T>
      void
      item(T &x)
      {
        static_assert(std::is_trivially_copyable<T>::value,
                      "only trivially copyable values are stored raw");
        bytes(&x, sizeof(T));
      }

      /** A string, with its length. */
      void item(std::string &s);

      /** A vector of trivially copyable values, with its length. */
      template <typename T>
      void
      item(std::vector<T> &v)
      {
        static_assert(std::is_trivially_copyable<T>::value,
                      "only trivially copyable values are stored raw");
        std::uint64_t n = v.size();
        item(n);
        if (loading())
          {
            check_length(n, sizeof(T));
            v.resize(n);
          }
        if (n > 0)
          bytes(v.data(), n * sizeof(T));
      }

      /** A vector of vectors (each with its length). */
      template <typename T>
      void
      item(std::vector<std::vector<T>> &v)
      {
        std::uint64_t n = v.size();
        item(n);
        if (loading())
          {
            check_length(n, 1);
            v.resize(n);
          }
        for (auto &inner : v)
          item(inner);
      }

      /** Several items in order. */
      template <typename... T>
      void
      operator()(T &...x)
      {
        (item(x), ...);
      }

      /**
       * Load: @p saved (read back) must equal @p now (what this run has
       * set up), else Error naming @p what; save: write @p now.
       */
      template <typename T>
      void
      expect(const T &now, const std::string &what)
      {
        T saved = now;
        item(saved);
        if (loading() && !(saved == now))
          mismatch(what);
      }

      /**
       * Write the checksum (saving) or check it and that the stream ends
       * there (loading; throws Error if not).
       */
      void finish();

      /**
       * Saving only: stop the process (std::_Exit(3)) once @p n bytes
       * are written, to test that an interrupted checkpoint write spoils
       * nothing. 0: never.
       */
      void
      exit_after(const std::uint64_t n)
      {
        exit_after_bytes = n;
      }

      /** Bytes written or read so far. */
      std::uint64_t
      size() const
      {
        return n_bytes;
      }

    private:
      void bytes(void *data, const std::size_t n);
      /** Refuse a length that the rest of the stream cannot hold. */
      void check_length(const std::uint64_t n, const std::size_t size) const;
      [[noreturn]] void mismatch(const std::string &what) const;

      std::ostream *out = nullptr;
      std::istream *in  = nullptr;
      std::string   source;
      std::uint64_t hash = 1469598103934665603ull, n_bytes = 0;
      std::uint64_t exit_after_bytes = 0;
      /** Bytes of the stream left to read (loading). */
      std::uint64_t remaining = 0;
    };
  } // namespace Checkpoint
} // namespace Spall

#endif
