#pragma once
#include <memory>
#include <string>

#include "pipeline/source.hpp"

namespace pptrack {

/// @brief `openni2` (the first device) or `openni2:URI` (a device URI as OpenNI2 lists it, or an
/// `.oni` recording): PCL's OpenNI2Grabber delivering organized XYZRGBA clouds into a
/// newest-wins queue of one (dropped frames counted), each frame's stamp the grabber's and its
/// `received` the time it arrived. nullptr + *error "no OpenNI2 device found" (with the devices
/// OpenNI2 does list) when there is none or the URI is not among them.
std::unique_ptr<FrameSource> OpenOpenNI2(const std::string& spec,
                                         const CameraIntrinsics& intrinsics, std::string* error);

}  // namespace pptrack
