# libFuzzer targets (clang only): -DTN_FUZZ=ON -DCMAKE_C_COMPILER=clang. Run one with its seed
# corpus, for instance: build-fuzz/fuzz/fuzz_config -max_total_time=60 tests/fuzz/config
foreach(t fuzz_config fuzz_surrogate_load)
  add_executable(${t} ${t}.c)
  target_compile_options(${t} PRIVATE -fsanitize=fuzzer)
  target_link_options(${t} PRIVATE -fsanitize=fuzzer)
  target_link_libraries(${t} PRIVATE tentacle_host tentacle)
  target_compile_definitions(${t} PRIVATE TN_FUZZ_PLUGIN_DIR="${TN_PLUGIN_BUILD_DIR}")
endforeach()
