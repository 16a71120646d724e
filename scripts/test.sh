#!/bin/sh
# Sets up dependencies, builds cairn and runs the whole test suite.
#   scripts/test.sh             Release build in build/
#   scripts/test.sh --sanitize  ASan+UBSan build in build-asan/
set -eu
ROOT=$(cd "$(dirname "$0")/.." && pwd)
"$ROOT/scripts/setup.sh"
if [ "${1:-}" = "--sanitize" ]; then
  export BUILD_DIR=${BUILD_DIR:-"$ROOT/build-asan"}
  export BUILD_TYPE=RelWithDebInfo
  # alloc_dealloc_mismatch and new_delete_type_mismatch are off for bugs inside Debian's
  # libraries, not ours: PCL's supervoxels free with operator delete what Eigen's allocator
  # malloc'ed (libpcl_segmentation / libpcl_io), and Fast DDS 2.9 deletes its statistics
  # readers through a base of another size (libfastrtps). Every other ASan check stays on.
  export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=0:abort_on_error=1:alloc_dealloc_mismatch=0:new_delete_type_mismatch=0}
  export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
  # -g1 (line tables: ASan's stack traces keep file:line) instead of -g: pcd_io.cpp compiles in
  # 12.1 instead of 16.5 s CPU, with half the object size to link.
  "$ROOT/scripts/build.sh" -DCAIRN_SANITIZE=ON -DCAIRN_BUILD_BENCH=OFF \
    "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O2 -g1 -DNDEBUG"
else
  export BUILD_DIR=${BUILD_DIR:-"$ROOT/build"}
  "$ROOT/scripts/build.sh"
fi
cd "$BUILD_DIR"
ctest --output-on-failure -j"${JOBS:-2}" --timeout 900
