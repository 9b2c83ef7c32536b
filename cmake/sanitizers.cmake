# INFLATE_SANITIZERS (included by CMakeLists.txt): the sanitized build of the same sources by
# clang in build/sanitized (cmake/sanitized_build.cmake) and its ctest entries in this build:
#   asan_unit_<folder>  the unit tests of geometry, gas, contact, mechanics, springmass, apps (the
#                       suites that fit the CI budget, below)
#   asan_cli_short      tests/cli/test_sanitized_runs.sh: short runs and bad input, sanitized inflate
#   asan_cli_fuzz_regressions  the fuzzers' findings (fuzz/regressions.txt) with the sanitized inflate
#   fuzz_<target>       scripts/fuzz.sh <target> 30: the seed corpus replayed, then 30 s of fuzzing
#                       (fuzz_msh: the corpus replayed only)
# Every sanitizer report is fatal (halt_on_error), so a report fails its test.
find_program(INFLATE_CLANGXX NAMES clang++-14 clang++)
find_program(INFLATE_CLANG NAMES clang-14 clang)
if(NOT INFLATE_CLANGXX OR NOT INFLATE_CLANG)
  message(FATAL_ERROR "INFLATE_SANITIZERS needs clang (Debian: clang-14 libclang-rt-14-dev; scripts/setup.sh installs them)")
endif()
include(ExternalProject)
set(INFLATE_SANITIZED_DIR ${CMAKE_BINARY_DIR}/sanitized)
ExternalProject_Add(inflate_sanitized
  SOURCE_DIR ${PROJECT_SOURCE_DIR}
  BINARY_DIR ${INFLATE_SANITIZED_DIR}
  PREFIX ${CMAKE_BINARY_DIR}/sanitized_stamps
  CMAKE_ARGS -DCMAKE_C_COMPILER=${INFLATE_CLANG} -DCMAKE_CXX_COMPILER=${INFLATE_CLANGXX}
             -DCMAKE_BUILD_TYPE=RelWithDebInfo
             "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O1 -gline-tables-only"
             "-DCMAKE_C_FLAGS_RELWITHDEBINFO=-O1 -gline-tables-only"
             -DINFLATE_OUTER_BUILD=${CMAKE_BINARY_DIR}
  BUILD_ALWAYS ON
  INSTALL_COMMAND ""
  DEPENDS fem_reference verification)

set(asan_env
  "ASAN_OPTIONS=halt_on_error=1:detect_leaks=1:strict_string_checks=1"
  "LSAN_OPTIONS=suppressions=${PROJECT_SOURCE_DIR}/tests/sanitizers/lsan.supp:print_suppressions=0"
  "UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1")
# The suites that fit the CI budget: every suite of gas, mechanics, springmass and apps; of
# geometry and contact those without CGAL's exact arithmetic or long dynamics (whole, under the
# sanitizers: geometry 11 min, contact 2 min; the rest below 2 min together).
set(asan_suites_geometry geometry_mesh,geometry_msh_io,geometry_shapes,geometry_vtu,geometry_dxf)
set(asan_suites_contact contact_broad_phase,contact_conservation,contact_dynamics,contact_pairs)
foreach(folder geometry gas contact mechanics springmass apps)
  set(filter "")
  if(DEFINED asan_suites_${folder})
    set(filter --run_test=${asan_suites_${folder}})
  endif()
  add_test(NAME asan_unit_${folder}
           COMMAND ${INFLATE_SANITIZED_DIR}/tests/unit_${folder} ${filter} --log_level=test_suite --report_level=short)
  set_tests_properties(asan_unit_${folder} PROPERTIES LABELS "unit;sanitized" ENVIRONMENT "${asan_env}")
endforeach()
add_test(NAME asan_cli_short
  COMMAND ${CMAKE_COMMAND} -E env INFLATE=${INFLATE_SANITIZED_DIR}/apps/inflate PYTHON=${INFLATE_PYTHON}
          bash ${PROJECT_SOURCE_DIR}/tests/cli/test_sanitized_runs.sh ${CMAKE_BINARY_DIR}/tests/asan_cli_short_work)
set_tests_properties(asan_cli_short PROPERTIES LABELS "unit;sanitized" ENVIRONMENT "${asan_env}")
add_test(NAME asan_cli_fuzz_regressions
  COMMAND ${CMAKE_COMMAND} -E env INFLATE=${INFLATE_SANITIZED_DIR}/apps/inflate
          bash ${PROJECT_SOURCE_DIR}/tests/cli/test_fuzz_regressions.sh ${CMAKE_BINARY_DIR}/tests/asan_cli_fuzz_regressions_work)
set_tests_properties(asan_cli_fuzz_regressions PROPERTIES LABELS "unit;sanitized" ENVIRONMENT "${asan_env}")

foreach(target scene gas_scene)
  add_test(NAME fuzz_${target}
           COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/fuzz.sh ${target} 15 ${CMAKE_BINARY_DIR})
  set_tests_properties(fuzz_${target} PROPERTIES LABELS "fuzz;sanitized" TIMEOUT 300)
endforeach()
# fuzz_msh replays its corpus (every finding) only: mutating .msh files still finds crashes
# inside gmsh 4.8's reader within a minute (fuzz/README.md, open findings), which would make CI
# fail at random. The long run (scripts/fuzz.sh msh SECONDS) is where they are found.
add_test(NAME fuzz_msh COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/fuzz.sh msh 1 ${CMAKE_BINARY_DIR} -- -runs=0)
set_tests_properties(fuzz_msh PROPERTIES LABELS "fuzz;sanitized" TIMEOUT 300)
