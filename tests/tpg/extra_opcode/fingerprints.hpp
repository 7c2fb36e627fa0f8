#pragma once
// What must not change when an opcode is added: the bundled agents' content hashes and files as
// re-saved, their decisions on fixed observations, and the populations a run makes (the initial
// graph and three rounds of mutation) — one text, compared between the normal engine and one
// built with an extra opcode (test_instruction_set.cpp).
#include <string>

namespace tpgx::tpg {
std::string engine_fingerprints(const std::string& source_dir);
}
