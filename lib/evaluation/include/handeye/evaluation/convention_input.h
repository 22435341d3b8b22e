// The input of the convention check (convention_check.h) from a loaded dataset: the robot values
// as written, with the target pose of each sample from its pose_cPo file, target_poses: block or
// image (observations.h), or, for point datasets, rebuilt from the points themselves.
#pragma once

#include <string>

#include "handeye/evaluation/convention_check.h"
#include "handeye/evaluation/observations.h"
#include "handeye/io/dataset.h"

namespace handeye::evaluation {

// Every sample of `dataset` in order, with the target pose `target` found for it (none when it
// was dropped). Target poses from images have a known direction.
ConventionCheckInput CheckInputFromTargets(const io::Dataset& dataset, const Observations& target);

// Point datasets (fixed points, no target pose): the points of each sample are rigidly aligned
// (Kabsch, no scale) to those of a reference sample (the one with most points), which gives a
// cam_from_target whose target frame is the reference camera frame moved to the centroid of the
// reference points. A sample with fewer than
// 3 points in common with the reference, or collinear ones, has none; `why_not` says why when
// fewer than 3 samples have one.
ConventionCheckInput CheckInputFromPoints(const io::Dataset& dataset, const FixedPointObservations& points,
                                          std::string* why_not);

}  // namespace handeye::evaluation
