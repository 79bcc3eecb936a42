#include "pipeline/sim/simulator.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <thread>

#include "pipeline/sim/real_people.hpp"
#include "pipeline/sim/sim_render.hpp"

namespace pptrack {

std::unique_ptr<Simulator> Simulator::Create(const std::string& scenario, const SimOptions& options,
                                             std::string* error) {
  auto sim = std::unique_ptr<Simulator>(new Simulator);
  if (options.people != 0 && scenario != "crowd" && scenario != "soak") {
    *error = "people=N is a parameter of the crowd and soak scenarios";
    return nullptr;
  }
  if (options.people < 0 || options.people > 40) {
    *error = "people must be 1..40, got " + std::to_string(options.people);
    return nullptr;
  }
  if (!MakeScenario(scenario, options.seed, &sim->scenario_, error,
                    options.people ? options.people : 6))
    return nullptr;
  if (options.width || options.height) {
    if (options.width < 16 || options.height < 16 || options.width > 4096 ||
        options.height > 4096) {
      *error = "size must be WxH with 16..4096 pixels each, got " + std::to_string(options.width) +
               "x" + std::to_string(options.height);
      return nullptr;
    }
    // The same camera (field of view) at another resolution.
    CameraIntrinsics& k = sim->scenario_.sensor.intrinsics;
    const float sx = float(options.width) / float(k.width),
                sy = float(options.height) / float(k.height);
    k.fx *= sx;
    k.fy *= sy;
    k.cx = (k.cx + 0.5f) * sx - 0.5f;
    k.cy = (k.cy + 0.5f) * sy - 0.5f;
    k.width = options.width;
    k.height = options.height;
  }
  if (options.frames < 0) {
    *error =
        "frames must be >= 0 (0 = the scenario's length), got " + std::to_string(options.frames);
    return nullptr;
  }
  sim->frames_ = options.frames > 0 ? options.frames : sim->scenario_.frames;
  if (!options.real_people.empty()) {
    if (!LoadRealPeople(options.real_people, &sim->models_, error)) return nullptr;
    for (std::size_t i = 0; i < sim->scenario_.people.size(); ++i) {
      ScriptedPerson& p = sim->scenario_.people[i];
      p.real_model = int(i % sim->models_.size());
      p.height_m = sim->models_[p.real_model]->height_m;
    }
  }
  return sim;
}

bool Simulator::Seek(int k) {
  if (closed_loop_ || k < 0 || k >= frames_) return false;
  next_ = k;
  return true;
}

void Simulator::SetVelocity(double v, double w) {
  if (!closed_loop_) {
    const Eigen::Matrix3f R = T_world_base_.linear();
    base_ = {T_world_base_.translation().x(), T_world_base_.translation().y(),
             std::atan2(R(1, 0), R(0, 0))};
    closed_loop_ = true;
  }
  v_ = v;
  w_ = w;
}

bool Simulator::Next(Frame* frame, std::vector<GroundTruth>* truth) {
  if (next_ >= frames_) return false;
  const int k = next_++;
  const double t = k / scenario_.fps;
  if (closed_loop_) {  // unicycle integration over one frame
    const double dt = 1.0 / scenario_.fps;
    base_.x() += float(v_ * std::cos(base_.z()) * dt);
    base_.y() += float(v_ * std::sin(base_.z()) * dt);
    base_.z() += float(w_ * dt);
    T_world_base_ = Eigen::Translation3f(base_.x(), base_.y(), 0) *
                    Eigen::AngleAxisf(base_.z(), Eigen::Vector3f::UnitZ());
  } else {
    const WalkState r = EvaluateTrack(scenario_.robot, t);
    T_world_base_ = Eigen::Translation3f(r.position.x(), r.position.y(), 0) *
                    Eigen::AngleAxisf(r.yaw, Eigen::Vector3f::UnitZ());
  }
  const Eigen::Isometry3f T_world_camera =
      CameraOnBase(T_world_base_, scenario_.camera_height_m, scenario_.camera_pitch_rad);
  SimWorld world = scenario_.WorldAt(t);
  for (std::size_t i = 0; i < world.people.size(); ++i) {
    const int m = scenario_.people[i].real_model;
    if (m >= 0) world.people[i].model = models_[m];
  }
  SimRender r = renderer_.Render(world, scenario_.sensor, T_world_camera,
                                 std::uint64_t(scenario_.seed) * 1000003u + std::uint64_t(k));

  frame->cloud = pcl::make_shared<Cloud>(std::move(r.cloud));
  frame->has_color = true;
  frame->intrinsics = scenario_.sensor.intrinsics;
  frame->image = ImageFromCloud(*frame->cloud, frame->intrinsics);
  frame->stamp_s = t;
  frame->T_world_camera = T_world_camera;
  frame->index = k;
  char name[64];
  std::snprintf(name, sizeof(name), "sim:%s#%d", scenario_.name.c_str(), k);
  frame->name = name;
  if (truth) {
    truth->clear();
    for (std::size_t i = 0; i < world.people.size(); ++i) {
      const PersonPixels& px = r.people[i];
      GroundTruth g;
      g.frame = k;
      g.t = t;
      g.id = world.people[i].id;
      g.position = world.people[i].position;
      g.height_m = world.people[i].height_m;
      g.visible_fraction = px.VisibleFraction();
      g.has_box = px.visible > 0;
      if (g.has_box) g.u = px.u0, g.v = px.v0, g.w = px.u1 - px.u0 + 1, g.h = px.v1 - px.v0 + 1;
      truth->push_back(g);
    }
  }
  return true;
}

bool ParseSimSpec(const std::string& spec, std::string* name, SimOptions* options,
                  std::string* error) {
  if (spec.rfind("sim:", 0) != 0) {
    *error = spec + ": not a sim:SCENARIO source";
    return false;
  }
  const std::string body = spec.substr(4);
  const auto q = body.find('?');
  *name = body.substr(0, q);
  if (q == std::string::npos) return true;
  std::stringstream params(body.substr(q + 1));
  for (std::string kv; std::getline(params, kv, '&');) {
    const auto eq = kv.find('=');
    const std::string key = kv.substr(0, eq),
                      value = eq == std::string::npos ? "" : kv.substr(eq + 1);
    try {
      std::size_t used = 0;
      if (key == "seed") {
        const long v = std::stol(value, &used);
        if (used != value.size() || v < 0 || v > 0xffffffffL) throw std::invalid_argument(value);
        options->seed = std::uint32_t(v);
      } else if (key == "frames") {
        options->frames = std::stoi(value, &used);
        if (used != value.size() || options->frames < 1) throw std::invalid_argument(value);
      } else if (key == "real") {
        options->real_people = value;
      } else if (key == "stall") {
        options->stall_at = std::stoi(value, &used);
        if (used != value.size() || options->stall_at < 0) throw std::invalid_argument(value);
      } else if (key == "people") {
        options->people = std::stoi(value, &used);
        if (used != value.size() || options->people < 1) throw std::invalid_argument(value);
      } else if (key == "size") {
        const auto x = value.find('x');
        if (x == std::string::npos) throw std::invalid_argument(value);
        std::size_t u1 = 0, u2 = 0;
        options->width = std::stoi(value.substr(0, x), &u1);
        options->height = std::stoi(value.substr(x + 1), &u2);
        if (u1 != x || u2 != value.size() - x - 1) throw std::invalid_argument(value);
        if (options->width < 16 || options->height < 16 || options->width > 4096 ||
            options->height > 4096) {
          *error = spec + ": size " + value + ": width and height must be 16 to 4096 pixels";
          return false;
        }
      } else {
        *error = spec + ": unknown parameter '" + key +
                 "' (valid: seed, frames, real, stall, people, size)";
        return false;
      }
    } catch (const std::exception&) {
      *error = spec + ": bad value '" + value + "' for " + key +
               " (seed: 0..4294967295, frames: >= 1, stall: >= 0, people: >= 1, size: WxH)";
      return false;
    }
  }
  return true;
}

SimulatorSource::SimulatorSource(std::unique_ptr<Simulator> sim, int stall_at)
    : sim_(std::move(sim)), stall_at_(stall_at) {}

FrameSource::Status SimulatorSource::Next(Frame* frame, std::string*) {
  if (next_++ == stall_at_) std::this_thread::sleep_for(std::chrono::seconds(60));
  return sim_->Next(frame, &truth_) ? Status::kFrame : Status::kEnd;
}

bool SimulatorSource::Drive(double v, double w) {
  sim_->SetVelocity(v, w);
  return true;
}

}  // namespace pptrack
