#ifndef spall_output_summary_json_h
#define spall_output_summary_json_h

/**
 * @file
 * A small JSON builder for the machine-readable summary of a run (what was
 * run, how long it took, the key results), so scripts need not scrape the
 * screen output.
 */

#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace Spall
{
  namespace Output
  {
    /**
     * A JSON object whose members keep the order in which they were first
     * set. Setting a key that exists already replaces its value in place,
     * keeping its position.
     *
     * Doubles are written in the shortest decimal form that reads back to the
     * same double (at most 17 significant digits, and always with a '.' or an
     * exponent, so that a reader sees a floating-point number: 1.0, not 1).
     * NaN and infinities, which JSON cannot represent, are written as null.
     * Strings are taken as UTF-8 and escaped as JSON requires.
     *
     * The object has value semantics: set() copies its argument, and a copy
     * of a JsonObject is independent of the original.
     */
    class JsonObject
    {
    public:
      /** Set @p key to a number. */
      void set(const std::string &key, const double value);

      /** Set @p key to an integer. */
      void set(const std::string &key, const int value);

      /** Set @p key to an integer. */
      void set(const std::string &key, const unsigned int value);

      /** Set @p key to an integer. */
      void set(const std::string &key, const long value);

      /** Set @p key to an integer (std::size_t on LP64). */
      void set(const std::string &key, const unsigned long value);

      /** Set @p key to an integer. */
      void set(const std::string &key, const long long value);

      /** Set @p key to an integer. */
      void set(const std::string &key, const unsigned long long value);

      /** Set @p key to true or false. */
      void set(const std::string &key, const bool value);

      /** Set @p key to a string. */
      void set(const std::string &key, const std::string &value);

      /**
       * Set @p key to a string. (Without this overload, a string literal
       * would convert to bool.)
       */
      void set(const std::string &key, const char *value);

      /** Set @p key to a nested object (copied). */
      void set(const std::string &key, const JsonObject &value);

      /** Set @p key to an array of numbers. */
      void set(const std::string &key, const std::vector<double> &value);

      /** Set @p key to an array of strings. */
      void set(const std::string &key, const std::vector<std::string> &value);

      /** Set @p key to null. */
      void set_null(const std::string &key);

      /** Whether @p key has been set. */
      bool contains(const std::string &key) const;

      /** Number of members. */
      std::size_t size() const;

      /**
       * The object as JSON text, without a final newline. With
       * @p indent > 0 every member is on a line of its own, indented by
       * @p indent spaces per level (arrays stay on one line); with
       * @p indent <= 0 the whole object is on one line without spaces.
       */
      std::string dump(const int indent = 2) const;

      /**
       * Write dump() and a newline to @p filename, via a temporary file
       * `filename + ".tmp"` and a rename, so that an interrupted write leaves
       * either the previous file or the new one.
       *
       * @throws std::runtime_error if the file cannot be written.
       */
      void write(const std::string &filename) const;

    private:
      /** A member's value, already in the form dump() needs; see the .cc. */
      struct Value;

      /**
       * Set @p key to @p value, in place if it exists. Values are immutable
       * once stored, so copies of the object can share them.
       */
      void set_value(const std::string           &key,
                     std::shared_ptr<const Value> value);

      /** Append the object to @p out, the first line at @p level. */
      void dump(std::string &out, const int indent, const int level) const;

      /** The members, in the order they were first set. */
      std::vector<std::pair<std::string, std::shared_ptr<const Value>>> members;
    };
  } // namespace Output
} // namespace Spall

#endif
