# Writes saflip/version.hpp (cmake -P; variables OUT, SOURCE_DIR, VERSION, TARGET, BUILD_TYPE,
# COMPILER). The git revision is `git describe --always --dirty`; "unknown" outside a checkout.
set(revision unknown)
find_program(GIT git)
if(GIT)
  execute_process(COMMAND ${GIT} -C ${SOURCE_DIR} describe --always --dirty --abbrev=12
                  OUTPUT_VARIABLE out RESULT_VARIABLE rc ERROR_QUIET OUTPUT_STRIP_TRAILING_WHITESPACE)
  if(rc EQUAL 0 AND out)
    set(revision ${out})
  endif()
endif()
if(NOT BUILD_TYPE)
  set(BUILD_TYPE "none")
endif()
set(text "#pragma once
// Generated at build time by rt_loop/version/write_version.cmake; do not edit.
// What `saflip-fw --version` prints. Constants only: no allocation, any thread.

#include <string_view>

namespace saflip::version {

inline constexpr std::string_view kVersion = \"${VERSION}\";
inline constexpr std::string_view kGitRevision = \"${revision}\";
inline constexpr std::string_view kTarget = \"${TARGET}\";
inline constexpr std::string_view kBuildType = \"${BUILD_TYPE}\";
inline constexpr std::string_view kCompiler = \"${COMPILER}\";

}  // namespace saflip::version
")
set(old "")
if(EXISTS ${OUT})
  file(READ ${OUT} old)
endif()
if(NOT old STREQUAL text)
  file(WRITE ${OUT} "${text}")
endif()
