# Benchmarks (Google Benchmark): run them by hand on a quiet machine; figures go to
# docs/performance.md together with the command.
find_package(benchmark REQUIRED)
add_executable(bench_dem bench_dem.cc)
target_link_libraries(bench_dem PRIVATE cosmic::micro benchmark::benchmark cosmic::warnings)
add_executable(bench_rev bench_rev.cc)
target_link_libraries(bench_rev PRIVATE cosmic::coupling benchmark::benchmark cosmic::warnings)
add_executable(bench_cell bench_cell.cc)
target_link_libraries(bench_cell PRIVATE cosmic::coupling cosmic::app_cli benchmark::benchmark cosmic::warnings)
