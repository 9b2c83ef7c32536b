# Boost.Test unit tests, one executable per source folder (tests/<folder>/ mirrors <folder>/).
# Each executable is registered with ctest under the label "unit".
function(inflate_unit_test folder)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${folder}/*.cpp)
  if(NOT sources)
    return()
  endif()
  set(target unit_${folder})
  add_executable(${target} ${CMAKE_CURRENT_SOURCE_DIR}/unit_main.cpp ${sources})
  target_link_libraries(${target} PRIVATE ${ARGN} Boost::unit_test_framework)
  target_compile_definitions(${target} PRIVATE BOOST_TEST_DYN_LINK
    INFLATE_SOURCE_DIR="${PROJECT_SOURCE_DIR}" INFLATE_PYTHON="${INFLATE_PYTHON}")
  target_include_directories(${target} PRIVATE ${PROJECT_SOURCE_DIR})
  add_test(NAME ${target} COMMAND ${target} --log_level=test_suite --report_level=short)
  set_tests_properties(${target} PROPERTIES LABELS unit)
endfunction()

inflate_unit_test(geometry geometry)
inflate_unit_test(gas gas)
inflate_unit_test(contact contact geometry mechanics)
inflate_unit_test(mechanics mechanics geometry)
inflate_unit_test(springmass springmass geometry)
inflate_unit_test(apps inflate_driver)
if(INFLATE_OUTER_BUILD)
  return()  # the sanitized build (cmake/sanitized_build.cmake): the unit tests above, without deal.II
endif()
inflate_unit_test(fem_reference fem_reference springmass geometry)

if(TARGET inflate)
# Command-line contract (exit codes, messages, outputs read back by independent readers).
add_test(NAME cli_contract
  COMMAND ${CMAKE_COMMAND} -E env INFLATE=$<TARGET_FILE:inflate> INFLATE_FEM_MPI=$<TARGET_FILE:inflate_fem_mpi> PYTHON=${INFLATE_PYTHON}
          bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_cli.sh ${CMAKE_CURRENT_BINARY_DIR}/cli_work)
set_tests_properties(cli_contract PROPERTIES LABELS unit)
# Issue #16: guards before work, exact errors for bad input, verdicts and outputs that are not lost.
add_test(NAME cli_guards
  COMMAND ${CMAKE_COMMAND} -E env INFLATE=$<TARGET_FILE:inflate> PYTHON=${INFLATE_PYTHON}
          bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_guards.sh ${CMAKE_CURRENT_BINARY_DIR}/cli_guards_work)
set_tests_properties(cli_guards PROPERTIES LABELS unit)
# The fuzzers' findings (fuzz/regressions.txt): each input exits 2 with FILE: KEY: problem.
add_test(NAME cli_fuzz_regressions
  COMMAND ${CMAKE_COMMAND} -E env INFLATE=$<TARGET_FILE:inflate>
          bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_fuzz_regressions.sh ${CMAKE_CURRENT_BINARY_DIR}/cli_fuzz_regressions_work)
set_tests_properties(cli_fuzz_regressions PROPERTIES LABELS unit)
# Byte-for-byte repeatability of a gas-coupled run with self-contact (issue #16 item 6).
add_test(NAME cli_repeatable
  COMMAND ${INFLATE_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/cli/check_repeatable.py $<TARGET_FILE:inflate>
          ${PROJECT_SOURCE_DIR}/scenes/one_fold_tube.json ${CMAKE_CURRENT_BINARY_DIR}/cli_repeatable_work)
set_tests_properties(cli_repeatable PROPERTIES LABELS unit)
# Checkpoint and resume (issue #16 item 5): stopped (at chosen steps, by SIGTERM, SIGINT, SIGKILL)
# and resumed runs give every output byte of the uninterrupted run; bad checkpoints are refused.
add_test(NAME cli_resume
  COMMAND ${INFLATE_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/cli/check_resume.py $<TARGET_FILE:inflate>
          ${PROJECT_SOURCE_DIR}/scenes/one_fold_tube.json ${CMAKE_CURRENT_BINARY_DIR}/cli_resume_work)
set_tests_properties(cli_resume PROPERTIES LABELS unit)
# Issue #17: every output byte the same on 1 and 2 threads (spring-mass and FE), and the solvers'
# Hilbert numbering against the mesh's own within round-off (outputs in the user's numbering).
add_test(NAME cli_threads_numbering
  COMMAND ${INFLATE_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/cli/check_threads_numbering.py $<TARGET_FILE:inflate>
          ${PROJECT_SOURCE_DIR}/scenes/one_fold_tube.json ${CMAKE_CURRENT_BINARY_DIR}/cli_threads_numbering_work)
set_tests_properties(cli_threads_numbering PROPERTIES LABELS unit PROCESSORS 2)
# The case registry against its documentation: README.md's case table names exactly the cases of
# `inflate verify --list`, and every case folder has its README.md.
add_test(NAME verification_registry
  COMMAND ${INFLATE_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/verification/check_case_table.py
          $<TARGET_FILE:inflate> ${PROJECT_SOURCE_DIR})
set_tests_properties(verification_registry PROPERTIES LABELS unit)
endif()

# The distributed FE solver on 2 MPI ranks (own main: MPI_Init before Boost.Test). As root,
# OpenMPI needs --allow-run-as-root; --oversubscribe lets 2 ranks run beside other tests.
add_executable(unit_fem_reference_mpi ${CMAKE_CURRENT_SOURCE_DIR}/fem_reference_mpi/test_distributed.cpp)
target_link_libraries(unit_fem_reference_mpi PRIVATE fem_reference geometry Boost::unit_test_framework)
target_compile_definitions(unit_fem_reference_mpi PRIVATE BOOST_TEST_DYN_LINK)
target_include_directories(unit_fem_reference_mpi PRIVATE ${PROJECT_SOURCE_DIR})
add_test(NAME unit_fem_reference_mpi
  COMMAND ${MPIEXEC_EXECUTABLE} ${MPIEXEC_NUMPROC_FLAG} 2 --allow-run-as-root --oversubscribe
          $<TARGET_FILE:unit_fem_reference_mpi> --log_level=test_suite --report_level=short)
set_tests_properties(unit_fem_reference_mpi PROPERTIES LABELS unit PROCESSORS 2)

# The layers of README "Layout": springmass and fem_reference depend on mechanics and geometry
# only, never on each other (an include across the layers fails this test).
add_test(NAME layer_dependencies COMMAND ${INFLATE_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/layers/check_layers.py ${PROJECT_SOURCE_DIR})
set_tests_properties(layer_dependencies PROPERTIES LABELS unit)

# One run loop for both solvers: the same history columns and summary keys, and the physics of
# both within the known difference of the two discretisations (tests/solvers/check_solvers_agree.py).
if(TARGET inflate)
add_test(NAME solvers_agree
  COMMAND ${INFLATE_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/solvers/check_solvers_agree.py $<TARGET_FILE:inflate>
          ${CMAKE_CURRENT_SOURCE_DIR}/solvers/scenes ${CMAKE_CURRENT_BINARY_DIR}/solvers_work $<TARGET_FILE:inflate_fem_mpi>)
set_tests_properties(solvers_agree PROPERTIES LABELS unit)
endif()
