# umf_core: the engine. Plain C++20 on Eigen, PCL, Ceres, GeographicLib, OpenCV; never Qt.
add_library(umf_core STATIC
  common/error.cpp
  common/input_file.cpp
  common/atomic_file.cpp
  common/json_input.cpp
  common/point_cloud.cpp
  common/memory.cpp
  common/stage_timing.cpp
  common/pose.cpp
  common/versions.cpp
  common/progress.cpp
  pipeline/workspace.cpp
  pipeline/rtk_cache.cpp
  pipeline/scene_graph_cache.cpp
  pipeline/rtk_json.cpp
  pipeline/overlap_check.cpp
  pipeline/input_check.cpp
  sim/checkpoints.cpp
  sim/scene.cpp
  sim/scene_sampler.cpp
  sim/presets.cpp
  sim/flight.cpp
  sim/livox.cpp
  sim/survey.cpp
  sim/random_survey.cpp
  io/tum.cpp
  io/pcd.cpp
  io/checkpoints.cpp
  io/geo.cpp
  io/rtk.cpp
  io/time_base.cpp
  io/nmea.cpp
  io/rosbag.cpp
  io/session.cpp
  io/ply_reader.cpp
  export/crs_converter.cpp
  export/las.cpp
  export/ply.cpp
  export/map_export.cpp
  export/las_merge.cpp
  export/las_tiles.cpp
  export/trajectory_export.cpp
  project/project.cpp
  rtk/motion_window.cpp
  rtk/dtw.cpp
  rtk/local_gp.cpp
  common/rigid_align.cpp
  rtk/time_alignment.cpp
  rtk/own_frames.cpp
  rtk/clock_search.cpp
  place/voxel_grid.cpp
  place/btc.cpp
  place/side_tree.cpp
  place/icp.cpp
  place/point_tree.cpp
  graph/keyframes.cpp
  graph/loops.cpp
  graph/session_graph.cpp
  graph/root_frame.cpp
  graph/scene_graph.cpp
  graph/scene_graph_io.cpp
  eval/ground_truth.cpp
  eval/baselines.cpp
  eval/gp_coverage.cpp
  eval/held_spans.cpp
  eval/loop_eval.cpp
  eval/map_eval.cpp
  eval/trajectory_eval.cpp
  eval/map_assembly.cpp
  eval/checkpoint_eval.cpp
  eval/checkpoint_json.cpp
  report/accuracy_report.cpp
  report/svg_figures.cpp
  eval/overlap_qa.cpp
  optim/coarse.cpp
  optim/fine.cpp
  pipeline/run.cpp
  pipeline/scene_problem.cpp
  pipeline/run_outputs.cpp
  pipeline/report_json.cpp
  pipeline/figures_json.cpp
  pipeline/parameters.cpp
  pipeline/project_run.cpp
  pipeline/workflow.cpp
  pipeline/slurm_workflow.cpp
  pipeline/proving_ground.cpp
  pipeline/ablation.cpp
  pipeline/loop_bench.cpp
)
target_include_directories(umf_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(umf_core PRIVATE UMF_VERSION="${PROJECT_VERSION}")
# Public: only what the widely included headers expose (std, Eigen, tl::expected).
target_link_libraries(umf_core
  PUBLIC Eigen3::Eigen tl::expected
  PRIVATE nlohmann_json::nlohmann_json TBB::tbb Ceres::ceres ${PCL_LIBRARIES}
          ${OpenCV_LIBS} PkgConfig::GEOGRAPHICLIB PkgConfig::LIBLZ4 BZip2::BZip2)
target_include_directories(umf_core SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_compile_definitions(umf_core PRIVATE ${PCL_DEFINITIONS})
umf_project_target(umf_core)
