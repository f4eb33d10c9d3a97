# One test executable per concern; all register with ctest.
set(SQ_TESTS test_beam test_dynamics test_cantilever test_status)
foreach(t ${SQ_TESTS})
  add_executable(${t} ${t}.c)
  target_link_libraries(${t} PRIVATE squama)
  target_include_directories(${t} PRIVATE ${CMAKE_SOURCE_DIR}/tests)
  add_test(NAME ${t} COMMAND ${t})
endforeach()
add_test(NAME cli COMMAND bash ${CMAKE_SOURCE_DIR}/tests/test_cli.sh $<TARGET_FILE:squama_cli>)
