# plate: an example model plugin built against an installed tentacle.
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=/where/tentacle/is && cmake --build build
#   TENTACLE_PLUGIN_PATH=$PWD/build tentacle plugins plate
cmake_minimum_required(VERSION 3.20)
project(tentacle-plate VERSION 1.0.0 LANGUAGES C)

find_package(tentacle 0.1 REQUIRED)

tentacle_add_plugin(plate SOURCES plate.c LIBS m)
if(CMAKE_C_COMPILER_ID MATCHES "GNU|Clang")
  target_compile_options(plate PRIVATE -Wall -Wextra -Wshadow -Wstrict-prototypes
                                       -Wmissing-prototypes)
endif()

# Optional: `cmake --install build` puts plate.so beside tentacle's own plugins.
install(TARGETS plate LIBRARY DESTINATION ${TENTACLE_PLUGIN_DIR})
