// Subcommand registration (internal to the CLI library).
#pragma once

#include <CLI/CLI.hpp>
#include <cstdint>
#include <functional>
#include <string>
#include <ostream>

#include "handeye/geometry/camera.h"
#include "handeye/geometry/pose.h"
#include "handeye/geometry/target.h"

namespace handeye::cli {

// Each Add* registers its subcommand and returns the function that runs it after parsing.
using Runner = std::function<int(std::ostream& out, std::ostream& err)>;
Runner AddCalibrate(CLI::App& app);
Runner AddSimulate(CLI::App& app);
Runner AddMethods(CLI::App& app);
Runner AddIntrinsics(CLI::App& app);
Runner AddEvaluate(CLI::App& app);
Runner AddTcp(CLI::App& app);
Runner AddCompare(CLI::App& app);
Runner AddPlan(CLI::App& app);
Runner AddRepeatability(CLI::App& app);
// handeye simulate --scenario jia2024 --images (simulate.cpp): the camera to render with, the
// renderer of one sample's image (in place of its pose_cPo file) and the flags for the record.
struct Jia2024Images {
  std::function<CameraIntrinsics(const CameraIntrinsics& scenario_camera)> scale_camera;
  std::function<void(const std::string& dir, const std::string& id, const CameraIntrinsics& camera,
                     const BoardSpec& board, const Pose& cam_from_target_true)> render;
  std::string flags;
};
struct OutputFlags;
// handeye simulate --scenario jia2024 (tools/cli/src/grid.cpp); noise_px < 0 keeps the default.
int RunSimulateJia2024(const OutputFlags& output, std::uint64_t seed, double noise_px, std::ostream& out,
                       const Jia2024Images* images = nullptr);
Runner AddDetect(CLI::App& app);
Runner AddCheck(CLI::App& app);
Runner AddExport(CLI::App& app);

const char* Version();

}  // namespace handeye::cli
