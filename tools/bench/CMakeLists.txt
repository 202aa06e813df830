# Benchmarks (Google Benchmark), run by `make bench`; results go to docs/benchmarks.md.
add_executable(bench_render bench_render.cpp)
target_link_libraries(bench_render PRIVATE speechface_render speechface_fixtures speechface_testing benchmark::benchmark)
speechface_warnings(bench_render)

add_executable(bench_subdiv bench_subdiv.cpp)
target_link_libraries(bench_subdiv PRIVATE speechface_head benchmark::benchmark)
speechface_warnings(bench_subdiv)
# Phone HMMs on real speech (a plain program: one training run is the measurement).
add_executable(bench_hmm bench_hmm.cpp)
target_link_libraries(bench_hmm PRIVATE speechface_pipeline)
speechface_warnings(bench_hmm)
# The look issue's measurements on rendered frames (teeth vs skin luminance, upper teeth on
# open vowels): tools/bench/look_stats.cpp, run on make demo's frames.
add_executable(look_stats look_stats.cpp)
target_link_libraries(look_stats PRIVATE sf::openimageio nlohmann_json::nlohmann_json)
speechface_warnings(look_stats)
