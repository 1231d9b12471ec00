// Result<T>: a value or the list of every error found (C++20 has no std::expected). Loaders collect all
// problems at once, so one run of `teapour check` shows every mistake in a scene file.
#pragma once

#include <string>
#include <utility>
#include <variant>
#include <vector>

namespace sph {

/// A list of human-readable error messages, each naming the file, the place and the fix.
using Errors = std::vector<std::string>;

/// A value of T, or the errors that prevented it.
template <class T>
class Result {
 public:
  Result(T inValue) : m_v(std::move(inValue)) {}            // NOLINT: implicit, like std::expected
  Result(Errors inErrors) : m_v(std::move(inErrors)) {}     // NOLINT
  bool ok() const { return m_v.index() == 0; }
  explicit operator bool() const { return ok(); }
  T& value() { return std::get<0>(m_v); }
  const T& value() const { return std::get<0>(m_v); }
  const Errors& errors() const { return std::get<1>(m_v); }
  /// All errors joined by newlines.
  std::string message() const {
    std::string out;
    if (ok()) return out;
    for (const std::string& e : errors()) out += e + "\n";
    return out;
  }

 private:
  std::variant<T, Errors> m_v;
};

}  // namespace sph
