# libFuzzer targets (clang only; configure with -DUAV_SANITIZE=fuzzer-no-link,address,undefined
# so the library is instrumented too). scripts/fuzz.sh builds and runs them. The harnesses are
# also compiled into uav_tests, which replays tests/fuzz_regressions and fuzz/seeds.
foreach(name calibration poses pfm stereo mono mavlink)
  add_executable(fuzz_${name} fuzz_entry.cpp harness_${name}.cpp)
  target_compile_definitions(fuzz_${name} PRIVATE UAV_FUZZ_HARNESS=fuzz_${name})
  target_link_libraries(fuzz_${name} PRIVATE uavision)
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
endforeach()
