#pragma once
// Result<T>: a value, or the reasons it could not be made (vk-bootstrap style),
// for setup steps whose failure a caller reports or works around (no Vulkan
// driver, no usable device) instead of aborting. C++20 has no std::expected.
#include "engine/util/error.h"

#include <optional>
#include <string>
#include <utility>

namespace btf::compute {

template <typename T>
class [[nodiscard]] Result {
public:
  Result(T value) : value_(std::move(value)) {}  // NOLINT: implicit, like std::expected
  static Result failure(std::string message) { return Result(Error{std::move(message)}); }

  bool ok() const { return value_.has_value(); }
  explicit operator bool() const { return ok(); }
  // The reasons for the failure; empty when ok().
  const std::string& error() const { return error_; }

  // The value; throws btf::Error with the reasons when there is none.
  T& value() & {
    if (!ok()) throw btf::Error(error_);
    return *value_;
  }
  const T& value() const& {
    if (!ok()) throw btf::Error(error_);
    return *value_;
  }
  T&& value() && {
    if (!ok()) throw btf::Error(error_);
    return std::move(*value_);
  }

private:
  struct Error {
    std::string message;
  };
  explicit Result(Error error) : error_(std::move(error.message)) {}

  std::optional<T> value_;
  std::string error_;
};

}  // namespace btf::compute
