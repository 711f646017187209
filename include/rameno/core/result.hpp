#pragma once
/// \file
/// rameno's error policy (docs/ARCHITECTURE.md "Errors"), shared by every module: a reader or a
/// pipeline step never throws on bad input; it returns a Result carrying either the value or a
/// ParseError that names the file, the place (line and column for text, byte offset for binary
/// formats) and what was expected. Writers return Result<void>. Non-fatal remarks (a gap, an
/// unknown marker, a joint that keeps its default frame) are Warnings, collected in a list and
/// never printed by library code.

#include <cstddef>
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <variant>
#include <vector>

namespace rameno {

/// Where and why an input could not be used. line/column are 1-based; 0 means "not applicable".
struct ParseError {
  std::string file;
  std::size_t line = 0;
  std::size_t column = 0;
  std::optional<std::uint64_t> byte_offset;  ///< binary formats (C3D)
  std::string message;
  /// The error is in a value the caller chose (an option, a name it passed), not in a file: the
  /// CLI reports it as bad usage (exit code 2).
  bool argument = false;

  /// "file:line:column: message" (or "file: byte N: message"; "<input>:line: message" for text
  /// without a file name; the message alone when it names no place), the form compilers use.
  [[nodiscard]] std::string to_string() const;
};

/// A non-fatal remark about an input (gap, unknown marker, field ignored, default kept).
struct Warning {
  std::string file;  ///< empty: not about one file (the message says what it is about)
  std::size_t line = 0;
  std::string message;
  /// "file:line: warning: message", or "warning: message" when no file is named.
  [[nodiscard]] std::string to_string() const;
};

/// An error in a value the caller chose (ParseError::argument), about no particular file.
[[nodiscard]] inline ParseError argument_error(std::string message) {
  ParseError e;
  e.message = std::move(message);
  e.argument = true;
  return e;
}

/// A warning about no particular file.
[[nodiscard]] inline Warning warning(std::string message) { return Warning{{}, 0, std::move(message)}; }

/// Thrown only by Result::value() on misuse (reading the value of a failed result).
class BadResultAccess : public std::runtime_error {
 public:
  explicit BadResultAccess(const ParseError& e) : std::runtime_error(e.to_string()) {}
};

/// Either a T or a ParseError. Small on purpose: std::expected is C++23.
template <class T>
class Result {
 public:
  Result(T value) : v_(std::move(value)) {}             // NOLINT(google-explicit-constructor)
  Result(ParseError error) : v_(std::move(error)) {}    // NOLINT(google-explicit-constructor)

  [[nodiscard]] bool ok() const { return v_.index() == 0; }
  explicit operator bool() const { return ok(); }

  [[nodiscard]] T& value() & {
    if (!ok()) throw BadResultAccess(std::get<1>(v_));
    return std::get<0>(v_);
  }
  [[nodiscard]] const T& value() const& {
    if (!ok()) throw BadResultAccess(std::get<1>(v_));
    return std::get<0>(v_);
  }
  [[nodiscard]] T&& value() && {
    if (!ok()) throw BadResultAccess(std::get<1>(v_));
    return std::get<0>(std::move(v_));
  }
  [[nodiscard]] const ParseError& error() const { return std::get<1>(v_); }

  T* operator->() { return &value(); }
  const T* operator->() const { return &value(); }
  T& operator*() & { return value(); }
  const T& operator*() const& { return value(); }

 private:
  std::variant<T, ParseError> v_;
};

/// Success, or a ParseError: what writers return.
template <>
class Result<void> {
 public:
  Result() = default;
  Result(ParseError error) : error_(std::move(error)) {}  // NOLINT(google-explicit-constructor)

  [[nodiscard]] bool ok() const { return !error_.has_value(); }
  explicit operator bool() const { return ok(); }
  /// Throws BadResultAccess when the operation failed (for callers that treat failure as a bug).
  void value() const {
    if (error_) throw BadResultAccess(*error_);
  }
  [[nodiscard]] const ParseError& error() const { return *error_; }

 private:
  std::optional<ParseError> error_;
};

}  // namespace rameno
