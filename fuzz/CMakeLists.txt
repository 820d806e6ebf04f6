# libFuzzer harnesses (clang only; configure with -DFASTSIM_FUZZ=ON, see scripts/fuzz.sh).
foreach(h net_xml scenario_json checkpoint run_json)
  add_executable(fuzz-${h} ${h}.cpp)
  target_link_libraries(fuzz-${h} PRIVATE fastsim_ppo)
  target_link_options(fuzz-${h} PRIVATE -fsanitize=fuzzer)
endforeach()
