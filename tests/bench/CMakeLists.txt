# Google Benchmark targets: built by the ci preset (-DUMF_BUILD_BENCHMARKS=ON), never run by
# the test command.
add_executable(bench_rtk bench_rtk.cpp)
target_link_libraries(bench_rtk PRIVATE umf_core benchmark::benchmark)
umf_project_target(bench_rtk)
if(UMF_BUILD_GUI)
  add_executable(bench_viewport bench_viewport.cpp)
  target_link_libraries(bench_viewport PRIVATE umf_widgets benchmark::benchmark)
  umf_project_target(bench_viewport)
endif()
add_executable(bench_place bench_place.cpp)
target_link_libraries(bench_place PRIVATE umf_core benchmark::benchmark)
umf_project_target(bench_place)
