// Status and Result<T>: how fallible calls report failure without exceptions.
//
// Codes double as the command-line tool's exit codes (see README, "Exit codes").
#pragma once

#include <optional>
#include <string>
#include <utility>

namespace animopt {

enum class StatusCode : int {
  kOk = 0,
  kUsage = 1,          // bad command line or bad option value
  kInvalidInput = 2,   // unreadable, malformed or invalid input
  kUnsupported = 3,    // valid input that animopt does not handle
  kOutputFailure = 4,  // cannot write the output
};

class Status {
 public:
  Status() = default;
  Status(StatusCode code, std::string message) : code_(code), message_(std::move(message)) {}

  bool ok() const { return code_ == StatusCode::kOk; }
  StatusCode code() const { return code_; }
  const std::string& message() const { return message_; }

 private:
  StatusCode code_ = StatusCode::kOk;
  std::string message_;
};

inline Status invalidInput(std::string message) { return Status(StatusCode::kInvalidInput, std::move(message)); }
inline Status unsupported(std::string message) { return Status(StatusCode::kUnsupported, std::move(message)); }
inline Status outputFailure(std::string message) { return Status(StatusCode::kOutputFailure, std::move(message)); }
inline Status usageError(std::string message) { return Status(StatusCode::kUsage, std::move(message)); }

// Either a value or a failed Status.
template <class T>
class Result {
 public:
  Result(T value) : value_(std::move(value)) {}                          // NOLINT: implicit by design
  Result(Status status) : status_(std::move(status)) {}                  // NOLINT: implicit by design
  bool ok() const { return value_.has_value(); }
  const Status& status() const { return status_; }
  T& value() & { return *value_; }
  const T& value() const& { return *value_; }
  T&& value() && { return std::move(*value_); }
  T* operator->() { return &*value_; }
  const T* operator->() const { return &*value_; }

 private:
  Status status_;
  std::optional<T> value_;
};

}  // namespace animopt

#define ANIMOPT_RETURN_IF_ERROR(expr)      \
  do {                                     \
    ::animopt::Status animopt_status_ = (expr); \
    if (!animopt_status_.ok()) return animopt_status_; \
  } while (0)
