# Shared part of the saflip cross toolchains: clang-14 aimed at a Debian 11 (bullseye) sysroot made
# by make-sysroot.sh, so binaries need only bullseye's glibc 2.31 and libstdc++ 10 (Ubuntu 20.04's
# ABI) and nothing of the build machine's newer ones (../shared/notes/cross-deploy.md: the trap).
# The including file sets SAFLIP_TARGET (name), SAFLIP_SYSROOT_ARCH (Debian arch) and
# SAFLIP_TARGET_TRIPLE before including this.

set(CMAKE_SYSTEM_NAME Linux)
set(CMAKE_CXX_COMPILER clang++-14)
set(CMAKE_C_COMPILER clang-14)
set(CMAKE_CXX_COMPILER_TARGET ${SAFLIP_TARGET_TRIPLE})
set(CMAKE_C_COMPILER_TARGET ${SAFLIP_TARGET_TRIPLE})

# The sysroot lives in the build tree by default (one per architecture, shared by every build
# directory under build/), made on the first configure (a few minutes: bullseye is downloaded);
# SAFLIP_SYSROOT picks another.
get_filename_component(_saflip_repo "${CMAKE_CURRENT_LIST_DIR}/.." ABSOLUTE)
set(SAFLIP_SYSROOT "${_saflip_repo}/build/sysroot/${SAFLIP_SYSROOT_ARCH}" CACHE PATH
    "Debian bullseye sysroot for ${SAFLIP_TARGET} (made by toolchain/make-sysroot.sh)")
# The script is idempotent and takes a second when the sysroot is up to date; a try_compile (which
# reads this file again) never runs it.
get_property(_saflip_in_try_compile GLOBAL PROPERTY IN_TRY_COMPILE)
if(NOT _saflip_in_try_compile)
  execute_process(COMMAND "${CMAKE_CURRENT_LIST_DIR}/make-sysroot.sh" ${SAFLIP_SYSROOT_ARCH} "${SAFLIP_SYSROOT}"
                  RESULT_VARIABLE _saflip_sysroot_rc)
  if(NOT _saflip_sysroot_rc EQUAL 0)
    message(FATAL_ERROR "toolchain/make-sysroot.sh ${SAFLIP_SYSROOT_ARCH} ${SAFLIP_SYSROOT} failed")
  endif()
endif()
set(CMAKE_SYSROOT "${SAFLIP_SYSROOT}")

# lld for both targets: one linker that links any architecture, and it follows the sysroot's
# linker scripts (libc.so names /lib/.../libc.so.6) inside the sysroot.
set(CMAKE_EXE_LINKER_FLAGS_INIT "-fuse-ld=lld")
set(CMAKE_SHARED_LINKER_FLAGS_INIT "-fuse-ld=lld")
set(CMAKE_MODULE_LINKER_FLAGS_INIT "-fuse-ld=lld")

# Programs (ctest helpers, clang-format) come from the build machine; libraries, headers and CMake
# packages only from the sysroot, so nothing of the build machine leaks into the binary.
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE ONLY)

# What bullseye's libstdc++ 10 lacks of the C++20 the code uses, completed by small shims
# (toolchain/compat/README.md), searched before the library's own headers. The including file
# appends its CPU flags to SAFLIP_CROSS_CXX_FLAGS.
set(SAFLIP_CROSS_CXX_FLAGS "-isystem ${CMAKE_CURRENT_LIST_DIR}/compat")
# No fused multiply-add contraction: both targets have FMA (the NUC with -march=skylake, every
# aarch64), and clang contracts a*b+c by default, which moves results by an ulp. The planner's
# golden and property tests then disagree with their hand computations and brute-force references
# (OrganisedIndex against brute force at the query radius, ViewStep terms off by 1e-8), so the
# binary would fly arithmetic the native builds never tested. Vectorisation (AVX2) is unaffected.
string(APPEND SAFLIP_CROSS_CXX_FLAGS " -ffp-contract=off")
