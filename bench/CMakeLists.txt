add_executable(bench_step bench_step.c)
target_link_libraries(bench_step PRIVATE squama)
add_executable(table3_explore table3_explore.c)
target_link_libraries(table3_explore PRIVATE squama)
