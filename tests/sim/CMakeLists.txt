handeye_add_test(NAME sim/scene TIER fast SOURCES scene_test.cpp DEPS handeye::sim)
handeye_add_test(NAME sim/noise TIER fast SOURCES noise_test.cpp DEPS handeye::sim
                 STATISTICAL AddNoise.SampleStdMatchesRequestedSigmaPerAxis AddNoise.OutlierDirectionsAreUniform)
handeye_add_test(NAME sim/random TIER fast SOURCES random_test.cpp DEPS handeye::sim
                 STATISTICAL Random.UniformStaysInRangeWithUniformMoments Random.StandardNormalMoments
                             Random.UniformIndexHitsEveryValueEvenly)
handeye_add_test(NAME sim/yang2025 TIER fast SOURCES yang2025_test.cpp DEPS handeye::sim)
handeye_add_test(NAME sim/grid_plan TIER fast SOURCES grid_plan_test.cpp DEPS handeye::sim)
handeye_add_test(NAME sim/render TIER fast SOURCES render_test.cpp DEPS handeye::sim)
