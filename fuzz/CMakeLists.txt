# libFuzzer harnesses (clang): -DSQUAMA_FUZZ=ON -DCMAKE_C_COMPILER=clang
foreach(f fuzz_run_file fuzz_path fuzz_table)
  add_executable(${f} ${f}.c)
  target_link_libraries(${f} PRIVATE squama)
  target_compile_options(${f} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_options(${f} PRIVATE -fsanitize=fuzzer,address,undefined)
endforeach()
