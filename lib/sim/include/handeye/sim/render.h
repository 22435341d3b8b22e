// Rendered camera images and aligned depth images of a chessboard, for image-level tests with exact
// ground truth (docs/IMAGES_AND_DEPTH.md). Frames and names: docs/FRAMES.md; the board geometry is
// BoardSpec's (corner k = row * cols + col at (col * s, row * s, 0) in the target frame).
//
// Colour images are rendered by exact area coverage: every square of the printed board (and its
// white margin) is a polygon in the image, each pixel gets the area-weighted mean of the albedos
// that cover it (pixel (u, v) is the unit square centred on (u, v), OpenCV's convention). With lens
// distortion the squares are tessellated finely enough that their curved edges stay within 1e-3 px
// of the polygon. Lighting (gain, offset, gradient, per-channel tint), Gaussian blur and sensor noise
// are applied afterwards, in that order, then the image is quantised to 8 bit.
//
// Depth images are what an aligned RealSense depth stream gives: a 16-bit z value (distance along
// the optical axis, not along the ray) per colour pixel, z = value * scale_m_per_unit, 0 = no
// measurement. The scene is the board plane extended as a table. Depth noise grows with the
// square of the range (stereo: sigma_z = z^2 * sigma_disparity / (f * baseline), Intel's
// "Tuning depth cameras for best performance" white paper), and is spatially correlated.
//
// Every draw goes through the std::mt19937_64 passed in (lib/sim/random.h); nothing seeds a
// generator, nothing prints. Invalid options throw std::runtime_error naming the option.
#pragma once

#include <Eigen/Core>
#include <array>
#include <opencv2/core.hpp>
#include <random>

#include "handeye/geometry/camera.h"
#include "handeye/geometry/pose.h"
#include "handeye/geometry/target.h"
#include "handeye/geometry/target_spec.h"

namespace handeye::sim {

struct Lighting {
  // Brightness = albedo * gain * (1 + gradient . (pixel - image centre)) * channel_gain + offset.
  double gain = 1.0;
  double offset_dn = 0.0;  // added to every pixel, 8-bit units (digital numbers)
  // Relative brightness change per pixel from the image centre (x = u, y = v): 1e-3 makes the
  // right edge of a 640 px image 32 % brighter than the centre.
  Eigen::Vector2d gradient_per_px = Eigen::Vector2d::Zero();
  // Blue, green, red gains (OpenCV channel order) of a tinted light; used for colour images.
  std::array<double, 3> channel_gain = {1.0, 1.0, 1.0};
};

// Random lighting as in seed 000's "random light-intensity changes": gain uniform in
// [1 - gain_spread, 1 + gain_spread], offset uniform in [-offset_spread_dn, offset_spread_dn], a
// gradient of uniform direction and magnitude uniform in [0, max_gradient_per_px], channel gains
// uniform in [1 - tint_spread, 1 + tint_spread].
struct LightingRange {
  double gain_spread = 0.25;
  double offset_spread_dn = 15.0;
  double max_gradient_per_px = 6e-4;
  double tint_spread = 0.08;
};
Lighting DrawLighting(const LightingRange& range, std::mt19937_64& rng);

struct ImageRenderOptions {
  // Albedos in [0, 1] (full scale = 255 DN at gain 1): black ink, white paper, the table.
  double dark_albedo = 0.10;
  double light_albedo = 0.85;
  double background_albedo = 0.45;
  // White margin around the outer squares, in squares. 1: enough for OpenCV's detectors, which
  // need a light border around the black outer squares.
  int margin_squares = 1;
  Lighting lighting;
  // Gaussian blur (defocus), 1 sigma in px; 0 = none.
  double blur_sigma_px = 0.0;
  // Sensor noise, 1 sigma in DN, iid per pixel and channel, added before quantisation; 0 = none.
  double noise_sigma_dn = 0.0;
  // 3-channel BGR (true) or single-channel grey (false).
  bool colour = true;
  // Tessellation of each square into n x n polygons when the camera has distortion (without
  // distortion squares map to exact quadrilaterals and 1 is used). 0 = automatic: enough that the
  // chord of a curved edge deviates from the arc by less than 1e-3 px.
  int subdivisions = 0;
};

// 8-bit image (CV_8UC3 BGR or CV_8UC1) of size camera.width_px x camera.height_px.
// `rng` is only drawn from when noise_sigma_dn > 0.
cv::Mat RenderBoardImage(const CameraIntrinsics& camera, const BoardSpec& board,
                         const Pose& cam_from_target, const ImageRenderOptions& options,
                         std::mt19937_64& rng);

// The two halves of RenderBoardImage, for Monte Carlo over the sensor noise of one view (render
// the view once, draw the noise per trial): RenderBoardImage(c, b, p, o, rng) is, bit for bit and
// with the same draws, QuantiseWithSensorNoise(RenderBoardRadiance(c, b, p, o), o.noise_sigma_dn, rng).
// The radiance is CV_64FC3 (colour) or CV_64FC1 in DN: coverage, lighting and blur, before the
// noise and the 8-bit rounding; options.noise_sigma_dn is not used by it.
cv::Mat RenderBoardRadiance(const CameraIntrinsics& camera, const BoardSpec& board,
                            const Pose& cam_from_target, const ImageRenderOptions& options);
// Adds iid Gaussian noise of noise_sigma_dn to every pixel and channel of a radiance image and
// rounds (saturating) to 8 bit. Throws std::runtime_error for another image type or a negative sigma.
cv::Mat QuantiseWithSensorNoise(const cv::Mat& radiance, double noise_sigma_dn, std::mt19937_64& rng);

// Any target (target_spec.h) by exact area coverage, with the same lighting, blur and noise steps:
// a chessboard is RenderBoardRadiance; circle grids, ChArUco boards and AprilTags are ink polygons
// (circles as regular polygons whose chords stay within 1e-3 px of the arc, with the circle's
// area; squares; the marker and tag code cells) on a paper rectangle margin_squares pitches wider
// than the pattern. Dark-on-light targets use dark_albedo for the ink and light_albedo for the
// paper; light-on-dark circle grids the other way round. RenderTargetImage is
// QuantiseWithSensorNoise(RenderTargetRadiance(...)), as for the chessboard.
cv::Mat RenderTargetRadiance(const CameraIntrinsics& camera, const TargetSpec& target, const Pose& cam_from_target,
                             const ImageRenderOptions& options);
cv::Mat RenderTargetImage(const CameraIntrinsics& camera, const TargetSpec& target, const Pose& cam_from_target,
                          const ImageRenderOptions& options, std::mt19937_64& rng);

struct DepthRenderOptions {
  // Metres per unit of the 16-bit image. RealSense D415/D435: 0.001; D405: 0.0001 (its default).
  double scale_m_per_unit = 0.001;
  // 1 sigma of the depth noise as a fraction of the range at 0.5 m, growing with the range squared:
  // sigma_z = noise_fraction_at_half_m * z * (z / 0.5 m). 0.005 (2.5 mm at 0.5 m) is the default
  // of the pose-level seed 000 simulation (Yang2025Options::depth_noise_fraction), so the image
  // and the pose-level simulations share one noise model.
  double noise_fraction_at_half_m = 0.005;
  // Correlation length of the noise field (Gaussian kernel sigma, px): stereo matching correlates
  // neighbouring pixels, so a window around a corner does not average the noise away. The field
  // is scaled so that each pixel's noise has exactly sigma_z. 0 = iid per pixel.
  double noise_correlation_px = 2.0;
  // Fraction of pixels with no measurement (value 0), iid: stereo dropouts.
  double hole_fraction = 0.01;
  // Ranges the sensor measures; outside them the value is 0. D405: from 7 cm.
  double min_range_m = 0.07;
  double max_range_m = 4.0;
  // Output of RenderDepthFrame / RenderDepthImage: 16-bit units of scale_m_per_unit (0 = no data,
  // RealSense-style PNG), or 32-bit float values in units of float_unit_m (NaN = no data, as
  // industrial 3D cameras export their TIFF depth maps). DepthToXyz turns the float map into an
  // organized XYZ cloud.
  enum class Format { kUint16, kFloat32 };
  Format format = Format::kUint16;
  double float_unit_m = 1.0;  // 1: metres, 0.001: millimetres
};

// Depth image (CV_16UC1, or CV_32FC1 for Format::kFloat32) aligned with the colour image of the
// same camera. Each call is one independent frame (fresh noise and holes).
cv::Mat RenderDepthImage(const CameraIntrinsics& camera, const Pose& cam_from_target,
                         const DepthRenderOptions& options, std::mt19937_64& rng);

// The two halves of RenderDepthImage, for many frames of one view: RenderDepthImage(c, p, o, rng)
// is, bit for bit and with the same draws, RenderDepthFrame(RenderTrueDepth(c, p), o, rng).
// RenderTrueDepth: the noise-free z (metres, CV_64FC1) of the plane through every pixel centre,
// 0 where the ray misses it. RenderDepthFrame: one frame of that view (noise, holes, range limits,
// 16-bit rounding or float values); throws std::runtime_error for an empty or non-CV_64FC1 input.
// The noise and hole draws do not depend on the format.
cv::Mat RenderTrueDepth(const CameraIntrinsics& camera, const Pose& cam_from_target);
cv::Mat RenderDepthFrame(const cv::Mat& true_depth_m, const DepthRenderOptions& options,
                         std::mt19937_64& rng);

// Organized XYZ cloud (CV_32FC3, the camera frame, same unit as the input) of a CV_32FC1 depth
// map of `camera`: X = x_n z, Y = y_n z, Z = z with (x_n, y_n) the undistorted normalised
// coordinates of the pixel centre; NaN where the map has no data (0 or NaN). The channels are Z,
// Y, X: the order cv::imread returns for a TIFF whose samples are X, Y, Z, and the order
// cv::imwrite writes as X, Y, Z (detection/depth.h). Throws std::runtime_error for another input
// type or a size that is not the camera's.
cv::Mat DepthToXyz(const CameraIntrinsics& camera, const cv::Mat& depth_float);

// True z (metres) of the board plane seen through the centre of pixel (u, v) (distorted pixel
// coordinates, undistorted exactly); 0 when the ray misses the plane in front of the camera.
double TrueDepthM(const CameraIntrinsics& camera, const Pose& cam_from_target, double u_px,
                  double v_px);

// 1 sigma of the depth noise at range z of DepthRenderOptions' model, metres.
double DepthSigmaM(const DepthRenderOptions& options, double z_m);

// Throws std::runtime_error naming the first invalid option.
void ValidateRenderOptions(const ImageRenderOptions& options);
void ValidateDepthOptions(const DepthRenderOptions& options);

}  // namespace handeye::sim
