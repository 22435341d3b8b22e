# io: datasets (manifest, ViSP, RWHE-Calib and jin3d layouts, fixed-point files), camera
# intrinsics (ViSP camera.xml, OpenCV YAML), ground truth, atomic writes. Depends on geometry only (DESIGN.md section 4).
handeye_add_library(NAME io
  SOURCES src/error.cpp src/file_util.cpp src/input_file.cpp src/yaml_checks.cpp src/text_scan.cpp src/image_header.cpp src/io_util.cpp src/pose_yaml.cpp src/camera_files.cpp
          src/truth.cpp src/manifest.cpp src/manifest_target.cpp src/points.cpp src/dataset.cpp src/dataset_target.cpp src/lookalike.cpp src/plausibility.cpp
          src/pose_presets.cpp src/pose_source.cpp src/pose_table.cpp src/dataset_poses.cpp
  PUBLIC_DEPS handeye::geometry
  PRIVATE_DEPS yaml-cpp ${VISP_LIBRARIES} ${OpenCV_LIBS})
