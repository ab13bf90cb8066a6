#include "city/CityIo.h"

#include "map/MapFileUtil.h"

#include <algorithm>
#include <cctype>
#include <cstdint>
#include <new>
#include <stdexcept>
#include <vector>

namespace skyplan {
namespace city_detail {

void fail(const std::string& name, const std::string& what) {
  throw MapError(name + ": " + what);
}

std::string baseName(const std::string& path) {
  const auto slash = path.find_last_of('/');
  return slash == std::string::npos ? path : path.substr(slash + 1);
}

std::string readWholeFile(const std::string& path, double mem_limit_mb) {
  const auto failHere = [&](const std::string& m) { fail(path, m); };
  const double limit = mem_limit_mb * 1e6;
  std::string s = detail::readInputFile(
      path, "city model file", detail::kMaxMapFileBytes, failHere, /*allow_empty=*/true,
      [&](std::uint64_t size) {
        // Refused before reading: the text and its parsed document (docs/formats.md).
        const double need = double(size) * detail::kJsonLoadFactor;
        if (need > limit) {
          fail(path, "loading this " + detail::megabytes(double(size)) +
                         " JSON file needs about " + detail::megabytes(need) +
                         " (its text and parsed document, about " +
                         std::to_string(int(detail::kJsonLoadFactor)) +
                         " times its size), more than map.mem_limit = " +
                         detail::megabytes(limit));
        }
      });
  bool blank = true;
  for (char c : s) {
    if (!std::isspace(static_cast<unsigned char>(c))) {
      blank = false;
      break;
    }
  }
  if (blank) fail(path, "empty file");
  return s;
}

namespace {

using Json = nlohmann::json;

/// Bytes glibc's malloc takes for an n-byte request (16-byte chunks with an 8-byte header, 32 at
/// least).
constexpr std::uint64_t chunk(std::uint64_t n) { return n + 8 <= 32 ? 32 : (n + 8 + 15) & ~std::uint64_t(15); }

/// nlohmann-json's DOM builder, counting the memory of the document it builds and stopping with
/// a MapError when it would exceed the budget. The counts follow nlohmann's layout: a value is
/// 16 bytes (in its array's buffer, or in its object's map node); an object, an array and a
/// string are each a separate heap object; an array's buffer holds up to twice its values, and
/// while it grows the old and the new buffer coexist. The count is raised by kAllocatorSlack:
/// the process's peak RSS while parsing runs up to about 1.3 times the bytes counted (the
/// allocator's free lists and fragmentation; measured by test_load_memory).
class BudgetedDom {
 public:
  BudgetedDom(Json& root, std::uint64_t budget, std::uint64_t text_bytes, const std::string& name)
      : dom_(root), budget_(budget), text_bytes_(text_bytes), name_(name) {}

  bool null() { return value(0), dom_.null(); }
  bool boolean(bool v) { return value(0), dom_.boolean(v); }
  bool number_integer(Json::number_integer_t v) { return value(0), dom_.number_integer(v); }
  bool number_unsigned(Json::number_unsigned_t v) { return value(0), dom_.number_unsigned(v); }
  bool number_float(Json::number_float_t v, const Json::string_t& s) {
    return value(0), dom_.number_float(v, s);
  }
  bool string(Json::string_t& v) {
    return value(chunk(sizeof(Json::string_t)) + (v.size() > 15 ? chunk(v.size() + 1) : 0)),
           dom_.string(v);
  }
  bool binary(Json::binary_t& v) { return value(chunk(sizeof(Json::binary_t)) + chunk(v.size())), dom_.binary(v); }
  bool start_object(std::size_t n) {
    value(chunk(sizeof(Json::object_t)));
    arrays_.push_back(-1);
    return dom_.start_object(n);
  }
  bool key(Json::string_t& k) {
    // A map node: the tree links, the key and the value.
    add(chunk(32 + sizeof(Json::string_t) + sizeof(Json)) + (k.size() > 15 ? chunk(k.size() + 1) : 0), 0);
    return dom_.key(k);
  }
  bool end_object() {
    arrays_.pop_back();
    return dom_.end_object();
  }
  bool start_array(std::size_t n) {
    value(chunk(sizeof(Json::array_t)));
    arrays_.push_back(0);
    return dom_.start_array(n);
  }
  bool end_array() {
    arrays_.pop_back();
    return dom_.end_array();
  }
  template <class Exception>
  bool parse_error(std::size_t pos, const std::string& token, const Exception& ex) {
    return dom_.parse_error(pos, token, ex);
  }

  std::uint64_t bytes() const { return bytes_; }

 private:
  /// One value with `heap` bytes of its own; in an array it takes a slot of the array's buffer.
  void value(std::uint64_t heap) {
    std::uint64_t transient = 0;
    if (!arrays_.empty() && arrays_.back() >= 0) {
      const std::uint64_t n = static_cast<std::uint64_t>(arrays_.back()++);
      // The buffer doubles when full (sizes 1, 2, 4, ...): the new buffer is counted at twice
      // the values, and the old one while both exist.
      heap += 2 * sizeof(Json);
      if (n > 0 && (n & (n - 1)) == 0) transient = n * sizeof(Json);
    } else if (arrays_.empty()) {
      heap += sizeof(Json);  // the root
    }
    add(heap, transient);
  }
  static constexpr double kAllocatorSlack = 1.4;
  void add(std::uint64_t heap, std::uint64_t transient) {
    bytes_ += heap;
    if (double(bytes_ + transient) * kAllocatorSlack > double(budget_)) {
      fail(name_, "parsing this " + detail::megabytes(double(text_bytes_)) +
                      " JSON file needs more than map.mem_limit allows: its parsed document "
                      "passed " + detail::megabytes(double(budget_)) +
                      " (the limit less the file's text) before the end of the file");
    }
  }

  nlohmann::detail::json_sax_dom_parser<Json> dom_;
  std::uint64_t budget_, text_bytes_;
  std::uint64_t bytes_ = 0;
  const std::string& name_;
  std::vector<long long> arrays_;  // per open container: values so far (array) or -1 (object)
};

std::string jsonError(const nlohmann::json::exception& e) {
  // Drop nlohmann's "[json.exception.parse_error.101] " tag; keep "parse error at line L, ...".
  std::string what = e.what();
  const auto close = what.find("] ");
  if (what.rfind("[json.exception", 0) == 0 && close != std::string::npos) what = what.substr(close + 2);
  return what;
}

[[noreturn]] void outOfMemory(const std::string& name, std::size_t text, std::uint64_t document) {
  fail(name, "out of memory while parsing JSON: needed about " +
                 detail::megabytes(double(text) + double(document)) + " so far (the file's " +
                 detail::megabytes(double(text)) + " text and its parsed document)");
}

}  // namespace

nlohmann::json parseJson(const std::string& text, const std::string& name, double mem_limit_mb) {
  const double limit = mem_limit_mb * 1e6;
  const double room = limit - double(text.size());
  const std::uint64_t budget = room > 0 ? static_cast<std::uint64_t>(std::min(room, 1.8e19)) : 0;
  nlohmann::json doc;
  BudgetedDom sax(doc, budget, text.size(), name);
  try {
    nlohmann::json::sax_parse(text, &sax);
  } catch (const nlohmann::json::exception& e) {
    // parse_error (with line and column) and e.g. out_of_range.406 "number overflow parsing
    // '1E999'": bad input, not a crash.
    fail(name, "invalid JSON: " + jsonError(e));
  } catch (const std::bad_alloc&) {
    outOfMemory(name, text.size(), sax.bytes());
  } catch (const std::length_error&) {
    outOfMemory(name, text.size(), sax.bytes());
  }
  return doc;
}

}  // namespace city_detail
}  // namespace skyplan
