// malloc_huge_pages.h — `graspd serve` asks glibc's malloc for transparent huge pages.
//
// A server's large buffers (descriptor matrices, their base64, the answer line, uploaded
// clouds) are fresh memory on every request; on a VM whose first touch of a 4 KiB page costs
// ~8 µs, touching them in 2 MiB pages instead makes a large descriptor.compute 1.02–1.19×
// faster (server/README.md). glibc reads its tunables once, at process start, so the only way
// to set glibc.malloc.hugetlb from inside is to start again: when argv is a serve command and
// GLIBC_TUNABLES does not already set glibc.malloc.hugetlb, the process replaces itself (the
// same pid, argv and descriptors; before any thread exists) with the tunable added. The
// restarted process puts GLIBC_TUNABLES back as it was, so that the programs it starts (the
// report's browser) do not inherit it.
//
// Nothing happens for other commands, with a C library without the tunable (glibc before
// 2.35), in secure-execution mode (setuid or file capabilities: glibc drops the tunable there,
// and the restart would repeat), when started through the dynamic loader (/proc/self/exe is
// then the loader), or when GLIBC_TUNABLES=glibc.malloc.hugetlb=0 refuses it. A failed restart
// continues as started, with a line on stderr. Call from main() only, first thing.
#pragma once

#include <string>

namespace graspd::commands {

void use_malloc_huge_pages_when_serving(int argc, char** argv);

// What the start did, for the server's log: "glibc.malloc.hugetlb=1 (restarted for it;
// kernel THP mode madvise)", "glibc.malloc.hugetlb=0 (from GLIBC_TUNABLES)", "not requested
// (…why)".
std::string malloc_huge_pages_state();

}  // namespace graspd::commands
