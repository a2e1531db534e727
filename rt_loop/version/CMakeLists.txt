# saflip_version: the generated header <saflip/version.hpp> (version, git revision, target, build
# type, compiler) for `saflip-fw --version`. It is rewritten at every build but only when its text
# changes, so a new commit shows without a reconfigure and an unchanged tree recompiles nothing.
# SAFLIP_TARGET comes from the cross toolchain files (x86_64-nuc, aarch64); a native build names
# its processor.
if(SAFLIP_TARGET)
  set(saflip_version_target ${SAFLIP_TARGET})
else()
  set(saflip_version_target "native-${CMAKE_SYSTEM_PROCESSOR}")
endif()
set(saflip_version_header ${CMAKE_CURRENT_BINARY_DIR}/include/saflip/version.hpp)
set(saflip_version_args
    -DOUT=${saflip_version_header} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DVERSION=${PROJECT_VERSION}
    -DTARGET=${saflip_version_target} -DBUILD_TYPE=${CMAKE_BUILD_TYPE}
    "-DCOMPILER=${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION}")
# Once now, so the header exists for tools that read compile_commands.json before a build.
execute_process(COMMAND ${CMAKE_COMMAND} ${saflip_version_args} -P ${CMAKE_CURRENT_SOURCE_DIR}/write_version.cmake)
add_custom_target(saflip_version_header
  COMMAND ${CMAKE_COMMAND} ${saflip_version_args} -P ${CMAKE_CURRENT_SOURCE_DIR}/write_version.cmake
  BYPRODUCTS ${saflip_version_header}
  VERBATIM)
add_library(saflip_version INTERFACE)
target_include_directories(saflip_version INTERFACE ${CMAKE_CURRENT_BINARY_DIR}/include)
add_dependencies(saflip_version saflip_version_header)
add_library(saflip::saflip_version ALIAS saflip_version)
# For tests/version: what the header must say.
set_target_properties(saflip_version PROPERTIES SAFLIP_VERSION_TARGET ${saflip_version_target})
