# deploy (DESIGN 2): the saflip-fw Debian package for the target being built (`cpack`, or the
# package step of the `nuc` / `aarch64` workflows): the program, its configuration as conffiles
# (an upgrade keeps the operator's edits), the systemd unit, the receive-buffer sysctl, a system
# user and the log directory (postinst), and Depends: computed by dpkg-shlibdeps against the
# target's own libraries (the bullseye sysroot of a cross build).
set(SAFLIP_DEB_ARCH "" CACHE STRING "Debian architecture of the package (empty: the target's, or the build machine's)")
set(deb_arch ${SAFLIP_DEB_ARCH})
if(NOT deb_arch AND SAFLIP_SYSROOT_ARCH)
  set(deb_arch ${SAFLIP_SYSROOT_ARCH})
elseif(NOT deb_arch)
  execute_process(COMMAND dpkg --print-architecture OUTPUT_VARIABLE deb_arch OUTPUT_STRIP_TRAILING_WHITESPACE)
endif()
if(SAFLIP_TARGET)
  set(package_target ${SAFLIP_TARGET})
else()
  set(package_target native)
endif()

if(TARGET saflip_fw)
  install(TARGETS saflip_fw RUNTIME DESTINATION bin COMPONENT saflip-fw)
else()
  message(STATUS "deploy: no saflip_fw target yet: the package holds the unit and configuration only")
endif()
# The firmware's commented example configuration and its mission, as shipped in this folder.
foreach(conf saflip.yaml mission.yaml)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${conf})
    install(FILES ${conf} DESTINATION /etc/saflip PERMISSIONS OWNER_READ OWNER_WRITE GROUP_READ WORLD_READ
            COMPONENT saflip-fw)
  endif()
endforeach()
install(FILES saflip-fw.service DESTINATION /lib/systemd/system COMPONENT saflip-fw)
install(FILES 60-saflip-fw.conf DESTINATION /usr/lib/sysctl.d COMPONENT saflip-fw)
install(FILES ${PROJECT_SOURCE_DIR}/README.md DESTINATION share/doc/saflip-fw COMPONENT saflip-fw)

# Depends: dpkg-shlibdeps on the built program, run by cpack itself (CPACK_PROJECT_CONFIG_FILE)
# so it sees the binary the package holds; in a cross build against the sysroot's libraries and
# their bullseye symbol files.
set(shlibdeps_libdirs)
if(CMAKE_SYSROOT)
  set(shlibdeps_libdirs ${CMAKE_SYSROOT}/lib/${SAFLIP_TARGET_TRIPLE} ${CMAKE_SYSROOT}/usr/lib/${SAFLIP_TARGET_TRIPLE})
endif()
if(TARGET saflip_fw)
  set(shlibdeps_binary $<TARGET_FILE:saflip_fw>)
else()
  set(shlibdeps_binary "")
endif()
configure_file(cpack_project_config.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/cpack_project_config.cmake.gen @ONLY)
file(GENERATE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/cpack_project_config.cmake
     INPUT ${CMAKE_CURRENT_BINARY_DIR}/cpack_project_config.cmake.gen)

set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME saflip-fw)
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_CONTACT "saflip flight-software team <saflip@localhost>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "saflip flight software (Surface Adaptive First-Look Inspection Planner)")
set(CPACK_PACKAGE_DESCRIPTION "saflip-fw plans and flies view poses along an open-pit mine face from LiDAR, IMU and\nthe autopilot's pose, as a real-time systemd service. Built for the target ${package_target}.")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_DEBIAN_PACKAGE_ARCHITECTURE ${deb_arch})
set(CPACK_DEBIAN_PACKAGE_SECTION misc)
set(CPACK_DEBIAN_PACKAGE_PRIORITY optional)
# The file name names the target: the NUC's package is built for its CPU (-march=skylake), so it
# must not be mistaken for a portable amd64 one.
set(CPACK_DEBIAN_FILE_NAME "saflip-fw_${PROJECT_VERSION}_${package_target}.deb")
# passwd: useradd in postinst. The library dependencies come from dpkg-shlibdeps (above).
set(CPACK_DEBIAN_PACKAGE_DEPENDS "passwd")
set(CPACK_DEBIAN_PACKAGE_CONTROL_EXTRA
    ${CMAKE_CURRENT_SOURCE_DIR}/debian/conffiles ${CMAKE_CURRENT_SOURCE_DIR}/debian/postinst
    ${CMAKE_CURRENT_SOURCE_DIR}/debian/prerm ${CMAKE_CURRENT_SOURCE_DIR}/debian/postrm)
set(CPACK_DEBIAN_PACKAGE_CONTROL_STRICT_PERMISSION ON)
set(CPACK_PROJECT_CONFIG_FILE ${CMAKE_CURRENT_BINARY_DIR}/cpack_project_config.cmake)
set(CPACK_PACKAGE_DIRECTORY ${PROJECT_BINARY_DIR}/package)
include(CPack)

# The unit passes `systemd-analyze verify` as installed (the program must be there: systemd-analyze
# checks that ExecStart= can be executed).
find_program(SAFLIP_SYSTEMD_ANALYZE systemd-analyze)
if(TARGET saflip_fw AND SAFLIP_SYSTEMD_ANALYZE AND SAFLIP_BUILD_TESTS)
  add_test(NAME deploy.unit_verify
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/verify_unit.sh ${PROJECT_BINARY_DIR} ${CMAKE_CURRENT_BINARY_DIR}/unit_stage)
  set_tests_properties(deploy.unit_verify PROPERTIES LABELS unit TIMEOUT 60)
elseif(TARGET saflip_fw AND SAFLIP_BUILD_TESTS)
  message(WARNING "systemd-analyze not found: deploy.unit_verify is not run (toolchain/install-deps.sh installs systemd)")
endif()

# The package installs into a real bullseye system and its --check accepts the installed
# configuration (deploy/install_test.sh). Label `deploy`: it needs root and the network, and
# minutes the first time (debootstrap), so it is not in the default test run; after the package
# step: `ctest --preset nuc-install` (or `ctest -L deploy` in any build of this architecture).
set(SAFLIP_INSTALL_TEST_ROOT ${PROJECT_SOURCE_DIR}/build/bullseye-root CACHE PATH
    "Debian bullseye root deploy.install_bullseye installs the package into (made once)")
if(TARGET saflip_fw AND SAFLIP_BUILD_TESTS AND CMAKE_CROSSCOMPILING)
  add_test(NAME deploy.install_bullseye
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/install_test.sh ${CPACK_PACKAGE_DIRECTORY} ${SAFLIP_INSTALL_TEST_ROOT})
  set_tests_properties(deploy.install_bullseye PROPERTIES LABELS deploy TIMEOUT 1200 SKIP_RETURN_CODE 77 RUN_SERIAL TRUE)
endif()
