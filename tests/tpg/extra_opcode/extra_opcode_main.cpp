// The engine built with one extra opcode prints how many opcodes it knows, then the fingerprints
// that test_instruction_set compares with the normal engine's.
#include <iostream>

#include "core/tpg/instruction_set.hpp"
#include "tests/tpg/extra_opcode/fingerprints.hpp"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: " << argv[0] << " SOURCE_DIR\n";
    return 2;
  }
  std::cout << "opcodes " << tpgx::tpg::kOpcodeCount << " "
            << tpgx::tpg::opcode_name(static_cast<tpgx::tpg::Opcode>(tpgx::tpg::kOpcodeCount - 1))
            << "\n"
            << tpgx::tpg::engine_fingerprints(argv[1]);
  return 0;
}
