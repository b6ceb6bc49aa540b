# tests/fuzz: one libFuzzer target per parser (LE_FUZZ=ON, clang; see the `fuzz` preset and scripts/fuzz.sh).
# The libraries are built with -fsanitize=fuzzer-no-link,address,undefined (top-level CMakeLists.txt);
# each target links libFuzzer's main. Seed corpora: tests/fuzz/corpus/<target>/.

# le_add_fuzz_target(name source [library...]): a fuzzer linked against the storage library (the parsers) and
# any other library named.
function(le_add_fuzz_target name source)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE storage::storage ${ARGN})
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  le_set_warnings(${name})
endfunction()

le_add_fuzz_target(fuzz_experiment fuzz_experiment.cpp)
le_add_fuzz_target(fuzz_setting fuzz_setting.cpp)
le_add_fuzz_target(fuzz_controller fuzz_controller.cpp)
le_add_fuzz_target(fuzz_layer fuzz_layer.cpp)
le_add_fuzz_target(fuzz_checkpoint fuzz_checkpoint.cpp)
le_add_fuzz_target(fuzz_manifest fuzz_manifest.cpp)
le_add_fuzz_target(fuzz_generations fuzz_generations.cpp)
le_add_fuzz_target(fuzz_summary fuzz_summary.cpp)
le_add_fuzz_target(fuzz_world fuzz_world.cpp)
le_add_fuzz_target(fuzz_layout fuzz_layout.cpp)
le_add_fuzz_target(fuzz_study_plan fuzz_study_plan.cpp study::study)
le_add_fuzz_target(fuzz_study fuzz_study.cpp study::study)
add_custom_target(fuzz_targets
  DEPENDS fuzz_experiment fuzz_setting fuzz_controller fuzz_layer fuzz_checkpoint fuzz_manifest fuzz_generations
          fuzz_summary fuzz_world fuzz_layout fuzz_study_plan fuzz_study)
