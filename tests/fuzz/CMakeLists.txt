# libFuzzer targets, one per reader (docs/RELIABILITY.md "Fuzzing"). Built only with
# -DRAMENO_FUZZ=ON and clang (make fuzz configures build-fuzz/ so): the library modules are
# compiled with -fsanitize=fuzzer-no-link,address,undefined by the top level, each target here is
# linked with -fsanitize=fuzzer (libFuzzer's main). Every target links rameno_io only, which
# brings the modules below it (sim, anatomy, mocap, model, math, core) and not ik, eval, report,
# pipeline or the CLI, so `cmake --build build-fuzz --target rameno_fuzzers` compiles about a
# third of the project.
set(RAMENO_FUZZ_TARGETS tsv trc c3d x3d vrml bvh joint_legacy joint_xml marker_set chain_file truth)
set(RAMENO_FUZZ_TARGETS ${RAMENO_FUZZ_TARGETS} PARENT_SCOPE)
add_custom_target(rameno_fuzzers)
foreach(name ${RAMENO_FUZZ_TARGETS})
  add_executable(${name}_fuzz ${name}_fuzz.cpp)
  target_link_libraries(${name}_fuzz PRIVATE rameno_io rameno_warnings)
  target_compile_options(${name}_fuzz PRIVATE -fsanitize=fuzzer)
  target_link_options(${name}_fuzz PRIVATE -fsanitize=fuzzer)
  set_target_properties(${name}_fuzz PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/fuzz)
  add_dependencies(rameno_fuzzers ${name}_fuzz)
endforeach()
