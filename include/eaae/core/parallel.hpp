#pragma once
// The one place the library starts threads: a blocking parallel loop.
#include <functional>

namespace eaae {

/// Runs f(i) for i in [0, n) on up to `threads` threads (the caller's among them when 1);
/// returns when every call has.
void ParallelFor(int n, int threads, const std::function<void(int)>& f);

}  // namespace eaae
