#include "pipeline/source.hpp"

#include "pipeline/pcd_source.hpp"
#include "pipeline/simulator.hpp"

namespace pptrack {
namespace {

class PcdFrameSource final : public FrameSource {
 public:
  explicit PcdFrameSource(std::unique_ptr<PcdSource> pcd) : pcd_(std::move(pcd)) {}
  Status Next(Frame* frame, std::string* error) override {
    if (next_ >= pcd_->size()) return Status::kEnd;
    return pcd_->Read(next_++, frame, error) ? Status::kFrame : Status::kError;
  }
  std::optional<std::size_t> size() const override { return pcd_->size(); }
  std::string NextName() const override {
    return next_ < pcd_->size() ? pcd_->files()[next_] : std::string();
  }

 private:
  std::unique_ptr<PcdSource> pcd_;
  std::size_t next_ = 0;
};

class SimFrameSource final : public FrameSource {
 public:
  explicit SimFrameSource(std::unique_ptr<Simulator> sim) : sim_(std::move(sim)) {}
  Status Next(Frame* frame, std::string*) override {
    return sim_->Next(frame, &truth_) ? Status::kFrame : Status::kEnd;
  }
  const std::vector<GroundTruth>* truth() const override { return &truth_; }
  bool Drive(double v, double w) override {
    sim_->SetVelocity(v, w);
    return true;
  }
  std::optional<std::size_t> size() const override { return std::size_t(sim_->frames()); }
  std::string NextName() const override { return "sim:" + sim_->scenario().name; }

 private:
  std::unique_ptr<Simulator> sim_;
  std::vector<GroundTruth> truth_;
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
    return std::make_unique<SimFrameSource>(std::move(sim));
  }
  auto pcd = PcdSource::Open(spec, intrinsics, fps, error);
  if (!pcd) return nullptr;
  return std::make_unique<PcdFrameSource>(std::move(pcd));
}

}  // namespace pptrack
