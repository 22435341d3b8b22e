handeye_add_test(NAME sim/scene SOURCES scene_test.cpp DEPS handeye::sim)
handeye_add_test(NAME sim/noise SOURCES noise_test.cpp DEPS handeye::sim)
handeye_add_test(NAME sim/random SOURCES random_test.cpp DEPS handeye::sim)
handeye_add_test(NAME sim/yang2025 SOURCES yang2025_test.cpp DEPS handeye::sim)
