#pragma once
/// Background work cut into short steps (a sweep's flights): what a step says comes next.

namespace octosim::engine {

/// `more`: call again soon; `yield`: call again, and this is a point (a flight landed) where the
/// chain may give its turn to other batch work; `done`: the chain has ended.
enum class ChainStep { more, yield, done };

}  // namespace octosim::engine
