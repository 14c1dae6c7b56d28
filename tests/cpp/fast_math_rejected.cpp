// Compiled by ctest with -ffast-math / -ffinite-math-only: the core must refuse to build
// (types.hpp #error), because those flags delete the NaN/Inf checks the fault contract rests
// on. Compiled with -fno-math-errno it must build (the recommended drive flag).
#include "predstop/predstop.hpp"

int main() { return predstop::is_finite(1.0f) ? 0 : 1; }
