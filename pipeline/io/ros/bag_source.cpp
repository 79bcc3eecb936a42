// `bag:FILE.bag`: ROS 1 bags through rosbag_storage (issue 20).
#include "pipeline/io/ros/bag_source.hpp"

#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/PointCloud2.h>
#include <tf2_msgs/TFMessage.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <limits>
#include <map>
#include <optional>

#include "pipeline/io/pcd_source.hpp"
#include "pipeline/io/ros/ros_convert.hpp"
#include "pipeline/io/ros/transform_tree.hpp"

namespace pptrack {
namespace {

constexpr const char* kCloudType = "sensor_msgs/PointCloud2";
constexpr const char* kImageType = "sensor_msgs/Image";
constexpr const char* kInfoType = "sensor_msgs/CameraInfo";
constexpr const char* kTfType = "tf2_msgs/TFMessage";
constexpr double kColourPairS = 0.02;  // as TUM's associate.py

// `bag:PATH?key=value&...` → PATH and the keys; false + *error for an unknown key.
bool ParseBagSpec(const std::string& spec, std::string* path,
                  std::map<std::string, std::string>* keys, std::string* error) {
  const std::string body = spec.substr(4);
  const auto q = body.find('?');
  *path = body.substr(0, q);
  if (q == std::string::npos) return true;
  std::string rest = body.substr(q + 1);
  while (!rest.empty()) {
    const auto amp = rest.find('&');
    const std::string kv = rest.substr(0, amp);
    rest = amp == std::string::npos ? "" : rest.substr(amp + 1);
    const auto eq = kv.find('=');
    const std::string key = kv.substr(0, eq);
    if (key != "topic" && key != "color" && key != "world") {
      *error = spec + ": unknown key '" + key + "' (bag: takes topic=, color= and world=)";
      return false;
    }
    if (eq == std::string::npos || eq + 1 == kv.size()) {
      *error = spec + ": '" + key + "' needs a value (" + key + "=/a/topic)";
      return false;
    }
    (*keys)[key] = kv.substr(eq + 1);
  }
  return true;
}

double Stamp(const ros::Time& header, const ros::Time& bag) {
  return header.isZero() ? bag.toSec() : header.toSec();
}

// The topic beside `topic` named `leaf` (/camera/depth/image_raw → /camera/depth/camera_info).
std::string Sibling(const std::string& topic, const std::string& leaf) {
  const auto slash = topic.rfind('/');
  return (slash == std::string::npos ? std::string() : topic.substr(0, slash)) + "/" + leaf;
}

std::string Size(int w, int h) { return std::to_string(w) + "x" + std::to_string(h); }

// The open bag: rosbag::Bag throws rosbag::BagException (and its chunk readers others) on a file
// that is no bag, is cut short or corrupt.
struct OpenedBag {
  rosbag::Bag bag;
  std::map<std::string, BagTopic> topics;
  double start_s = 0, end_s = 0;
  std::size_t messages = 0;
};

bool OpenBagFile(const std::string& path, OpenedBag* b, std::string* error) {
  if (!std::filesystem::is_regular_file(path)) {
    *error = path + ": no such bag file";
    return false;
  }
  try {
    b->bag.open(path, rosbag::bagmode::Read);
    rosbag::View all(b->bag);
    for (const rosbag::ConnectionInfo* c : all.getConnections()) {
      BagTopic& t = b->topics[c->topic];
      t.topic = c->topic;
      t.type = c->datatype;
    }
    b->messages = all.size();
    if (b->messages > 0) {
      b->start_s = all.getBeginTime().toSec();
      b->end_s = all.getEndTime().toSec();
    }
    for (auto& [name, t] : b->topics) {
      rosbag::View view(b->bag, rosbag::TopicQuery(name));
      t.messages = view.size();
      if (view.size() == 0) continue;
      const rosbag::View::iterator it = view.begin();  // *it lives in the iterator
      const rosbag::MessageInstance& first = *it;
      if (t.type == kImageType) {
        if (auto m = first.instantiate<sensor_msgs::Image>()) {
          t.encoding = m->encoding;
          t.width = int(m->width);
          t.height = int(m->height);
        }
      } else if (t.type == kCloudType) {
        if (auto m = first.instantiate<sensor_msgs::PointCloud2>()) {
          t.width = int(m->width);
          t.height = int(m->height);
        }
      } else if (t.type == kInfoType) {
        if (auto m = first.instantiate<sensor_msgs::CameraInfo>()) {
          t.width = int(m->width);
          t.height = int(m->height);
        }
      }
    }
  } catch (const std::exception& e) {
    *error = path + ": not a readable ROS bag (" + e.what() + ")";
    return false;
  }
  return true;
}

// The frames topic of a bag without topic=: the only PointCloud2 topic, else the only depth
// image topic. "" + *why otherwise.
std::string PickFramesTopic(const std::map<std::string, BagTopic>& topics, std::string* why) {
  std::vector<std::string> clouds, depths;
  for (const auto& [name, t] : topics) {
    if (t.type == kCloudType) clouds.push_back(name);
    if (t.type == kImageType && IsDepthEncoding(t.encoding)) depths.push_back(name);
  }
  auto list = [](const std::vector<std::string>& v) {
    std::string s;
    for (const auto& n : v) s += (s.empty() ? "" : ", ") + n;
    return s;
  };
  if (clouds.size() == 1) return clouds[0];
  if (clouds.size() > 1) {
    *why = "several PointCloud2 topics (" + list(clouds) + "): pick one with ?topic=";
    return "";
  }
  if (depths.size() == 1) return depths[0];
  if (depths.size() > 1) {
    *why = "several depth image topics (" + list(depths) + "): pick one with ?topic=";
    return "";
  }
  *why =
      "no sensor_msgs/PointCloud2 topic and no depth sensor_msgs/Image (16UC1, mono16, "
      "32FC1) topic";
  return "";
}

class BagSource final : public FrameSource {
 public:
  static std::unique_ptr<FrameSource> Open(const std::string& spec,
                                           const CameraIntrinsics& intrinsics, std::string* error) {
    auto s = std::unique_ptr<BagSource>(new BagSource(spec, intrinsics));
    if (!s->Init(error)) return nullptr;
    return s;
  }

  Status Next(Frame* frame, std::string* error) override {
    if (next_ >= frames_.size()) return Status::kEnd;
    const std::size_t i = next_++;
    try {
      const bool ok = cloud_ ? ReadCloud(i, frame, error) : ReadDepth(i, frame, error);
      if (!ok) return Status::kError;
    } catch (const std::exception& e) {  // a chunk cut short or corrupt
      *error = Name(i) + ": cannot be read (" + e.what() + ")";
      return Status::kError;
    }
    frame->index = int(i);
    frame->name = Name(i);
    if (!world_.empty()) {  // the camera's pose from /tf at the frame's stamp
      Eigen::Isometry3d T;
      std::string why;
      if (!tf_.Lookup(world_, frame_id_, frame->stamp_s, &T, &why)) {
        *error = Name(i) + ": no camera pose in " + world_ + " (/tf: " + why + ")";
        return Status::kError;
      }
      frame->T_world_camera = T.cast<float>();
    }
    return Status::kFrame;
  }
  std::optional<std::size_t> size() const override { return frames_.size(); }
  std::string NextName() const override { return next_ < frames_.size() ? Name(next_) : ""; }

 private:
  BagSource(std::string spec, const CameraIntrinsics& k) : spec_(std::move(spec)), k_(k) {}

  std::string Name(std::size_t i) const { return path_ + ":" + topic_ + "#" + std::to_string(i); }

  bool Init(std::string* error) {
    std::map<std::string, std::string> keys;
    if (!ParseBagSpec(spec_, &path_, &keys, error)) return false;
    if (!OpenBagFile(path_, &bag_, error)) return false;
    auto fail = [&](const std::string& why) {
      *error = spec_ + ": " + why;
      return false;
    };
    std::string why;
    topic_ = keys.count("topic") ? keys["topic"] : PickFramesTopic(bag_.topics, &why);
    if (topic_.empty()) return fail(why);
    const auto t = bag_.topics.find(topic_);
    if (t == bag_.topics.end()) return fail("no topic " + topic_ + " in the bag (" + List() + ")");
    if (t->second.type == kCloudType) {
      cloud_ = true;
    } else if (t->second.type == kImageType) {
      if (!IsDepthEncoding(t->second.encoding))
        return fail(topic_ + " is a '" + t->second.encoding +
                    "' image; a depth image is 16UC1 or mono16 (mm) or 32FC1 (m)");
      if (!InitDepth(keys, error)) return false;
    } else {
      return fail(topic_ + " is a " + t->second.type +
                  "; frames come from sensor_msgs/PointCloud2 or a depth sensor_msgs/Image");
    }
    try {
      rosbag::View view(bag_.bag, rosbag::TopicQuery(topic_));
      for (const rosbag::MessageInstance& m : view) frames_.push_back(m);
    } catch (const std::exception& e) {
      return fail(std::string("its index cannot be read (") + e.what() + ")");
    }
    if (frames_.empty()) return fail(topic_ + " holds no message");
    return InitTransforms(keys, error);
  }

  // /tf and /tf_static, when the bag has them: the camera's pose in `world=` (default odom, when
  // /tf leads from the camera's frame up to it).
  bool InitTransforms(std::map<std::string, std::string>& keys, std::string* error) {
    auto fail = [&](const std::string& why) {
      *error = spec_ + ": " + why;
      return false;
    };
    for (const std::string topic : {"/tf", "/tf_static"}) {
      const auto t = bag_.topics.find(topic);
      if (t == bag_.topics.end() || t->second.type != kTfType) continue;
      try {
        rosbag::View view(bag_.bag, rosbag::TopicQuery(topic));
        for (const rosbag::MessageInstance& m : view) {
          auto msg = m.instantiate<tf2_msgs::TFMessage>();
          if (!msg) continue;
          for (const auto& tr : msg->transforms)
            tf_.Add(FrameId(tr.header.frame_id), FrameId(tr.child_frame_id),
                    Stamp(tr.header.stamp, m.getTime()), FromRos(tr.transform),
                    topic == "/tf_static");
        }
      } catch (const std::exception& e) {
        return fail(topic + " cannot be read (" + e.what() + ")");
      }
    }
    const std::string frame = FirstFrameId();
    if (keys.count("world")) {
      world_ = FrameId(keys["world"]);
      if (tf_.empty()) return fail("world=" + world_ + " but the bag has no /tf");
      if (!tf_.Connects(world_, frame))
        return fail("world=" + world_ + ": /tf does not lead from the camera's frame '" + frame +
                    "' up to " + world_);
    } else if (!tf_.empty() && tf_.Connects("odom", frame)) {
      world_ = "odom";
    }
    return true;
  }

  std::string FirstFrameId() {
    if (cloud_) {
      auto m = frames_[0].instantiate<sensor_msgs::PointCloud2>();
      return m ? FrameId(m->header.frame_id) : "";
    }
    auto m = frames_[0].instantiate<sensor_msgs::Image>();
    return m ? FrameId(m->header.frame_id) : "";
  }

  bool InitDepth(std::map<std::string, std::string>& keys, std::string* error) {
    const BagTopic& depth = bag_.topics[topic_];
    auto fail = [&](const std::string& why) {
      *error = spec_ + ": " + why;
      return false;
    };
    // The camera's intrinsics: its camera_info beside the image, else the only one in the bag.
    std::string info = Sibling(topic_, "camera_info");
    if (!bag_.topics.count(info) || bag_.topics[info].type != kInfoType) {
      info.clear();
      int n = 0;
      for (const auto& [name, t] : bag_.topics)
        if (t.type == kInfoType && t.width == depth.width && t.height == depth.height) {
          info = name;
          ++n;
        }
      if (n > 1) info.clear();
    }
    if (!info.empty()) {
      rosbag::View view(bag_.bag, rosbag::TopicQuery(info));
      auto m = view.size() ? view.begin()->instantiate<sensor_msgs::CameraInfo>() : nullptr;
      std::string why;
      CameraIntrinsics k;
      if (!m || !IntrinsicsFromCameraInfo(*m, &k, &why))
        return fail(info + ": no usable camera matrix K in its first message");
      if (k.width != depth.width || k.height != depth.height)
        return fail(info + " is for " + Size(k.width, k.height) + ", " + topic_ + " is " +
                    Size(depth.width, depth.height));
      k_ = k;
    } else if (k_.width != depth.width || k_.height != depth.height) {
      return fail("no camera_info for " + topic_ + " (" + Size(depth.width, depth.height) +
                  ") and the intrinsics are for " + Size(k_.width, k_.height) +
                  " (give --intrinsics fx,fy,cx,cy,width,height of this camera)");
    }
    // The registered colour image.
    std::string colour;
    if (keys.count("color")) {
      colour = keys["color"];
      const auto c = bag_.topics.find(colour);
      if (c == bag_.topics.end())
        return fail("no topic " + colour + " in the bag (" + List() + ")");
      if (c->second.type != kImageType || !IsColourEncoding(c->second.encoding))
        return fail(colour + " is no rgb8 or bgr8 sensor_msgs/Image");
      if (c->second.width != depth.width || c->second.height != depth.height)
        return fail(colour + " is " + Size(c->second.width, c->second.height) + ", " + topic_ +
                    " " + Size(depth.width, depth.height) +
                    ": the colour image must be registered to the depth image");
    } else {
      int n = 0;
      for (const auto& [name, t] : bag_.topics)
        if (t.type == kImageType && IsColourEncoding(t.encoding) && t.width == depth.width &&
            t.height == depth.height) {
          colour = name;
          ++n;
        }
      if (n != 1) colour.clear();
    }
    if (!colour.empty()) {
      rosbag::View view(bag_.bag, rosbag::TopicQuery(colour));
      for (const rosbag::MessageInstance& m : view) colours_.push_back(m);
    }
    return true;
  }

  bool ReadCloud(std::size_t i, Frame* frame, std::string* error) {
    auto m = frames_[i].instantiate<sensor_msgs::PointCloud2>();
    if (!m) {
      *error = Name(i) + ": not a sensor_msgs/PointCloud2";
      return false;
    }
    Frame f;
    if (!FrameFromPointCloud2(*m, Name(i), k_, &f, error)) return false;
    f.stamp_s = Stamp(m->header.stamp, frames_[i].getTime());
    frame_id_ = FrameId(m->header.frame_id);
    *frame = std::move(f);
    return true;
  }

  bool ReadDepth(std::size_t i, Frame* frame, std::string* error) {
    auto d = frames_[i].instantiate<sensor_msgs::Image>();
    if (!d) {
      *error = Name(i) + ": not a sensor_msgs/Image";
      return false;
    }
    const double stamp = Stamp(d->header.stamp, frames_[i].getTime());
    sensor_msgs::Image::ConstPtr colour;
    if (IsDepthEncoding(d->encoding)) colour = NearestColour(stamp, frames_[i].getTime(), *d);
    Frame f;
    if (!FrameFromDepthImage(*d, colour.get(), k_, Name(i), &f, error)) return false;
    f.stamp_s = stamp;
    frame_id_ = FrameId(d->header.frame_id);
    *frame = std::move(f);
    return true;
  }

  // The colour image of the depth image at `stamp`: of the colour messages nearest in bag time
  // (the messages are in bag-time order), the first whose header stamp is within kColourPairS,
  // so that one image is decoded per frame when the driver stamps both alike.
  sensor_msgs::Image::ConstPtr NearestColour(double stamp, const ros::Time& bag_time,
                                             const sensor_msgs::Image& depth) {
    if (colours_.empty()) return nullptr;
    const auto at = std::lower_bound(
        colours_.begin(), colours_.end(), bag_time,
        [](const rosbag::MessageInstance& m, const ros::Time& t) { return m.getTime() < t; });
    const std::ptrdiff_t mid = at - colours_.begin();
    std::vector<std::size_t> near;
    for (std::ptrdiff_t j = std::max<std::ptrdiff_t>(0, mid - 3);
         j < std::min<std::ptrdiff_t>(std::ptrdiff_t(colours_.size()), mid + 3); ++j)
      near.push_back(std::size_t(j));
    std::sort(near.begin(), near.end(), [&](std::size_t a, std::size_t b) {
      return std::abs((colours_[a].getTime() - bag_time).toSec()) <
             std::abs((colours_[b].getTime() - bag_time).toSec());
    });
    for (const std::size_t j : near) {
      auto c = colours_[j].instantiate<sensor_msgs::Image>();
      if (!c || !IsColourEncoding(c->encoding) || c->width != depth.width ||
          c->height != depth.height || !ImageProblem(*c, 3).empty())
        continue;
      if (std::abs(Stamp(c->header.stamp, colours_[j].getTime()) - stamp) <= kColourPairS) return c;
    }
    return nullptr;
  }

  std::string List() const {
    std::string s;
    for (const auto& [name, t] : bag_.topics) s += (s.empty() ? "" : ", ") + name + " " + t.type;
    return s.empty() ? "it has none" : s;
  }

  std::string spec_, path_, topic_;
  TransformTree tf_;
  std::string world_;     // the frame poses are in ("": no poses)
  std::string frame_id_;  // of the message last read
  CameraIntrinsics k_;
  OpenedBag bag_;
  bool cloud_ = false;
  std::vector<rosbag::MessageInstance> frames_, colours_;
  std::size_t next_ = 0;
};

}  // namespace

bool IsBagSpec(const std::string& spec) { return spec.rfind("bag:", 0) == 0; }

bool ReadBagInfo(const std::string& path, BagInfo* info, std::string* error) {
  OpenedBag b;
  if (!OpenBagFile(path, &b, error)) return false;
  info->path = path;
  info->start_s = b.start_s;
  info->end_s = b.end_s;
  info->messages = b.messages;
  info->topics.clear();
  for (const auto& [name, t] : b.topics) info->topics.push_back(t);
  info->frames_topic = PickFramesTopic(b.topics, &info->why);
  info->poses = BagInfo::Poses::kUnknown;
  if (info->frames_topic.empty()) return true;
  auto source = BagSource::Open("bag:" + path, CameraIntrinsics{}, &info->poses_why);
  Frame first;
  if (source && source->Next(&first, &info->poses_why) == FrameSource::Status::kFrame) {
    info->poses = first.T_world_camera ? BagInfo::Poses::kFromTf : BagInfo::Poses::kNone;
    if (first.T_world_camera) info->first_camera = first.T_world_camera->translation();
  }
  return true;
}

std::unique_ptr<FrameSource> OpenBag(const std::string& spec, const CameraIntrinsics& intrinsics,
                                     std::string* error) {
  return BagSource::Open(spec, intrinsics, error);
}

}  // namespace pptrack

namespace pptrack {

namespace {

// The camera's pose as a robot publishes it: /tf_static base_link → the optical frame (1 m up,
// looking along base_link's x), /tf odom → base_link such that their product is the frame's
// T_world_camera.
void WriteTransforms(rosbag::Bag& bag, bool* wrote_static, const Eigen::Isometry3f& T_world_camera,
                     const std_msgs::Header& header) {
  Eigen::Isometry3d T_base_optical = Eigen::Isometry3d::Identity();
  T_base_optical.linear() << 0, 0, 1, -1, 0, 0, 0, -1, 0;  // optical z → x, x → −y, y → −z
  T_base_optical.translation() = Eigen::Vector3d(0, 0, 1.0);
  geometry_msgs::TransformStamped t;
  t.header = header;
  if (!*wrote_static) {
    tf2_msgs::TFMessage m;
    t.header.frame_id = "base_link";
    t.child_frame_id = header.frame_id;
    t.transform = ToRos(T_base_optical);
    m.transforms.push_back(t);
    bag.write("/tf_static", header.stamp, m);
    *wrote_static = true;
  }
  tf2_msgs::TFMessage m;
  t.header.frame_id = "odom";
  t.child_frame_id = "base_link";
  t.transform = ToRos(T_world_camera.cast<double>() * T_base_optical.inverse());
  m.transforms.push_back(t);
  bag.write("/tf", header.stamp, m);
}

}  // namespace

struct FrameBagWriter::State {
  rosbag::Bag bag;
  BagFrameFormat format;
  std::string path;
  std::uint32_t seq = 0;
  bool open = false;
  bool wrote_static = false;
};

FrameBagWriter::FrameBagWriter() : state_(std::make_unique<State>()) {}

FrameBagWriter::~FrameBagWriter() {
  std::string ignored;
  Close(&ignored);
}

bool ParseBagFrameFormat(const std::string& text, BagFrameFormat* format, std::string* error) {
  BagFrameFormat f;
  std::size_t at = 0;
  bool first = true;
  while (at <= text.size()) {
    const auto comma = text.find(',', at);
    const std::string word =
        text.substr(at, comma == std::string::npos ? std::string::npos : comma - at);
    at = comma == std::string::npos ? text.size() + 1 : comma + 1;
    if (first && word == "cloud")
      f.content = BagFrameFormat::Content::kCloud;
    else if (first && word == "depth")
      f.content = BagFrameFormat::Content::kDepthMm;
    else if (first && word == "depth32")
      f.content = BagFrameFormat::Content::kDepthM;
    else if (!first && (word == "lz4" || word == "bz2" || word == "none"))
      f.compression = word;
    else if (!first && word == "bgr")
      f.bgr = true;
    else if (!first && word == "notf")
      f.tf = false;
    else {
      *error = "'" + text + "': " +
               (first ? "begins with cloud, depth or depth32"
                      : "'" + word + "' is none of lz4, bz2, none, bgr, notf");
      return false;
    }
    first = false;
  }
  *format = f;
  return true;
}

std::unique_ptr<FrameBagWriter> FrameBagWriter::Open(const std::string& path,
                                                     const BagFrameFormat& format,
                                                     std::string* error) {
  std::unique_ptr<FrameBagWriter> w(new FrameBagWriter());
  try {
    w->state_->bag.open(path, rosbag::bagmode::Write);
    w->state_->bag.setCompression(format.compression == "lz4" ? rosbag::compression::LZ4
                                  : format.compression == "bz2"
                                      ? rosbag::compression::BZ2
                                      : rosbag::compression::Uncompressed);
  } catch (const std::exception& e) {
    *error = path + ": cannot write a bag there (" + e.what() + ")";
    return nullptr;
  }
  w->state_->format = format;
  w->state_->path = path;
  w->state_->open = true;
  return w;
}

bool FrameBagWriter::Write(const Frame& frame, std::string* error) {
  State& s = *state_;
  if (!s.open) {
    *error = s.path + ": the bag is closed";
    return false;
  }
  const Cloud& cloud = *frame.cloud;
  const ros::Time t = ros::Time(std::max(frame.stamp_s, 1e-9));  // 0 is "no stamp" in ROS
  std_msgs::Header header;
  header.seq = s.seq++;
  header.stamp = t;
  header.frame_id = "camera_rgb_optical_frame";
  const std::string& ns = s.format.ns;
  try {
    if (s.format.tf && frame.T_world_camera)
      WriteTransforms(s.bag, &s.wrote_static, *frame.T_world_camera, header);
    if (s.format.content == BagFrameFormat::Content::kCloud) {
      // PCL's PointXYZRGB as pcl_conversions serialises it: x y z at 0, 4, 8, rgb at 16, 32 bytes.
      sensor_msgs::PointCloud2 m;
      m.header = header;
      m.height = cloud.height;
      m.width = cloud.width;
      const char* names[] = {"x", "y", "z", "rgb"};
      const std::uint32_t offsets[] = {0, 4, 8, 16};
      for (int i = 0; i < 4; ++i) {
        sensor_msgs::PointField f;
        f.name = names[i];
        f.offset = offsets[i];
        f.datatype = sensor_msgs::PointField::FLOAT32;
        f.count = 1;
        m.fields.push_back(f);
      }
      m.is_bigendian = false;
      m.point_step = 32;
      m.row_step = m.point_step * m.width;
      m.is_dense = cloud.is_dense;
      m.data.assign(std::size_t(m.row_step) * m.height, 0);
      for (std::size_t i = 0; i < cloud.size(); ++i) {
        const PointT& p = cloud[i];
        std::uint8_t* out = m.data.data() + i * 32;
        std::memcpy(out, &p.x, 4);
        std::memcpy(out + 4, &p.y, 4);
        std::memcpy(out + 8, &p.z, 4);
        const std::uint32_t rgb =
            0xff000000u | (std::uint32_t(p.r) << 16) | (std::uint32_t(p.g) << 8) | p.b;
        std::memcpy(out + 16, &rgb, 4);
      }
      s.bag.write(ns + "/depth_registered/points", t, m);
      return true;
    }
    if (!cloud.isOrganized() || int(cloud.width) != frame.intrinsics.width ||
        int(cloud.height) != frame.intrinsics.height) {
      *error = frame.name + ": a depth image needs an organized cloud of the camera's size";
      return false;
    }
    const bool mm = s.format.content == BagFrameFormat::Content::kDepthMm;
    const CameraIntrinsics& k = frame.intrinsics;
    sensor_msgs::Image depth;
    depth.header = header;
    depth.width = cloud.width;
    depth.height = cloud.height;
    depth.encoding = mm ? "16UC1" : "32FC1";
    depth.is_bigendian = false;
    depth.step = depth.width * (mm ? 2 : 4);
    depth.data.assign(std::size_t(depth.step) * depth.height, 0);
    sensor_msgs::Image colour;
    colour.header = header;
    colour.width = cloud.width;
    colour.height = cloud.height;
    colour.encoding = s.format.bgr ? "bgr8" : "rgb8";
    colour.is_bigendian = false;
    colour.step = colour.width * 3;
    colour.data.assign(std::size_t(colour.step) * colour.height, 0);
    for (std::size_t i = 0; i < cloud.size(); ++i) {
      const PointT& p = cloud[i];
      const bool sample = std::isfinite(p.z) && p.z > 0;
      if (mm) {
        const double d = sample ? std::round(double(p.z) * 1000.0) : 0.0;
        const std::uint16_t v = std::uint16_t(std::clamp(d, 0.0, 65535.0));
        std::memcpy(depth.data.data() + 2 * i, &v, 2);
      } else {
        const float v = sample ? p.z : std::numeric_limits<float>::quiet_NaN();
        std::memcpy(depth.data.data() + 4 * i, &v, 4);
      }
      std::uint8_t* c = colour.data.data() + 3 * i;
      c[0] = s.format.bgr ? p.b : p.r;
      c[1] = p.g;
      c[2] = s.format.bgr ? p.r : p.b;
    }
    sensor_msgs::CameraInfo info;
    info.header = header;
    info.width = depth.width;
    info.height = depth.height;
    info.distortion_model = "plumb_bob";
    info.D = {0, 0, 0, 0, 0};
    info.K = {k.fx, 0, k.cx, 0, k.fy, k.cy, 0, 0, 1};
    info.R = {1, 0, 0, 0, 1, 0, 0, 0, 1};
    info.P = {k.fx, 0, k.cx, 0, 0, k.fy, k.cy, 0, 0, 0, 1, 0};
    s.bag.write(ns + "/depth_registered/image_raw", t, depth);
    s.bag.write(ns + "/depth_registered/camera_info", t, info);
    if (frame.has_color) s.bag.write(ns + "/rgb/image_raw", t, colour);
    return true;
  } catch (const std::exception& e) {
    *error = s.path + ": cannot write frame " + std::to_string(frame.index) + " (" + e.what() + ")";
    return false;
  }
}

bool FrameBagWriter::Close(std::string* error) {
  State& s = *state_;
  if (!s.open) return true;
  s.open = false;
  try {
    s.bag.close();
  } catch (const std::exception& e) {
    *error = s.path + ": the bag's index cannot be written (" + e.what() + ")";
    return false;
  }
  return true;
}

}  // namespace pptrack
