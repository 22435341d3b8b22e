handeye_add_test(NAME detection/target_pose TIER fast SOURCES target_pose_test.cpp DEPS handeye::detection
                 STATISTICAL EstimateTargetPose.NoisyCornersGiveRmsOfTheNoise)
handeye_add_test(NAME detection/synthetic TIER fast SOURCES synthetic_test.cpp DEPS handeye::detection)
handeye_add_test(NAME detection/bad_input TIER fast SOURCES bad_input_test.cpp DEPS handeye::detection
                 REAL_DATA BadInput.WrongBoardSizeIsNotFoundOrRejected BadInput.TruncatedAndEmptyPngThrow
                           BadInput.BatchKeepsIdsAndDropsOnlyTheBadImages
                           BadInput.IntrinsicsOfAnotherImageSizeAreRejected BadInput.IntrinsicsNeedThreeViews)
handeye_add_test(NAME detection/real_data TIER real-data SOURCES real_data_test.cpp DEPS handeye::detection)
# Separate executable: calibrates intrinsics from 27 images of 1928x1208 px (the slow one).
handeye_add_test(NAME detection/rwhe_intrinsics TIER real-data SOURCES rwhe_intrinsics_test.cpp
                 DEPS handeye::detection)
handeye_add_test(NAME detection/harris_depth TIER fast SOURCES harris_depth_test.cpp DEPS handeye::detection handeye::sim
                 STATISTICAL DepthRead.AveragingNFramesShrinksTheErrorAsOneOverSqrtN)
handeye_add_test(NAME detection/target_views TIER fast SOURCES target_views_test.cpp DEPS handeye::detection handeye::sim)
handeye_add_test(NAME detection/charuco TIER fast SOURCES charuco_test.cpp DEPS handeye::detection handeye::sim)
handeye_add_test(NAME detection/float_depth TIER fast SOURCES float_depth_test.cpp DEPS handeye::detection)
