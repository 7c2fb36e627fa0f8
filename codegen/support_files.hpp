#pragma once
// The files around the generated library: PREFIX_replay.c (a host tool that prints the
// library's decisions on an observation CSV, in the format of `tpg-explain act`), a Makefile and
// a README of the API.
#include <vector>

#include "codegen/c_library.hpp"

namespace tpgx::codegen {

std::vector<GeneratedFile> support_files(const GeneratedLibrary& library);

// The flags every generated C file compiles cleanly with (gcc, clang, arm-none-eabi-gcc).
inline constexpr const char* kStrictCFlags[] = {"-std=c99", "-Wall", "-Wextra", "-Werror",
                                                "-pedantic"};
// The Cortex-M4 build that sizes are quoted for (an M4F, as on flight controllers).
inline constexpr const char* kCortexM4Flags[] = {"-mcpu=cortex-m4", "-mthumb", "-mfloat-abi=hard",
                                                 "-mfpu=fpv4-sp-d16", "-Os"};

}  // namespace tpgx::codegen
