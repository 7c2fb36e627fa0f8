// The study's instruction set is an explicit list, apart from the opcodes the engine knows:
// the engine built with one more opcode (tpgx_extra_opcode_engine) loads, hashes, re-saves and
// runs every bundled agent, and mutates populations, exactly as this one does.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <memory>
#include <string>

#include "core/tpg/instruction_set.hpp"
#include "tests/tpg/extra_opcode/fingerprints.hpp"

namespace tpgx::tpg {
namespace {

std::string output_of(const std::string& command) {
  std::unique_ptr<FILE, int (*)(FILE*)> pipe(popen(command.c_str(), "r"), pclose);
  if (!pipe) return "";
  std::string out;
  std::array<char, 4096> buffer{};
  while (std::size_t n = fread(buffer.data(), 1, buffer.size(), pipe.get()))
    out.append(buffer.data(), n);
  return out;
}

TEST(InstructionSet, TheStudysSetIsTheExplicitList) {
  ASSERT_EQ(study_instruction_names().size(), std::size(kStudyInstructions));
  const char* study[] = {"minus", "add", "mult", "div", "max", "exp",
                         "ln",    "cos", "sin",  "tan", "relu"};
  for (std::size_t i = 0; i < std::size(study); ++i) {
    EXPECT_EQ(study_instruction_names()[i], study[i]);
    EXPECT_EQ(opcode_name(kStudyInstructions[i]), study[i]);
  }
}

TEST(InstructionSet, AddingAnOpcodeChangesNoAgentHashNoDecisionAndNoRun) {
  const std::string out =
      output_of(std::string(TPGX_EXTRA_OPCODE_ENGINE) + " " + TPGX_SOURCE_DIR + " 2>&1");
  const std::string header = "opcodes " + std::to_string(kOpcodeCount + 1) + " cube\n";
  // The other build really has one more opcode (else this test would compare an engine to itself).
  ASSERT_EQ(out.substr(0, header.size()), header) << out;
  const std::string ours = engine_fingerprints(TPGX_SOURCE_DIR);
  ASSERT_NE(ours.find("dynamic hash"), std::string::npos);
  EXPECT_EQ(out.substr(header.size()), ours);
}

}  // namespace
}  // namespace tpgx::tpg
