#pragma once
#include <memory>
#include <optional>
#include <string>

#include "pipeline/frame.hpp"
#include "pipeline/ground_truth.hpp"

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
    kGone,     ///< the source is gone (a device unplugged): *error says so; no frame will come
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
  /// @brief Frames a live source dropped because the pipeline was slower than the sensor (the
  /// newest frame wins); 0 for recordings read one by one.
  virtual std::size_t dropped() const { return 0; }
};

/// @brief `source` read on a thread of its own, so that a stream that stops delivering (a
/// sensor unplugged, a driver hung) is noticed: Next returns kStalled with *error "no frame from
/// NAME for S s" when `source` takes longer than `timeout_s`; the frame it was reading is then
/// the next one delivered, so nothing is lost. Calls are still one at a time and in order (a
/// closed-loop simulator sees its velocity commands exactly as without the wrapper).
/// `timeout_s` 0: no timeout. Either way a stop (StopRequested) ends a read that hangs: Next
/// then returns kEnd within 0.1 s.
std::unique_ptr<FrameSource> WithStallTimeout(std::unique_ptr<FrameSource> source,
                                              double timeout_s);

/// @brief `recording` played as a live sensor (`track --live`): a thread of its own reads it at
/// its recorded pace (stamps) and hands over frames through a newest-wins queue of one, so a
/// pipeline slower than the sensor gets the latest frame and the ones in between are dropped
/// (counted by dropped()), exactly as with a camera. Each frame's `received` is set when it is
/// read. Ground truth travels with its frame. A recording cannot be driven.
std::unique_ptr<FrameSource> AsLiveSensor(std::unique_ptr<FrameSource> recording);

}  // namespace pptrack
