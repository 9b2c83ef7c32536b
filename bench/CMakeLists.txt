# Benchmarks (timed figures never go into pass/fail tests).
add_executable(bench_springmass bench_springmass.cpp)
target_link_libraries(bench_springmass PRIVATE springmass mechanics geometry)

add_executable(bench_gas bench_gas.cpp)
target_link_libraries(bench_gas PRIVATE inflate_driver gas)
target_compile_definitions(bench_gas PRIVATE INFLATE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

add_executable(bench_contact bench_contact.cpp)
target_link_libraries(bench_contact PRIVATE contact geometry springmass)

add_executable(bench_fem bench_fem.cpp)
target_link_libraries(bench_fem PRIVATE fem_reference springmass geometry)
