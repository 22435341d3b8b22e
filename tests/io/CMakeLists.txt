handeye_add_test(NAME io/pose_yaml TIER fast SOURCES pose_yaml_test.cpp DEPS handeye::io
                 REAL_DATA PoseYaml.ReadsTheVispTutorialFile)
handeye_add_test(NAME io/camera_files TIER fast SOURCES camera_files_test.cpp DEPS handeye::io
                 REAL_DATA CameraXml.ReadsTheVispTutorialCamera CameraXml.UnknownCameraNameListsTheNames)
handeye_add_test(NAME io/truth_manifest TIER fast SOURCES truth_manifest_test.cpp DEPS handeye::io)
handeye_add_test(NAME io/file_util TIER fast SOURCES file_util_test.cpp DEPS handeye::io)
handeye_add_test(NAME io/dataset TIER fast SOURCES dataset_test.cpp DEPS handeye::io
                 REAL_DATA LoadDataset.VispPanda2022 LoadDataset.VispPanda2022WithCommandLineBoard
                           LoadDataset.VispFranka2025 LoadDataset.RwheKuka1)
handeye_add_test(NAME io/points TIER fast SOURCES points_test.cpp DEPS handeye::io)
handeye_add_test(NAME io/depth_files TIER fast SOURCES depth_files_test.cpp DEPS handeye::io)
handeye_add_test(NAME io/plausibility TIER fast SOURCES plausibility_test.cpp DEPS handeye::io)
handeye_add_test(NAME io/fuzz_regressions TIER fast SOURCES fuzz_regressions_test.cpp DEPS handeye::io)
handeye_add_test(NAME io/pose_source TIER fast SOURCES pose_source_test.cpp DEPS handeye::io
                 REAL_DATA PoseBlock.RealLayoutsDeclareTheirReading)
handeye_add_test(NAME io/manifest_target TIER fast SOURCES manifest_target_test.cpp DEPS handeye::io)
handeye_add_test(NAME io/input_checks TIER fast SOURCES input_checks_test.cpp DEPS handeye::io)
