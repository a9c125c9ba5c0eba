# Two executables on the same engine: the GUI and the headless CLI.
add_executable(uav-mapfusion-cli main_cli.cpp cli_commands.cpp cli_options.cpp cli_support.cpp
                                 cli_bench.cpp cli_run.cpp cli_ablation.cpp
                                 cli_robustness.cpp cli_cancel.cpp cli_checkpoints.cpp
                                 cli_report.cpp cli_workflow.cpp)
target_link_libraries(uav-mapfusion-cli PRIVATE umf_core nlohmann_json::nlohmann_json)
umf_project_target(uav-mapfusion-cli)
if(UMF_BUILD_GUI)  # `report --out FILE.pdf` prints with Qt Gui (no widgets, no VTK)
  target_link_libraries(uav-mapfusion-cli PRIVATE umf_pdf)
  target_compile_definitions(uav-mapfusion-cli PRIVATE UMF_HAVE_PDF)
endif()
install(TARGETS uav-mapfusion-cli RUNTIME DESTINATION bin)

if(UMF_BUILD_GUI)
  add_executable(uav-mapfusion main_gui.cpp)
  target_link_libraries(uav-mapfusion PRIVATE umf_ui)
  umf_project_target(uav-mapfusion)
  install(TARGETS uav-mapfusion RUNTIME DESTINATION bin)
endif()

