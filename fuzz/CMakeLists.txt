# libFuzzer targets (preset "fuzz": clang++ with -fsanitize=fuzzer-no-link,address,undefined
# for the library; the targets link -fsanitize=fuzzer). tools/fuzz.sh runs each one for a
# fixed time on its seed corpus in fuzz/corpus/<target>.
foreach(t config particle_csv sweep checkpoint)
  add_executable(fuzz_${t} fuzz_${t}.cpp)
  target_link_libraries(fuzz_${t} PRIVATE crumble_lib)
  target_link_options(fuzz_${t} PRIVATE -fsanitize=fuzzer,address,undefined)
endforeach()
