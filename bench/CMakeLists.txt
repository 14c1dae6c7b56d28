find_package(benchmark REQUIRED)

add_executable(bench_core bench_core.cpp)
target_link_libraries(bench_core PRIVATE predstop::predstop predstop_warnings benchmark::benchmark)

# The default chain replayed at an uptime in float and double (bench/uptime_envelope.py runs it).
add_executable(uptime_chain uptime_chain.cpp)
target_link_libraries(uptime_chain PRIVATE predstop::predstop predstop_warnings)
