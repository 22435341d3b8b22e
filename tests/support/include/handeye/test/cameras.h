// Cameras the tests share: a plain pinhole builder and the intrinsics of the real datasets.
#pragma once

#include "handeye/geometry/camera.h"

namespace handeye::test {

// Pinhole camera without distortion.
inline CameraIntrinsics PinholeCamera(int width_px, int height_px, double fx_px, double fy_px,
                                      double cx_px, double cy_px) {
  CameraIntrinsics c;
  c.width_px = width_px;
  c.height_px = height_px;
  c.fx_px = fx_px;
  c.fy_px = fy_px;
  c.cx_px = cx_px;
  c.cy_px = cy_px;
  return c;
}

// ../shared/datasets/visp-panda-d435-2022/camera.xml: px, py, u0, v0; kud = 0 (no distortion).
inline CameraIntrinsics VispPandaCamera() {
  return PinholeCamera(640, 480, 605.1467, 604.7915, 325.5325, 244.9508);
}

}  // namespace handeye::test
