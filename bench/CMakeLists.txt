# Benchmarks (timed figures never go into pass/fail tests).
add_executable(bench_springmass bench_springmass.cpp)
target_link_libraries(bench_springmass PRIVATE springmass geometry)
