# Fuzz targets (docs/reliability.md). Each target is one LLVMFuzzerTestOneInput; with
# -DALA_FUZZ=ON and clang it is linked with libFuzzer (fuzz_<name>), and always with the plain
# replay driver (replay_<name>), which the test suite runs over the seed corpus in a few
# seconds (Fuzz.Replay*): every input that once crashed stays in the corpus as a regression.
set(ALA_FUZZ_TARGETS strict_json scene model obj)
set(fuzz_strict_json_LIBS ala_framework_core)
set(fuzz_scene_LIBS ala_lighting)
set(fuzz_model_LIBS ala_lighting)
set(fuzz_obj_LIBS ala_lighting)
foreach(name ${ALA_FUZZ_TARGETS})
  add_executable(replay_${name} fuzz_${name}.cpp replay_main.cpp)
  target_link_libraries(replay_${name} PRIVATE ${fuzz_${name}_LIBS} ala_build_options)
  target_compile_options(replay_${name} PRIVATE ${ALA_WARNINGS})
  add_test(NAME Fuzz.Replay_${name} COMMAND replay_${name} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name})
  set_tests_properties(Fuzz.Replay_${name} PROPERTIES TIMEOUT 120)
  if(ALA_FUZZ)
    add_executable(fuzz_${name} fuzz_${name}.cpp)
    target_link_libraries(fuzz_${name} PRIVATE ${fuzz_${name}_LIBS} ala_build_options)
    target_compile_options(fuzz_${name} PRIVATE ${ALA_WARNINGS} -fsanitize=fuzzer)
    target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  endif()
endforeach()
