umf_add_test(test_viewport SOURCES test_viewport.cpp LIBS umf_widgets LABELS gui)
umf_add_test(test_main_window SOURCES test_main_window.cpp LIBS umf_ui LABELS "gui;slow" TIMEOUT 600)
umf_add_test(test_translations SOURCES test_translations.cpp LIBS umf_ui LABELS gui)
umf_add_test(test_workflow SOURCES test_workflow.cpp LIBS umf_ui nlohmann_json::nlohmann_json LABELS "gui;slow" TIMEOUT 1200)
