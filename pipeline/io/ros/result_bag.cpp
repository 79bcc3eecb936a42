#include "pipeline/io/ros/result_bag.hpp"

#include <rosbag/bag.h>

#include "pipeline/io/ros/result_messages.hpp"

namespace pptrack {
namespace {

class ResultBagSink final : public RunSink {
 public:
  ResultBagSink(std::string path, Navigator* navigator, std::string world_frame)
      : path_(std::move(path)), navigator_(navigator), world_frame_(std::move(world_frame)) {}
  ~ResultBagSink() override { Close(nullptr); }
  bool Open(std::string* error) {
    try {
      bag_.open(path_, rosbag::bagmode::Write);
      bag_.setCompression(rosbag::compression::LZ4);
    } catch (const std::exception& e) {
      *error = path_ + ": cannot write a bag there (" + e.what() + ")";
      return false;
    }
    open_ = true;
    return true;
  }
  bool Add(const RunFrame& frame, std::string* error) override {
    if (!open_) {
      *error = path_ + ": the bag is closed";
      return false;
    }
    const ResultMessages m = MakeResultMessages(frame, navigator_, world_frame_);
    const ros::Time t = m.people.header.stamp;
    const std::string ns = "/pptrack/";
    try {
      bag_.write(ns + ResultTopics::kPeople, t, m.people);
      bag_.write(ns + ResultTopics::kMarkers, t, m.markers);
      if (m.target) bag_.write(ns + ResultTopics::kTarget, t, *m.target);
      if (m.map) bag_.write(ns + ResultTopics::kMap, t, *m.map);
      if (m.cmd_vel) bag_.write(std::string("/") + ResultTopics::kCmdVel, t, *m.cmd_vel);
    } catch (const std::exception& e) {
      *error = path_ + ": " + e.what();
      return false;
    }
    return true;
  }
  bool Finish(const RunSummary&, std::string* error) override { return Close(error); }
  std::string Written() const override { return path_; }

 private:
  bool Close(std::string* error) {
    if (!open_) return true;
    open_ = false;
    try {
      bag_.close();
    } catch (const std::exception& e) {
      if (error) *error = path_ + ": " + e.what();
      return false;
    }
    return true;
  }

  std::string path_;
  Navigator* navigator_;
  std::string world_frame_;
  rosbag::Bag bag_;
  bool open_ = false;
};

}  // namespace

std::unique_ptr<RunSink> OpenResultBag(const std::string& path, Navigator* navigator,
                                       const std::string& world_frame, std::string* error) {
  auto sink = std::make_unique<ResultBagSink>(path, navigator, world_frame);
  if (!sink->Open(error)) return nullptr;
  return sink;
}

}  // namespace pptrack
