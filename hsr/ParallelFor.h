// `count` calls of `body(i)` inside a method's own task arena (its thread count, --threads), or
// inline on the calling thread when the method runs single-threaded (no arena). Each body
// writes only its own slot, so the result is the same for any thread count.
#pragma once

#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <cstddef>

namespace sightline {

template <class Body>
void parallelForIn(tbb::task_arena* arena, std::size_t count, const Body& body) {
    if (!arena) {
        for (std::size_t i = 0; i < count; ++i) {
            body(i);
        }
        return;
    }
    arena->execute(
        [&] { tbb::parallel_for(std::size_t(0), count, [&](std::size_t i) { body(i); }); });
}

} // namespace sightline
