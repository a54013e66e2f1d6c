# Google Benchmark programs. They are run by hand (bench/run_segy_bench.sh), never by ctest.
add_executable(segy_bench segy_bench.cpp)
target_link_libraries(segy_bench PRIVATE seisview::segy seisview_options benchmark::benchmark)
