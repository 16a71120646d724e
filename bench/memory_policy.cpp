// Every benchmark runs with the memory policy of cairn's processes (core/process_memory.h):
// freed memory is kept for reuse, as in the command-line tool and the DDS components.
#include "cairn/core/process_memory.h"

namespace {
const bool kKeepFreedMemory = cairn::keepFreedMemory();
}  // namespace
