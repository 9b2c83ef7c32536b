# libFuzzer targets (README "Fuzzing and sanitizers", fuzz/README.md), built only in the sanitized
# build (cmake/sanitized_build.cmake: clang, ASan + UBSan, libFuzzer coverage on every library).
foreach(target scene gas_scene msh)
  add_executable(fuzz_${target} fuzz_${target}.cpp)
  target_link_libraries(fuzz_${target} PRIVATE inflate_driver)
  target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
endforeach()
