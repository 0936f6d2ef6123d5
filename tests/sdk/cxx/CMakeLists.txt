# A waveform plugin written in C++ and built out of the tree against an installed tentacle
# (find_package), with -Wall -Wextra -pedantic -Werror; check_cxx.sh builds it as C++11 and C++20
# and loads it.
cmake_minimum_required(VERSION 3.20)
project(tentacle-cxx-plugin LANGUAGES C CXX)
find_package(tentacle REQUIRED)
set(CMAKE_CXX_EXTENSIONS OFF)
foreach(n cxxwave cxxmangled)
  add_library(${n} MODULE ${n}.cpp)
  set_target_properties(${n} PROPERTIES PREFIX "" CXX_VISIBILITY_PRESET hidden)
  target_compile_options(${n} PRIVATE -Wall -Wextra -pedantic -Werror)
  target_link_libraries(${n} PRIVATE tentacle::tentacle)
endforeach()
