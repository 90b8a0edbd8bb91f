#pragma once
/// @file status.hpp
/// The project-wide call status: "did the call do what was asked?". Algorithm outcomes (a solver hitting its
/// iteration bound, a saturated task) are separate per-component enums or fault flags, never folded in here.
#include <cstdint>

namespace wbl {

// clang-format 14 mangles an attributed enum (llvm-project#55457)
// clang-format off
enum class [[nodiscard]] Status : std::int8_t {
  kOk = 0,               ///< done
  kInvalidArgument,      ///< NaN/Inf or an out-of-range value in an input; nothing was changed
  kNotInitialized,       ///< the object has no valid configuration/model yet
  kCapacityExceeded,     ///< a fixed-size buffer is full; nothing was changed
  kNotPositiveDefinite,  ///< a covariance or system matrix failed its Cholesky factorisation; nothing was changed
  kOutOfDomain,          ///< the input lies outside the span the model was learned on
  kSizeMismatch,         ///< a model/file/message has dimensions other than this build's (config.hpp)
  kCorrupt,              ///< checksum, magic or framing error in a file or frame
  kVersionMismatch,      ///< file or protocol version not supported by this build
  kTruncated,            ///< input ended early
  kInvalidConfig,        ///< a configuration failed validation (e.g. min > max)
  kNotFound,             ///< nothing to act on (no such via-point, no fresh data)
  kTimeout,              ///< a deadline passed
  kStale,                ///< data older than allowed, or a repeated/out-of-order counter
  kIoError,              ///< the OS/HAL reported an error
  kBusy,                 ///< resource temporarily unavailable (e.g. CAN TX queue full after bounded retries)
};
// clang-format on

/// Human-readable name for logs; constexpr and allocation-free.
[[nodiscard]] constexpr const char* to_string(Status s) noexcept {
  switch (s) {
    case Status::kOk: return "ok";
    case Status::kInvalidArgument: return "invalid argument";
    case Status::kNotInitialized: return "not initialized";
    case Status::kCapacityExceeded: return "capacity exceeded";
    case Status::kNotPositiveDefinite: return "not positive definite";
    case Status::kOutOfDomain: return "out of domain";
    case Status::kSizeMismatch: return "size mismatch";
    case Status::kCorrupt: return "corrupt";
    case Status::kVersionMismatch: return "version mismatch";
    case Status::kTruncated: return "truncated";
    case Status::kInvalidConfig: return "invalid config";
    case Status::kNotFound: return "not found";
    case Status::kTimeout: return "timeout";
    case Status::kStale: return "stale";
    case Status::kIoError: return "I/O error";
    case Status::kBusy: return "busy";
  }
  return "unknown";
}

[[nodiscard]] constexpr bool ok(Status s) noexcept { return s == Status::kOk; }

}  // namespace wbl
