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
if(UMF_BUILD_GUI)
  # The GUI's answer to a loop decision on a survey-sized project (UMF_RESOLVE_PROJECT).
  add_executable(bench_gui_resolve bench_gui_resolve.cpp)
  target_link_libraries(bench_gui_resolve PRIVATE umf_ui Qt6::Test benchmark::benchmark)
  umf_project_target(bench_gui_resolve)
endif()
