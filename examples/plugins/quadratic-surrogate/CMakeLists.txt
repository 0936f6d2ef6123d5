# quadratic: an example surrogate plugin built against an installed tentacle, with LAPACKE.
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=/where/tentacle/is && cmake --build build
#   TENTACLE_PLUGIN_PATH=$PWD/build tentacle plugins quadratic
cmake_minimum_required(VERSION 3.20)
project(tentacle-quadratic VERSION 1.0.0 LANGUAGES C)

find_package(tentacle 0.1 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(LAPACKE REQUIRED IMPORTED_TARGET lapacke)

tentacle_add_plugin(quadratic SOURCES quadratic.c LIBS PkgConfig::LAPACKE m)
if(CMAKE_C_COMPILER_ID MATCHES "GNU|Clang")
  target_compile_options(quadratic PRIVATE -Wall -Wextra -Wshadow -Wstrict-prototypes
                                           -Wmissing-prototypes)
endif()

# Optional: `cmake --install build` puts quadratic.so beside tentacle's own plugins.
install(TARGETS quadratic LIBRARY DESTINATION ${TENTACLE_PLUGIN_DIR})
