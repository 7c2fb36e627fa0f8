#pragma once
// What this binary was built from, for the provenance of what it writes (PPO models).

namespace tpgx {

// The git commit of the source tree at build time (12 hex digits, "-dirty" when tracked files
// had changes), or "unknown" when the tree was not a git checkout.
const char* source_commit();

}  // namespace tpgx
