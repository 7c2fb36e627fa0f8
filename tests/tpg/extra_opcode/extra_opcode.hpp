#pragma once
// Force-included (-include) into the extra-opcode build of the engine: one more opcode than the
// engine knows, appended to TPGX_INSTRUCTIONS as a contributor would add one.
#define TPGX_EXTRA_INSTRUCTIONS(X) X(cube, 1, a* a* a)
