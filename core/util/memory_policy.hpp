#pragma once
// How the process hands memory back to the kernel. glibc returns freed blocks above 128 KiB (and
// the top of the heap) to the kernel at once, so the next large buffer of the same size (the next
// trace, report or statistics pass) is faulted in page by page again. On this project's VM a
// fresh 4 KiB page costs about 12 microseconds (bench_explain's fresh_page_touch), which made a
// freshly allocated trace cost several times its recording. Programs call keep_freed_memory()
// once at start; libraries never change the policy on their own.
namespace tpgx {

// Keeps up to 512 MiB of freed memory in the process for reuse, and serves blocks up to 32 MiB
// (glibc's maximum threshold) from the heap rather than from fresh mappings. No effect under a
// sanitizer's allocator.
void keep_freed_memory();

}  // namespace tpgx
