#pragma once
#include <memory>
#include <string>

#include "pipeline/source.hpp"

namespace pptrack {

/// @brief `openni2` (the first device) or `openni2:URI` (a device URI, one OpenNI2 lists or one
/// a driver of it opens on request, e.g. the virtual camera's `pptrack-sim://normal?seed=1`; or
/// an `.oni` recording): organized XYZRGBA clouds made as PCL's OpenNI2Grabber makes them, read
/// with OpenNI2's own API on the source's thread (not in the grabber's listeners). A device's
/// frames go through a newest-wins queue of one (dropped frames counted, with the frame indices
/// the device skipped), each frame's `received` the time it arrived, its index the device's
/// frame index counted from the first frame; an unplugged device ends the run (kGone). A
/// recording plays once, every frame, as fast as the pipeline takes them. The frame intrinsics
/// are the ones the points are made with (the device's field of view, not configured
/// ones). nullptr + *error "no OpenNI2 device found" when OpenNI2 lists none, or naming the URI
/// and the devices listed when it does not open.
std::unique_ptr<FrameSource> OpenOpenNI2(const std::string& spec, std::string* error);

}  // namespace pptrack
