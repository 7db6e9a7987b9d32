#include <spall/output/atomic_file.h>
#include <spall/output/summary_json.h>

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <stdexcept>

namespace Spall
{
  namespace Output
  {
    /**
     * Scalars and strings are stored as their JSON text, arrays as the texts
     * of their elements; only nested objects stay objects, because their
     * layout depends on the indentation level at which they are dumped.
     */
    struct JsonObject::Value
    {
      enum class Kind
      {
        text,
        array,
        object
      };

      Kind                     kind;
      std::string              text;
      std::vector<std::string> elements;
      JsonObject               object;
    };



    namespace
    {
      /** @p text as a quoted JSON string. */
      std::string
      json_string(const std::string &text)
      {
        std::string quoted = "\"";
        for (const char c : text)
          switch (c)
            {
              case '"':
                quoted += "\\\"";
                break;
              case '\\':
                quoted += "\\\\";
                break;
              case '\b':
                quoted += "\\b";
                break;
              case '\f':
                quoted += "\\f";
                break;
              case '\n':
                quoted += "\\n";
                break;
              case '\r':
                quoted += "\\r";
                break;
              case '\t':
                quoted += "\\t";
                break;
              default:
                if (static_cast<unsigned char>(c) < 0x20)
                  {
                    char buffer[8];
                    std::snprintf(buffer,
                                  sizeof(buffer),
                                  "\\u%04x",
                                  static_cast<unsigned int>(
                                    static_cast<unsigned char>(c)));
                    quoted += buffer;
                  }
                else
                  quoted += c;
            }
        return quoted + "\"";
      }



      /**
       * @p x in the shortest form that reads back exactly, with a '.' or an
       * exponent; null if @p x is not finite.
       */
      std::string
      json_number(const double x)
      {
        if (!std::isfinite(x))
          return "null";
        char        buffer[32];
        const auto  result = std::to_chars(buffer, buffer + sizeof(buffer), x);
        std::string text(buffer, result.ptr);
        if (text.find_first_of(".e") == std::string::npos)
          text += ".0";
        return text;
      }
    } // namespace



    void
    JsonObject::set_value(const std::string           &key,
                          std::shared_ptr<const Value> value)
    {
      for (auto &member : members)
        if (member.first == key)
          {
            member.second = std::move(value);
            return;
          }
      members.emplace_back(key, std::move(value));
    }



    namespace
    {
      /**
       * A JsonObject::Value holding the JSON text @p text. (A template,
       * because the private type can be named only inside JsonObject's
       * members, which pass it in.)
       */
      template <typename ValueType>
      std::shared_ptr<const ValueType>
      make_text(std::string text)
      {
        auto value  = std::make_shared<ValueType>();
        value->kind = ValueType::Kind::text;
        value->text = std::move(text);
        return value;
      }
    } // namespace



    void
    JsonObject::set(const std::string &key, const double value)
    {
      set_value(key, make_text<Value>(json_number(value)));
    }



    void
    JsonObject::set(const std::string &key, const int value)
    {
      set_value(key, make_text<Value>(std::to_string(value)));
    }



    void
    JsonObject::set(const std::string &key, const unsigned int value)
    {
      set_value(key, make_text<Value>(std::to_string(value)));
    }



    void
    JsonObject::set(const std::string &key, const long value)
    {
      set_value(key, make_text<Value>(std::to_string(value)));
    }



    void
    JsonObject::set(const std::string &key, const unsigned long value)
    {
      set_value(key, make_text<Value>(std::to_string(value)));
    }



    void
    JsonObject::set(const std::string &key, const long long value)
    {
      set_value(key, make_text<Value>(std::to_string(value)));
    }



    void
    JsonObject::set(const std::string &key, const unsigned long long value)
    {
      set_value(key, make_text<Value>(std::to_string(value)));
    }



    void
    JsonObject::set(const std::string &key, const bool value)
    {
      set_value(key, make_text<Value>(value ? "true" : "false"));
    }



    void
    JsonObject::set(const std::string &key, const std::string &value)
    {
      set_value(key, make_text<Value>(json_string(value)));
    }



    void
    JsonObject::set(const std::string &key, const char *value)
    {
      set(key, std::string(value));
    }



    void
    JsonObject::set(const std::string &key, const JsonObject &value)
    {
      auto stored    = std::make_shared<Value>();
      stored->kind   = Value::Kind::object;
      stored->object = value;
      set_value(key, std::move(stored));
    }



    void
    JsonObject::set(const std::string &key, const std::vector<double> &value)
    {
      auto stored  = std::make_shared<Value>();
      stored->kind = Value::Kind::array;
      for (const double x : value)
        stored->elements.push_back(json_number(x));
      set_value(key, std::move(stored));
    }



    void
    JsonObject::set(const std::string              &key,
                    const std::vector<std::string> &value)
    {
      auto stored  = std::make_shared<Value>();
      stored->kind = Value::Kind::array;
      for (const std::string &s : value)
        stored->elements.push_back(json_string(s));
      set_value(key, std::move(stored));
    }



    void
    JsonObject::set_null(const std::string &key)
    {
      set_value(key, make_text<Value>("null"));
    }



    bool
    JsonObject::contains(const std::string &key) const
    {
      for (const auto &member : members)
        if (member.first == key)
          return true;
      return false;
    }



    std::size_t
    JsonObject::size() const
    {
      return members.size();
    }



    std::string
    JsonObject::dump(const int indent) const
    {
      std::string out;
      dump(out, indent, 0);
      return out;
    }



    void
    JsonObject::dump(std::string &out, const int indent, const int level) const
    {
      if (members.empty())
        {
          out += "{}";
          return;
        }

      const bool        pretty = indent > 0;
      const std::string inner(pretty ? indent * (level + 1) : 0, ' ');
      out += pretty ? "{\n" : "{";
      for (std::size_t i = 0; i < members.size(); ++i)
        {
          const Value &value = *members[i].second;
          out += inner + json_string(members[i].first) + (pretty ? ": " : ":");
          switch (value.kind)
            {
              case Value::Kind::text:
                out += value.text;
                break;
              case Value::Kind::array:
                out += '[';
                for (std::size_t j = 0; j < value.elements.size(); ++j)
                  out +=
                    (j > 0 ? (pretty ? ", " : ",") : "") + value.elements[j];
                out += ']';
                break;
              case Value::Kind::object:
                value.object.dump(out, indent, level + 1);
                break;
            }
          if (i + 1 < members.size())
            out += ',';
          if (pretty)
            out += '\n';
        }
      out += std::string(pretty ? indent * level : 0, ' ') + "}";
    }



    void
    JsonObject::write(const std::string &filename) const
    {
      const std::string text = dump() + "\n";
      write_atomically(filename, [&](std::ostream &out) {
        out.write(text.data(), text.size());
      });
    }
  } // namespace Output
} // namespace Spall
