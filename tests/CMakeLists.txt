# One test executable per concern; all register with ctest.
set(SQ_TESTS test_beam test_dynamics test_carrier test_belly test_cantilever test_status test_contact test_contact_geometry test_engagement test_run_config test_fit test_sensitivity)
foreach(t ${SQ_TESTS})
  add_executable(${t} ${t}.c)
  target_link_libraries(${t} PRIVATE squama)
  target_include_directories(${t} PRIVATE ${CMAKE_SOURCE_DIR}/tests)
  target_compile_definitions(${t} PRIVATE SQUAMA_SOURCE_DIR="${CMAKE_SOURCE_DIR}" _POSIX_C_SOURCE=200809L)
  add_test(NAME ${t} COMMAND ${t})
endforeach()
# white-box: the stability bound against the linearised system's eigenvalues
add_executable(test_stability test_stability.c)
target_link_libraries(test_stability PRIVATE squama)
target_include_directories(test_stability PRIVATE ${CMAKE_SOURCE_DIR}/tests ${CMAKE_SOURCE_DIR}/src)
add_test(NAME test_stability COMMAND test_stability)
# white-box: the fit's search on problems with known answers
add_executable(test_search test_search.c)
target_link_libraries(test_search PRIVATE squama)
target_include_directories(test_search PRIVATE ${CMAKE_SOURCE_DIR}/tests ${CMAKE_SOURCE_DIR}/src)
add_test(NAME test_search COMMAND test_search)
add_executable(compare_csv compare_csv.c)
target_link_libraries(compare_csv PRIVATE squama)

add_test(NAME docs COMMAND bash ${CMAKE_SOURCE_DIR}/tests/test_docs.sh $<TARGET_FILE:squama_cli>)
add_test(NAME layers COMMAND bash ${CMAKE_SOURCE_DIR}/tests/test_layers.sh $<TARGET_FILE:squama>)
add_test(NAME cli COMMAND bash ${CMAKE_SOURCE_DIR}/tests/test_cli.sh $<TARGET_FILE:squama_cli>)
add_test(NAME sweep COMMAND bash ${CMAKE_SOURCE_DIR}/tests/test_sweep.sh $<TARGET_FILE:squama_cli> ${CMAKE_SOURCE_DIR}/examples)
add_test(NAME sensitivity_cli COMMAND bash ${CMAKE_SOURCE_DIR}/tests/test_sensitivity.sh $<TARGET_FILE:squama_cli> ${CMAKE_SOURCE_DIR}/examples)
add_test(NAME faults COMMAND bash ${CMAKE_SOURCE_DIR}/tests/test_faults.sh $<TARGET_FILE:squama_cli> ${CMAKE_SOURCE_DIR}/examples)
add_test(NAME figures COMMAND bash ${CMAKE_SOURCE_DIR}/tests/test_figures.sh $<TARGET_FILE:squama_cli> ${CMAKE_SOURCE_DIR}/examples)
if(SQUAMA_SANITIZE)
  set(report_mode subset)
else()
  set(report_mode full)
endif()
add_test(NAME examples COMMAND bash ${CMAKE_SOURCE_DIR}/tests/test_examples.sh $<TARGET_FILE:squama_cli> $<TARGET_FILE:compare_csv> ${report_mode})
add_test(NAME report COMMAND bash ${CMAKE_SOURCE_DIR}/tests/test_report.sh $<TARGET_FILE:squama_cli> ${CMAKE_SOURCE_DIR}/examples ${report_mode})
add_test(NAME bad_inputs COMMAND bash ${CMAKE_SOURCE_DIR}/tests/test_bad_inputs.sh $<TARGET_FILE:squama_cli> ${CMAKE_SOURCE_DIR}/tests/bad_inputs)

# the README's C example, built against the library and run
add_executable(example_pillar ${CMAKE_SOURCE_DIR}/examples/c/pillar.c)
target_link_libraries(example_pillar PRIVATE squama)
add_test(NAME example_c COMMAND example_pillar)

# cmake --install into a scratch prefix; programs built against it through
# pkg-config and find_package (not under the sanitizers: an uninstrumented
# program cannot load an instrumented libsquama.so)
if(NOT SQUAMA_SANITIZE AND TARGET squama_shared)
  add_test(NAME install COMMAND bash ${CMAKE_SOURCE_DIR}/tests/test_install.sh ${CMAKE_BINARY_DIR}
           ${CMAKE_C_COMPILER} $<TARGET_FILE:example_pillar>)
endif()

# the Python package (python/squama over libsquama.so) against the CLI;
# python/examples/fig5.py draws Fig. 5 with matplotlib
if(SQUAMA_PYTHON AND TARGET squama_shared AND NOT SQUAMA_SANITIZE)
  add_test(NAME python COMMAND ${SQUAMA_PYTHON} ${CMAKE_SOURCE_DIR}/tests/test_python.py)
  set_tests_properties(python PROPERTIES ENVIRONMENT
    "SQUAMA_LIBRARY=$<TARGET_FILE:squama_shared>;SQUAMA_CLI=$<TARGET_FILE:squama_cli>;SQUAMA_EXAMPLE_C=$<TARGET_FILE:example_pillar>;PYTHONDONTWRITEBYTECODE=1")
endif()

# the Fig. 7 map's step against half of it (bench/map_accuracy.py, plain
# python3); not under the sanitizers, where the 126 engagements take minutes
if(NOT SQUAMA_SANITIZE)
  find_program(SQUAMA_PLAIN_PYTHON NAMES python3)
  if(SQUAMA_PLAIN_PYTHON)
    add_test(NAME map_convergence COMMAND bash ${CMAKE_SOURCE_DIR}/tests/test_map_convergence.sh
             $<TARGET_FILE:squama_cli> ${CMAKE_SOURCE_DIR}/examples ${SQUAMA_PLAIN_PYTHON})
  endif()
endif()

# issue 11, item 2: the implicit method against RK4 at a quarter of its
# largest stable step, on the glass-arm examples (the fast cases that meet
# every bound, at the glass-arm examples' tolerance 1e-6; bench/accuracy.py runs
# all 48 and prints the worst)
if(SQUAMA_PYTHON AND TARGET squama_shared AND NOT SQUAMA_SANITIZE)
  add_test(NAME accuracy COMMAND ${SQUAMA_PYTHON} ${CMAKE_SOURCE_DIR}/bench/accuracy.py
           --candidate implicit:1e-6 --cases glass_arm_a3,glass_arm_a3.5,fig7_20_9)
  set_tests_properties(accuracy PROPERTIES ENVIRONMENT
    "SQUAMA_LIBRARY=$<TARGET_FILE:squama_shared>;PYTHONDONTWRITEBYTECODE=1")
endif()

# messages after a progress display start on a line of their own (a terminal, by script(1))
add_test(NAME progress COMMAND bash ${CMAKE_SOURCE_DIR}/tests/test_progress.sh $<TARGET_FILE:squama_cli> ${CMAKE_SOURCE_DIR}/examples)
