// Typed errors: every rejection of bad input names its problem with a stable code.
#pragma once

#include <stdexcept>
#include <string>
#include <string_view>

namespace sightline {

// Stable identifiers; the eval protocol reports them as "code" (see docs/eval.md).
enum class ErrorCode {
  invalid_json,       // a line that is not a JSON object
  unknown_op,         // "op" names no registered op
  unknown_kernel,     // "kernel" names no kernel
  bad_argument,       // a missing, mistyped or malformed argument
  wrong_arity,        // a point with the wrong number of coordinates, or a wrong number of points
  non_finite,         // a NaN or infinite coordinate
  out_of_range,       // a finite value that the kernel's number type cannot hold
  degenerate,         // degenerate geometry where it is not allowed
  non_finite_result,  // an inexact kernel's evaluation overflowed to NaN (inf - inf): it has no answer
  io_error,           // a file or directory could not be read or written
  limit_exceeded,     // input larger than the op's documented limits (vertex, polygon, fragment counts)
  no_convergence,     // an algorithm that may not terminate on this input stopped at its bound
  internal,           // a bug in sightline: an exception that no input should cause
};

constexpr std::string_view to_string(ErrorCode c) noexcept {
  switch (c) {
    case ErrorCode::invalid_json: return "invalid_json";
    case ErrorCode::unknown_op: return "unknown_op";
    case ErrorCode::unknown_kernel: return "unknown_kernel";
    case ErrorCode::bad_argument: return "bad_argument";
    case ErrorCode::wrong_arity: return "wrong_arity";
    case ErrorCode::non_finite: return "non_finite";
    case ErrorCode::out_of_range: return "out_of_range";
    case ErrorCode::degenerate: return "degenerate";
    case ErrorCode::non_finite_result: return "non_finite_result";
    case ErrorCode::io_error: return "io_error";
    case ErrorCode::limit_exceeded: return "limit_exceeded";
    case ErrorCode::no_convergence: return "no_convergence";
    case ErrorCode::internal: return "internal";
  }
  return "unknown";
}

class Error : public std::runtime_error {
 public:
  Error(ErrorCode code, const std::string& message) : std::runtime_error(message), code_(code) {}
  ErrorCode code() const noexcept { return code_; }

 private:
  ErrorCode code_;
};

}  // namespace sightline
