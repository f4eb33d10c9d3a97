cmake_minimum_required(VERSION 3.20)
project(squama VERSION 0.2.0 LANGUAGES C)

# squama: a discrete-beam model of a snake's ventral scale catching on a
# flexible pillar (Marvi, Cook, Streator, Hu).  The physics lives in
# libsquama; the CLI, tests, benchmarks and examples are its clients.

set(CMAKE_C_STANDARD 11)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "" FORCE)
endif()

option(SQUAMA_WERROR     "Treat warnings as errors" ON)
option(SQUAMA_SANITIZE   "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(SQUAMA_TESTS      "Build the test suite" ON)
option(SQUAMA_BENCH      "Build the benchmarks" ON)
option(SQUAMA_MPI        "Run sweeps across processes with MPI (if found)" ON)
option(SQUAMA_FUZZ       "Build the libFuzzer harnesses (clang)" OFF)

# Reproducible floating point: no fast-math, no fused multiply-add
# contraction, so results repeat across machines and compilers.
add_compile_options(-Wall -Wextra -Wpedantic -ffp-contract=off -fno-fast-math)
if(SQUAMA_WERROR)
  add_compile_options(-Werror)
endif()
if(SQUAMA_FUZZ)
  # coverage for the library; the harnesses link libFuzzer's main
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
if(SQUAMA_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()

include(GNUInstallDirs)
find_package(PkgConfig REQUIRED)
pkg_check_modules(GSL REQUIRED IMPORTED_TARGET gsl)
pkg_check_modules(INIH REQUIRED IMPORTED_TARGET inih)
pkg_check_modules(NLOPT REQUIRED IMPORTED_TARGET nlopt)
# SHA-256 of copied path tables and of sweep log records (GNU Nettle)
pkg_check_modules(NETTLE REQUIRED IMPORTED_TARGET nettle)
# the CLI's figures (cairo driver) and report.html (GitHub-flavoured markdown)
pkg_check_modules(PLPLOT REQUIRED IMPORTED_TARGET plplot)
pkg_check_modules(CMARK REQUIRED IMPORTED_TARGET libcmark-gfm)
# integrator.method = implicit: SUNDIALS ARKODE (Debian's libsundials-dev;
# libsundials_arkode carries its serial vector, dense matrix and solver)
find_path(SUNDIALS_INCLUDE_DIR arkode/arkode_arkstep.h REQUIRED)
find_library(SUNDIALS_ARKODE_LIBRARY sundials_arkode REQUIRED)
add_library(sundials_arkode INTERFACE)
target_include_directories(sundials_arkode INTERFACE ${SUNDIALS_INCLUDE_DIR})
target_link_libraries(sundials_arkode INTERFACE ${SUNDIALS_ARKODE_LIBRARY})
find_package(OpenMP REQUIRED COMPONENTS C)
if(SQUAMA_MPI)
  find_package(MPI COMPONENTS C)
endif()

# The version and the git revision are recorded in every output.
# (tools/version.cmake, at configure time and again at every build)
set(SQUAMA_VERSION_ARGS -DSRC=${CMAKE_SOURCE_DIR} -DOUT=${CMAKE_BINARY_DIR}/generated/squama_version.h
                        -DVERSION=${PROJECT_VERSION} -P ${CMAKE_SOURCE_DIR}/tools/version.cmake)
execute_process(COMMAND ${CMAKE_COMMAND} ${SQUAMA_VERSION_ARGS})
add_custom_target(squama_revision COMMAND ${CMAKE_COMMAND} ${SQUAMA_VERSION_ARGS}
                  BYPRODUCTS ${CMAKE_BINARY_DIR}/generated/squama_version.h VERBATIM)
# the last commit's time dates the man pages (reproducible builds)
execute_process(COMMAND git log -1 --format=%ct WORKING_DIRECTORY ${CMAKE_SOURCE_DIR}
                OUTPUT_VARIABLE SQUAMA_SOURCE_EPOCH OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)

# The library's objects, compiled once for both libraries: position
# independent, and with hidden visibility so that only the functions
# squama.h marks SQ_API leave the shared library.
set(SQUAMA_SOURCES
  src/status.c
  src/util.c
  src/digest.c
  src/io_table.c
  src/io_path.c
  src/beam.c
  src/model.c
  src/model_validate.c
  src/modal.c
  src/state.c
  src/kinematics.c
  src/chain.c
  src/passive.c
  src/broadphase.c
  src/narrowphase.c
  src/friction.c
  src/contact.c
  src/dynamics.c
  src/observe.c
  src/stability.c
  src/contact_events.c
  src/implicit.c
  src/integrate.c
  src/driver.c
  src/statics.c
  src/elastica.c
  src/scenario_cantilever.c
  src/scenario_common.c
  src/scenario_engagement.c
  src/scenario_glass_arm.c
  src/scenario_load_cell.c
  src/scenario_belly.c
  src/run_keys.c
  src/run_key_table.c
  src/run_validate.c
  src/run_items.c
  src/run_defaults.c
  src/run_file.c
  src/run.c
  src/analysis.c
  src/sweep.c
  src/sweep_refine.c
  src/sweep_rows.c
  src/fit.c
  src/sensitivity.c
)
add_library(squama_objects OBJECT ${SQUAMA_SOURCES})
add_dependencies(squama_objects squama_revision)
set_target_properties(squama_objects PROPERTIES POSITION_INDEPENDENT_CODE ON
  C_VISIBILITY_PRESET hidden)
target_include_directories(squama_objects
  PUBLIC  $<BUILD_INTERFACE:${CMAKE_SOURCE_DIR}/include>
  PRIVATE ${CMAKE_SOURCE_DIR}/src ${CMAKE_BINARY_DIR}/generated)
target_link_libraries(squama_objects PUBLIC PkgConfig::GSL PkgConfig::INIH PkgConfig::NLOPT PkgConfig::NETTLE sundials_arkode m)

# libsquama.a: what the CLI, the tests and the benchmarks link (and what
# tests/test_layers.sh reads per object file).
add_library(squama STATIC $<TARGET_OBJECTS:squama_objects>)
target_include_directories(squama PUBLIC
  $<BUILD_INTERFACE:${CMAKE_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(squama PUBLIC PkgConfig::GSL PkgConfig::INIH PkgConfig::NLOPT PkgConfig::NETTLE sundials_arkode m)

# libsquama.so.SOVERSION: for programs and the Python package.  The
# SONAME's number is the ABI's: it goes up whenever a program built against
# the previous release would break (a public struct's layout, a function's
# signature or meaning changes), whatever the project's version says.  It
# starts at 0 with squama 0.2.0, the first release that installs a shared
# library; from 1.0 on it follows the project's major version.
set(SQUAMA_SOVERSION 0)
if(NOT SQUAMA_FUZZ)
  add_library(squama_shared SHARED $<TARGET_OBJECTS:squama_objects>)
  set_target_properties(squama_shared PROPERTIES OUTPUT_NAME squama
    VERSION ${PROJECT_VERSION} SOVERSION ${SQUAMA_SOVERSION} EXPORT_NAME squama)
  target_include_directories(squama_shared INTERFACE
    $<BUILD_INTERFACE:${CMAKE_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_link_libraries(squama_shared PRIVATE PkgConfig::GSL PkgConfig::INIH PkgConfig::NLOPT PkgConfig::NETTLE sundials_arkode m)
  # every symbol resolved at link time: a missing dependency fails the build
  # (not under the sanitizers, whose runtime the executable brings)
  if(NOT SQUAMA_SANITIZE)
    target_link_options(squama_shared PRIVATE -Wl,--no-undefined)
  endif()
  add_library(squama::squama ALIAS squama_shared)
  # the header's declarations for the Python package (cffi), beside the library
  add_custom_command(OUTPUT ${CMAKE_BINARY_DIR}/python/squama_cdef.h
    COMMAND bash ${CMAKE_SOURCE_DIR}/tools/gen-cdef.sh ${CMAKE_C_COMPILER}
            ${CMAKE_SOURCE_DIR}/include/squama/squama.h ${CMAKE_BINARY_DIR}/python/squama_cdef.h
    DEPENDS ${CMAKE_SOURCE_DIR}/include/squama/squama.h ${CMAKE_SOURCE_DIR}/tools/gen-cdef.sh
    COMMENT "squama_cdef.h for the Python package")
  add_custom_target(python_cdef ALL DEPENDS ${CMAKE_BINARY_DIR}/python/squama_cdef.h)
endif()

add_executable(squama_cli
  cli/main.c
  cli/options.c
  cli/out.c
  cli/out_text.c
  cli/cmd_describe.c
  cli/cmd_cantilever.c
  cli/cmd_reproduce.c
  cli/cmd_run.c
  cli/cmd_analysis.c
  cli/cmd_sweep.c
  cli/sweep_run.c
  cli/cmd_fit.c
  cli/cmd_sensitivity.c
  cli/cmd_plot.c
  cli/paper.c
  cli/studies.c
  cli/fig.c
  cli/plots.c
  cli/plot_sweep.c
  cli/plot_sobol.c
  cli/plot_belly.c
  cli/study_belly.c
  cli/study_load_cell.c
  cli/study_sensitivity.c
  cli/draw.c
  cli/report_html.c
)
set_target_properties(squama_cli PROPERTIES OUTPUT_NAME squama)
target_compile_definitions(squama_cli PRIVATE _POSIX_C_SOURCE=200809L
  SQUAMA_EXAMPLES_DIR="${CMAKE_SOURCE_DIR}/examples")
target_include_directories(squama_cli PRIVATE ${CMAKE_SOURCE_DIR}/cli ${CMAKE_BINARY_DIR}/generated)
target_link_libraries(squama_cli PRIVATE squama OpenMP::OpenMP_C PkgConfig::PLPLOT PkgConfig::CMARK)
if(SQUAMA_MPI AND MPI_C_FOUND)
  target_link_libraries(squama_cli PRIVATE MPI::MPI_C)
  target_compile_definitions(squama_cli PRIVATE SQUAMA_HAVE_MPI=1)
  message(STATUS "squama: sweeps across processes with MPI")
else()
  message(STATUS "squama: built without MPI (sweeps use threads only)")
endif()

# ---- install: cmake --install BUILD --prefix P ----------------------------
# P/include/squama/squama.h, P/lib/libsquama.a and libsquama.so.0, the
# pkg-config file and CMake package, P/bin/squama, its man pages and bash
# completion, and the Python package beside the library.
install(FILES include/squama/squama.h DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/squama)
install(TARGETS squama ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(TARGETS squama_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
if(TARGET squama_shared)
  install(TARGETS squama_shared EXPORT squamaTargets
    LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
    INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  install(EXPORT squamaTargets NAMESPACE squama:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/squama)
  include(CMakePackageConfigHelpers)
  configure_package_config_file(cmake/squamaConfig.cmake.in
    ${CMAKE_BINARY_DIR}/cmake/squamaConfig.cmake
    INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/squama
    PATH_VARS CMAKE_INSTALL_INCLUDEDIR)
  # 0.x: a new minor version may change the interface
  write_basic_package_version_file(${CMAKE_BINARY_DIR}/cmake/squamaConfigVersion.cmake
    VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
  install(FILES ${CMAKE_BINARY_DIR}/cmake/squamaConfig.cmake
                ${CMAKE_BINARY_DIR}/cmake/squamaConfigVersion.cmake
          DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/squama)
endif()

# The Python package goes to the prefix's site folder (the layout
# `python3 -m site` uses for a prefix: lib/python3.X/site-packages), with a
# note of where the library is relative to it.
find_program(SQUAMA_PYTHON_PROBE NAMES python3)
set(_py_candidates /usr/bin/python3 ${SQUAMA_PYTHON_PROBE})
if(NOT SQUAMA_PYTHON)
  foreach(py ${_py_candidates})
    if(EXISTS "${py}")
      execute_process(COMMAND "${py}" -c "import numpy, cffi" RESULT_VARIABLE _py_rc
                      OUTPUT_QUIET ERROR_QUIET)
      if(_py_rc EQUAL 0)
        set(SQUAMA_PYTHON "${py}" CACHE FILEPATH "Python 3 with numpy and cffi (the package's tests)")
        break()
      endif()
    endif()
  endforeach()
endif()
set(_pyver "3")
if(SQUAMA_PYTHON)
  execute_process(COMMAND "${SQUAMA_PYTHON}" -c
                  "import sys; print('%d.%d' % sys.version_info[:2])"
                  OUTPUT_VARIABLE _pyver OUTPUT_STRIP_TRAILING_WHITESPACE)
  message(STATUS "squama: Python package tests with ${SQUAMA_PYTHON} (${_pyver})")
else()
  message(STATUS "squama: no python3 with numpy and cffi: the Python package is not tested")
endif()
set(SQUAMA_INSTALL_PYTHONDIR "lib/python${_pyver}/site-packages" CACHE STRING
    "where the Python package goes, relative to the prefix")
file(RELATIVE_PATH _py_to_lib "/p/${SQUAMA_INSTALL_PYTHONDIR}/squama" "/p/${CMAKE_INSTALL_LIBDIR}")
string(REGEX REPLACE "/$" "" _py_to_lib "${_py_to_lib}")
file(WRITE ${CMAKE_BINARY_DIR}/python/_install.py
  "# written by cmake --install: where libsquama is, from this package's folder\n"
  "LIBDIR = \"${_py_to_lib}\"\n"
  "SONAME = \"libsquama.so.${SQUAMA_SOVERSION}\"\n")
if(TARGET squama_shared)
  install(DIRECTORY python/squama/ DESTINATION ${SQUAMA_INSTALL_PYTHONDIR}/squama
          FILES_MATCHING PATTERN "*.py" PATTERN "__pycache__" EXCLUDE)
  install(FILES ${CMAKE_BINARY_DIR}/python/_install.py ${CMAKE_BINARY_DIR}/python/squama_cdef.h
          DESTINATION ${SQUAMA_INSTALL_PYTHONDIR}/squama)
endif()

# pkg-config: relocatable (the prefix from the file's own folder)
file(RELATIVE_PATH SQUAMA_PC_PREFIX_FROM_PCDIR "/p/${CMAKE_INSTALL_LIBDIR}/pkgconfig" "/p")
string(REGEX REPLACE "/$" "" SQUAMA_PC_PREFIX_FROM_PCDIR "${SQUAMA_PC_PREFIX_FROM_PCDIR}")
configure_file(cmake/squama.pc.in ${CMAKE_BINARY_DIR}/squama.pc @ONLY)
install(FILES ${CMAKE_BINARY_DIR}/squama.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)

# man pages from the CLI's own help (help2man): squama(1) and one page per
# command, squama-run(1) ...
find_program(HELP2MAN help2man)
if(HELP2MAN)
  add_custom_command(OUTPUT ${CMAKE_BINARY_DIR}/man/squama.1
    COMMAND bash ${CMAKE_SOURCE_DIR}/tools/make-man.sh $<TARGET_FILE:squama_cli> ${CMAKE_BINARY_DIR}/man
            ${SQUAMA_SOURCE_EPOCH}
    DEPENDS squama_cli ${CMAKE_SOURCE_DIR}/tools/make-man.sh
    COMMENT "man pages (help2man)")
  add_custom_target(man ALL DEPENDS ${CMAKE_BINARY_DIR}/man/squama.1)
  install(DIRECTORY ${CMAKE_BINARY_DIR}/man/ DESTINATION ${CMAKE_INSTALL_MANDIR}/man1
          FILES_MATCHING PATTERN "*.1")
else()
  message(STATUS "squama: help2man not found: no man pages (tools/install-deps.sh installs it)")
endif()
install(FILES cli/squama.bash DESTINATION ${CMAKE_INSTALL_DATADIR}/bash-completion/completions
        RENAME squama)

if(SQUAMA_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(SQUAMA_BENCH)
  add_subdirectory(bench)
endif()
if(SQUAMA_FUZZ)
  add_subdirectory(fuzz)
endif()
