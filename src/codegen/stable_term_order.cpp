// GiNaC orders the operands of sums and products by hashes seeded with the addresses of their
// types' names, so with address-space randomisation the text it prints (term order, the
// numbering of temporaries, the last bits of generated sums) changes from one run to the next
// with libginac's load address. The program whose output is text meant to be kept, the kernel
// generator (the build's kernels, run-time kernels, and derive's and export's text through
// kept_text), runs once more with randomisation off: then the same input gives the same bytes
// every time with the same libraries.
#include "punchline/codegen.hpp"

#ifdef __linux__
#include <sys/personality.h>
#include <unistd.h>
#endif

namespace punchline {

void rerun_with_stable_term_order(char** argv) {
#ifdef __linux__
    const int current = personality(0xffffffff);
    if (current == -1 || (current & ADDR_NO_RANDOMIZE)) return;
    // where refused (a sandbox) the output is as correct, only not byte-reproducible
    if (personality(static_cast<unsigned long>(current) | ADDR_NO_RANDOMIZE) == -1) return;
    execv("/proc/self/exe", argv);  // returns only on failure: go on as we are
#else
    (void)argv;
#endif
}

}  // namespace punchline
