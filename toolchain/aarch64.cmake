# Cross toolchain for an aarch64 companion computer (Jetson-class, Raspberry Pi 5) on Debian 11+ or
# Ubuntu 20.04+: clang-14 against a Debian bullseye arm64 sysroot, linked by lld. Used by the
# `aarch64` presets. -mcpu is left at the generic armv8-a so one binary serves every board.
set(SAFLIP_TARGET aarch64)
set(SAFLIP_SYSROOT_ARCH arm64)
set(SAFLIP_TARGET_TRIPLE aarch64-linux-gnu)
set(CMAKE_SYSTEM_PROCESSOR aarch64)
include(${CMAKE_CURRENT_LIST_DIR}/bullseye-clang.cmake)
set(CMAKE_CXX_FLAGS_INIT "${SAFLIP_CROSS_CXX_FLAGS}")

# Tests run under Debian's qemu-user, with the sysroot as the root for the loader and libraries.
find_program(SAFLIP_QEMU_AARCH64 NAMES qemu-aarch64 qemu-aarch64-static REQUIRED)
set(CMAKE_CROSSCOMPILING_EMULATOR "${SAFLIP_QEMU_AARCH64};-L;${SAFLIP_SYSROOT}")
