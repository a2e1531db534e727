# The generated <saflip/version.hpp> says what was built: this project's version, a real git
# revision, the target and the build type of this build.
saflip_add_test(NAME test_version SOURCES test_version.cpp LIBS saflip_version)
target_compile_definitions(test_version PRIVATE
  SAFLIP_EXPECTED_VERSION="${PROJECT_VERSION}"
  SAFLIP_EXPECTED_TARGET="$<TARGET_PROPERTY:saflip_version,SAFLIP_VERSION_TARGET>"
  SAFLIP_EXPECTED_BUILD_TYPE="${CMAKE_BUILD_TYPE}")
