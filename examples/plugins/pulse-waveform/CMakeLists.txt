# pulse: an example waveform plugin built against an installed tentacle.
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=/where/tentacle/is && cmake --build build
#   TENTACLE_PLUGIN_PATH=$PWD/build tentacle plugins pulse
cmake_minimum_required(VERSION 3.20)
project(tentacle-pulse VERSION 1.0.0 LANGUAGES C)

find_package(tentacle 0.1 REQUIRED)

tentacle_add_plugin(pulse SOURCES pulse.c LIBS m)
if(CMAKE_C_COMPILER_ID MATCHES "GNU|Clang")
  target_compile_options(pulse PRIVATE -Wall -Wextra -Wshadow -Wstrict-prototypes
                                       -Wmissing-prototypes)
endif()

# Optional: `cmake --install build` puts pulse.so beside tentacle's own plugins.
install(TARGETS pulse LIBRARY DESTINATION ${TENTACLE_PLUGIN_DIR})
