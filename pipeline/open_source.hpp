#pragma once
/// @file One name for every kind of input: the frame source a spec names.
#include <memory>
#include <string>

#include "pipeline/source.hpp"

namespace pptrack {

/// @brief `sim:SCENARIO?seed=N&frames=M&real=PATH`, `openni2[:URI]`, `bag:FILE.bag[?topic=T]`
/// (a ROS 1 bag, when built with ROS: pipeline/io/ros/bag_source.hpp), a TUM RGB-D sequence (a
/// directory with rgb.txt and depth.txt), a PCD file, or a directory of PCD files. nullptr + *error
/// when the spec names nothing usable.
std::unique_ptr<FrameSource> OpenSource(const std::string& spec, const CameraIntrinsics& intrinsics,
                                        double fps, std::string* error);

}  // namespace pptrack
