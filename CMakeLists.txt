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

find_package(PkgConfig REQUIRED)
pkg_check_modules(GSL REQUIRED IMPORTED_TARGET gsl)
pkg_check_modules(INIH REQUIRED IMPORTED_TARGET inih)
pkg_check_modules(NLOPT REQUIRED IMPORTED_TARGET nlopt)
# the CLI's figures (cairo driver) and report.html (GitHub-flavoured markdown)
pkg_check_modules(PLPLOT REQUIRED IMPORTED_TARGET plplot)
pkg_check_modules(CMARK REQUIRED IMPORTED_TARGET libcmark-gfm)
find_package(OpenMP REQUIRED COMPONENTS C)
if(SQUAMA_MPI)
  find_package(MPI COMPONENTS C)
endif()

# The version and the git revision are recorded in every output.
execute_process(COMMAND git rev-parse --short=12 HEAD
                WORKING_DIRECTORY ${CMAKE_SOURCE_DIR}
                OUTPUT_VARIABLE SQUAMA_GIT_REV OUTPUT_STRIP_TRAILING_WHITESPACE
                ERROR_QUIET RESULT_VARIABLE _git_rc)
if(NOT _git_rc EQUAL 0 OR SQUAMA_GIT_REV STREQUAL "")
  set(SQUAMA_GIT_REV "unknown")
else()
  execute_process(COMMAND git status --porcelain --untracked-files=no
                  WORKING_DIRECTORY ${CMAKE_SOURCE_DIR}
                  OUTPUT_VARIABLE _dirty OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
  if(NOT _dirty STREQUAL "")
    set(SQUAMA_GIT_REV "${SQUAMA_GIT_REV}-dirty")
  endif()
endif()
configure_file(src/version.h.in ${CMAKE_BINARY_DIR}/generated/squama_version.h @ONLY)

add_library(squama
  src/status.c
  src/util.c
  src/io_table.c
  src/io_path.c
  src/beam.c
  src/model.c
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
  src/integrate.c
  src/driver.c
  src/statics.c
  src/elastica.c
  src/scenario_cantilever.c
  src/scenario_common.c
  src/scenario_engagement.c
  src/scenario_glass_arm.c
  src/scenario_load_cell.c
  src/run_keys.c
  src/run_defaults.c
  src/run_file.c
  src/run.c
  src/analysis.c
  src/sweep.c
  src/fit.c
)
target_include_directories(squama
  PUBLIC  ${CMAKE_SOURCE_DIR}/include
  PRIVATE ${CMAKE_SOURCE_DIR}/src ${CMAKE_BINARY_DIR}/generated)
target_link_libraries(squama PUBLIC PkgConfig::GSL PkgConfig::INIH PkgConfig::NLOPT m)

add_executable(squama_cli
  cli/main.c
  cli/options.c
  cli/out.c
  cli/cmd_describe.c
  cli/cmd_cantilever.c
  cli/cmd_reproduce.c
  cli/cmd_run.c
  cli/cmd_analysis.c
  cli/cmd_sweep.c
  cli/cmd_fit.c
  cli/cmd_plot.c
  cli/paper.c
  cli/studies.c
  cli/fig.c
  cli/plots.c
  cli/plot_sweep.c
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
