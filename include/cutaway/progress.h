#pragma once
/// Progress and cancellation for long operations.

#include <functional>
#include <string_view>

namespace cutaway {

/// Called with a fraction in [0, 1] and a short stage name; return false to cancel, in which
/// case the operation throws Error(ErrorCode::Cancelled) and leaves its inputs unchanged. It
/// may be called from a thread other than the caller's (an operation working on two parts at
/// once), never from two threads at the same time.
using ProgressFn = std::function<bool(double fraction, std::string_view stage)>;

/// Calls `progress` if set and throws Error(Cancelled) when it returns false.
void reportProgress(const ProgressFn& progress, double fraction, std::string_view stage);

}  // namespace cutaway
