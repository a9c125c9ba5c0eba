umf_add_test(test_viewport SOURCES test_viewport.cpp LIBS umf_widgets LABELS gui)
umf_add_test(test_main_window SOURCES test_main_window.cpp LIBS umf_ui LABELS "gui;slow" TIMEOUT 600)
umf_add_test(test_translations SOURCES test_translations.cpp LIBS umf_ui LABELS gui)
umf_add_test(test_language_switch SOURCES test_language_switch.cpp LIBS umf_ui LABELS gui)
umf_add_test(test_cancel SOURCES test_cancel.cpp LIBS umf_ui LABELS "gui;slow" TIMEOUT 900)
# It times the GUI's answer to Cancel: a test beside it on the two cores starves the redraw of
# the kept state (2.5 s once, 0.66 s alone), so it runs alone.
set_tests_properties(test_cancel PROPERTIES RUN_SERIAL TRUE)
umf_add_test(test_workflow SOURCES test_workflow.cpp LIBS umf_ui nlohmann_json::nlohmann_json LABELS "gui;slow" TIMEOUT 1200)
umf_add_test(test_sessions_panel SOURCES test_sessions_panel.cpp LIBS umf_ui LABELS gui)
umf_add_test(test_loops_panel SOURCES test_loops_panel.cpp LIBS umf_ui LABELS gui)
umf_add_test(test_project_document SOURCES test_project_document.cpp LIBS umf_ui LABELS gui)
umf_add_test(test_checkpoints_panel SOURCES test_checkpoints_panel.cpp LIBS umf_ui LABELS gui)
umf_add_test(test_layouts SOURCES test_layouts.cpp LIBS umf_ui LABELS "gui;slow" TIMEOUT 900)
# Pipeline → Run on Cluster… runs the CLI's `batch` as a child process.
umf_add_test(test_cluster_dialog SOURCES test_cluster_dialog.cpp LIBS umf_ui LABELS "gui;slow" TIMEOUT 900)
target_compile_definitions(test_cluster_dialog PRIVATE UMF_CLI_PATH="$<TARGET_FILE:uav-mapfusion-cli>")
add_dependencies(test_cluster_dialog uav-mapfusion-cli)
