// tests/support/random.h — uniform samples for tests.
#pragma once

#include <glint/core/rng.h>

namespace glint::test {

// Two uniforms in [0, 1).
inline glm::vec2 next2(Rng& rng) { return {rng.next_float(), rng.next_float()}; }

}  // namespace glint::test
