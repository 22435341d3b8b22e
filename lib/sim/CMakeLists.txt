# Synthetic scenes with exact ground truth, noise and outlier models (docs/SIMULATION.md). Eigen only.
handeye_add_library(NAME sim
  SOURCES src/random.cpp src/scene.cpp src/noise.cpp src/yang2025.cpp
          src/pnp_noise.cpp src/grid_plan.cpp src/jia2024.cpp src/render.cpp src/corners.cpp
          src/render_targets.cpp src/target_print.cpp
  PUBLIC_DEPS handeye::geometry
  PRIVATE_DEPS ${OpenCV_LIBS})
