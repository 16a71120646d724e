#pragma once
/// @file
/// The memory policy of cairn's processes (the command-line tool, the DDS components, the
/// benchmarks).
///
/// Touching a page the process has not touched before costs a page fault. On virtual machines
/// that hand freed guest memory back to the host the fault is far dearer than on bare metal: on
/// the 2-core development VM one fresh 4 KiB page costs about 75 us (64 MiB: 1.2 s; the same
/// memset on touched pages: 21 ms). glibc's defaults return large freed blocks (mmap'd above a
/// dynamic threshold, and the heap's top above 128 KiB) to the kernel, so every scene loaded or
/// fitted pays those faults again: loading mOSD test57 (307200 points) took 73 ms CPU per load
/// with the defaults and 10 ms with freed memory kept.
///
/// keepFreedMemory() is called once by each process's main(); library code never changes the
/// process's allocator settings.

namespace cairn {

/// Makes the C library's allocator keep freed memory for reuse instead of handing it back to
/// the kernel: blocks up to 32 MiB come from the heap (not from mmap), and the heap is never
/// trimmed. The resident size then stays at its high-water mark. Returns false (and changes
/// nothing) where the allocator does not support it (not glibc, or a sanitizer's allocator).
/// Does not throw.
bool keepFreedMemory() noexcept;

}  // namespace cairn
