#include "pipeline/open_source.hpp"

#include "pipeline/io/openni2_source.hpp"
#include "pipeline/io/pcd_source.hpp"
#include "pipeline/io/tum_source.hpp"
#include "pipeline/sim/simulator.hpp"
#if PPTRACK_HAVE_ROS
#include "pipeline/io/ros/bag_source.hpp"
#endif

namespace pptrack {
namespace {

/// Frames of a sequence read by index (PcdSource, TumSource: size, Read(i), Name(i)), in order.
template <typename Sequence>
class SequenceFrameSource final : public FrameSource {
 public:
  explicit SequenceFrameSource(std::unique_ptr<Sequence> seq) : seq_(std::move(seq)) {}
  Status Next(Frame* frame, std::string* error) override {
    if (next_ >= seq_->size()) return Status::kEnd;
    return seq_->Read(next_++, frame, error) ? Status::kFrame : Status::kError;
  }
  std::optional<std::size_t> size() const override { return seq_->size(); }
  std::string NextName() const override {
    return next_ < seq_->size() ? seq_->Name(next_) : std::string();
  }

 private:
  std::unique_ptr<Sequence> seq_;
  std::size_t next_ = 0;
};

}  // namespace

std::unique_ptr<FrameSource> OpenSource(const std::string& spec, const CameraIntrinsics& intrinsics,
                                        double fps, std::string* error) {
  if (spec.rfind("sim:", 0) == 0) {
    std::string name;
    SimOptions options;
    if (!ParseSimSpec(spec, &name, &options, error)) return nullptr;
    auto sim = Simulator::Create(name, options, error);
    if (!sim) {
      *error = spec + ": " + *error;
      return nullptr;
    }
    return std::make_unique<SimulatorSource>(std::move(sim), options.stall_at);
  }
  if (spec == "openni2" || spec.rfind("openni2:", 0) == 0) return OpenOpenNI2(spec, error);
  if (spec.rfind("bag:", 0) == 0) {
#if PPTRACK_HAVE_ROS
    return OpenBag(spec, intrinsics, error);
#else
    *error = spec +
             ": this pptrack was built without ROS (scripts/setup installs Debian's ROS "
             "packages; then rebuild)";
    return nullptr;
#endif
  }
  if (IsTumSequence(spec)) {
    auto tum = TumSource::Open(spec, intrinsics, error);
    if (!tum) return nullptr;
    return std::make_unique<SequenceFrameSource<TumSource>>(std::move(tum));
  }
  auto pcd = PcdSource::Open(spec, intrinsics, fps, error);
  if (!pcd) return nullptr;
  return std::make_unique<SequenceFrameSource<PcdSource>>(std::move(pcd));
}

}  // namespace pptrack
