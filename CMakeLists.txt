cmake_minimum_required(VERSION 3.20)
project(tentacle VERSION 0.1.0 DESCRIPTION "surrogate-assisted multi-objective design optimisation" LANGUAGES C)

set(CMAKE_C_STANDARD 11)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
set(CMAKE_C_VISIBILITY_PRESET hidden)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "build type" FORCE)
endif()

option(TN_WERROR "turn warnings into errors" OFF)
option(TN_ASAN "build with AddressSanitizer" OFF)
option(TN_UBSAN "build with UndefinedBehaviorSanitizer" OFF)
option(TN_TESTS "build the tests" ON)
option(TN_FUZZ "build the libFuzzer targets (clang)" OFF)
set(TN_MPI "AUTO" CACHE STRING "MPI support: AUTO, ON or OFF")
set(TN_PLUGIN_FILTER ".*" CACHE STRING "build only the plugin folders whose path matches this regex")

include(GNUInstallDirs)
include(cmake/TentacleWarnings.cmake)
include(cmake/TentacleLink.cmake)
include(cmake/TentacleDeps.cmake)
include(cmake/TentaclePlugin.cmake)
if(TN_FUZZ)
  if(NOT CMAKE_C_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "TN_FUZZ needs clang: -DCMAKE_C_COMPILER=clang")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

set(TN_PLUGIN_BUILD_DIR ${CMAKE_BINARY_DIR}/plugins)
set(TN_PLUGIN_INSTALL_DIR ${CMAKE_INSTALL_LIBDIR}/tentacle/plugins)
file(MAKE_DIRECTORY ${TN_PLUGIN_BUILD_DIR})

add_subdirectory(core)

# Every plugin folder with a CMakeLists.txt: plugins/<kind>/<name>/
file(GLOB TN_PLUGIN_DIRS CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/plugins/*/*/CMakeLists.txt)
list(SORT TN_PLUGIN_DIRS)
foreach(f ${TN_PLUGIN_DIRS})
  get_filename_component(d ${f} DIRECTORY)
  if(d MATCHES "${TN_PLUGIN_FILTER}")
    add_subdirectory(${d})
  endif()
endforeach()

if(TN_FUZZ)
  add_subdirectory(fuzz)
endif()

if(TN_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

install(DIRECTORY include/tentacle DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})

# The SDK: pkg-config (tentacle.pc) and CMake (find_package(tentacle)) for plugins built out of
# the tree against the installed headers.
include(CMakePackageConfigHelpers)
file(RELATIVE_PATH TN_PC_PREFIX_REL ${CMAKE_INSTALL_FULL_LIBDIR}/pkgconfig ${CMAKE_INSTALL_PREFIX})
configure_file(cmake/tentacle.pc.in ${CMAKE_BINARY_DIR}/tentacle.pc @ONLY)
configure_file(cmake/tentacle-host.pc.in ${CMAKE_BINARY_DIR}/tentacle-host.pc @ONLY)
install(FILES ${CMAKE_BINARY_DIR}/tentacle.pc ${CMAKE_BINARY_DIR}/tentacle-host.pc
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
install(EXPORT tentacleTargets NAMESPACE tentacle:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/tentacle)
configure_package_config_file(cmake/tentacleConfig.cmake.in ${CMAKE_BINARY_DIR}/tentacleConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/tentacle)
write_basic_package_version_file(${CMAKE_BINARY_DIR}/tentacleConfigVersion.cmake COMPATIBILITY SameMajorVersion)
install(FILES ${CMAKE_BINARY_DIR}/tentacleConfig.cmake ${CMAKE_BINARY_DIR}/tentacleConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/tentacle)
