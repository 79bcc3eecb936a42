#pragma once
#include <memory>
#include <optional>
#include <string>

#include "pipeline/frame.hpp"
#include "pipeline/simulator.hpp"

namespace pptrack {

/// @brief A stream of frames: PCD files, a directory of them, a TUM RGB-D sequence, or the
/// simulator.
class FrameSource {
 public:
  enum class Status {
    kFrame,    ///< *frame holds the next frame
    kError,    ///< this frame cannot be used (*error says why); the source goes on
    kEnd,      ///< no more frames
    kStalled,  ///< no frame within the stall timeout (WithStallTimeout); a later call may get it
  };
  virtual ~FrameSource() = default;
  virtual Status Next(Frame* frame, std::string* error) = 0;
  /// @brief Number of frames, when known.
  virtual std::optional<std::size_t> size() const = 0;
  /// @brief Name of the frame that the next call to Next reads (for error records).
  virtual std::string NextName() const = 0;
  /// @brief Ground truth of the frame last read, when the source knows it (the simulator).
  virtual const std::vector<GroundTruth>* truth() const { return nullptr; }
  /// @brief Sends a velocity command to the robot that carries the sensor; false when the source
  /// cannot move (recordings). The simulator executes it from the next frame on (closed loop).
  virtual bool Drive(double /*v*/, double /*w*/) { return false; }
};

/// @brief `source` read on a thread of its own, so that a stream that stops delivering (a
/// sensor unplugged, a driver hung) is noticed: Next returns kStalled with *error "no frame from
/// NAME for S s" when `source` takes longer than `timeout_s`; the frame it was reading is then
/// the next one delivered, so nothing is lost. Calls are still one at a time and in order (a
/// closed-loop simulator sees its velocity commands exactly as without the wrapper).
std::unique_ptr<FrameSource> WithStallTimeout(std::unique_ptr<FrameSource> source,
                                              double timeout_s);

/// @brief `sim:SCENARIO?seed=N&frames=M&real=PATH`, a TUM RGB-D sequence (a directory with
/// rgb.txt and depth.txt), a PCD file, or a directory of PCD files.
/// nullptr + *error when the spec names nothing usable.
std::unique_ptr<FrameSource> OpenSource(const std::string& spec, const CameraIntrinsics& intrinsics,
                                        double fps, std::string* error);

}  // namespace pptrack
