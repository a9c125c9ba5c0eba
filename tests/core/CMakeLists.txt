umf_add_test(test_point_cloud SOURCES common/test_point_cloud.cpp LIBS umf_core LABELS core)
umf_add_test(test_error SOURCES common/test_error.cpp LIBS umf_core LABELS core)
umf_add_test(test_scene SOURCES sim/test_scene.cpp LIBS umf_core LABELS core)
