# Cross toolchain for the vehicle's Intel NUC i5-8365U (Whiskey Lake) on Ubuntu 20.04 (glibc 2.31):
# clang-14 against a Debian bullseye amd64 sysroot. Used by the `nuc` presets.
#
# Whiskey Lake is a Skylake-client core (AVX2, FMA, BMI2; no AVX-512), and clang 14 has no
# separate name for it, so the default is -march=skylake. SAFLIP_NUC_PORTABLE=ON builds for any
# x86-64 (baseline SSE2) instead, e.g. for a spare computer of unknown model.
set(SAFLIP_TARGET x86_64-nuc)
set(SAFLIP_SYSROOT_ARCH amd64)
set(SAFLIP_TARGET_TRIPLE x86_64-linux-gnu)
set(CMAKE_SYSTEM_PROCESSOR x86_64)
include(${CMAKE_CURRENT_LIST_DIR}/bullseye-clang.cmake)

option(SAFLIP_NUC_PORTABLE "Build for any x86-64 rather than the NUC's Whiskey Lake CPU" OFF)
if(SAFLIP_NUC_PORTABLE)
  string(APPEND SAFLIP_CROSS_CXX_FLAGS " -march=x86-64 -mtune=generic")
else()
  string(APPEND SAFLIP_CROSS_CXX_FLAGS " -march=skylake -mtune=skylake")
endif()
set(CMAKE_CXX_FLAGS_INIT "${SAFLIP_CROSS_CXX_FLAGS}")

# Tests run on the target's ABI: bullseye's own program loader and libraries, never the build
# machine's (a binary that needed glibc 2.34 would fail here exactly as on the NUC). The build
# machine's CPU must have the -march features (any x86-64 made since 2015 does).
set(CMAKE_CROSSCOMPILING_EMULATOR
    "${SAFLIP_SYSROOT}/lib64/ld-linux-x86-64.so.2;--library-path;${SAFLIP_SYSROOT}/lib/x86_64-linux-gnu:${SAFLIP_SYSROOT}/usr/lib/x86_64-linux-gnu")
