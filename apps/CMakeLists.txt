# The command-line program `inflate` and the scene driver it shares with verification/.
add_library(inflate_driver STATIC scene.cpp model.cpp run_loop.cpp checkpoint.cpp solver_adapters.cpp hinges.cpp fem_mpi_run.cpp gas_coupling.cpp gas_scene.cpp gas_driver.cpp mesh_builder.cpp guards.cpp json_section.cpp)
target_include_directories(inflate_driver PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(inflate_driver PUBLIC springmass fem_reference mechanics gas contact geometry nlohmann_json::nlohmann_json)

add_executable(inflate main.cpp)
target_link_libraries(inflate PRIVATE inflate_driver verification CLI11::CLI11)
target_compile_definitions(inflate_driver PRIVATE INFLATE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                                  INFLATE_PYTHON="${INFLATE_PYTHON}")

if(INFLATE_OUTER_BUILD)
  return()  # the sanitized build (cmake/sanitized_build.cmake): inflate only
endif()

# The distributed FE run, the worker that runs under mpirun (issue #6 item 4; case fem_mpi).
add_executable(inflate_fem_mpi fem_mpi_main.cpp)
target_link_libraries(inflate_fem_mpi PRIVATE inflate_driver verification CLI11::CLI11)
# `inflate verify fem_mpi` launches the worker: building inflate builds it.
add_dependencies(inflate inflate_fem_mpi)
