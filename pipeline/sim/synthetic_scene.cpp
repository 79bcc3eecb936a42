#include "pipeline/sim/synthetic_scene.hpp"

#include <cmath>

#include "pipeline/sim/sim_render.hpp"

namespace pptrack {

SyntheticSceneConfig DefaultSyntheticScene() {
  SyntheticSceneConfig s;
  s.people = {
      {-1.0f, 3.0f, 1.78f, {180, 30, 30}, {30, 30, 90}, {225, 185, 150}},
      {0.25f, 3.6f, 1.68f, {30, 120, 40}, {60, 50, 40}, {200, 160, 130}},
      {1.15f, 2.8f, 1.84f, {230, 200, 40}, {20, 20, 20}, {170, 120, 90}},
      {-0.45f, 4.6f, 1.72f, {40, 60, 200}, {90, 90, 90}, {230, 190, 160}},  // shoulder to shoulder
      {0.05f, 4.6f, 1.80f, {240, 240, 240}, {50, 40, 90}, {160, 110, 80}},
  };
  s.boxes = {{2.0f, 4.2f, 0.9f, 0.6f, 0.75f, {130, 95, 60}}};
  return s;
}

Cloud RenderSyntheticScene(const SyntheticSceneConfig& s) {
  // The camera stands at the world origin looking along +x; the scene's "right" is world −y and
  // its "forward" world +x.
  SimWorld world;
  if (s.wall_distance_m > 0) {
    world.boxes.push_back({{s.wall_distance_m, -30.0f, 0.0f},
                           {s.wall_distance_m + 0.2f, 30.0f, 5.0f},
                           {210, 200, 180}});
  }
  for (const auto& b : s.boxes) {
    world.boxes.push_back({{b.z_m - b.depth_m / 2, -b.x_m - b.width_m / 2, 0.0f},
                           {b.z_m + b.depth_m / 2, -b.x_m + b.width_m / 2, b.height_m},
                           b.color});
  }
  int id = 0;
  for (const auto& p : s.people) {
    SimPerson sp;
    sp.id = id++;
    sp.position = {p.z_m, -p.x_m};
    sp.yaw = 0.0f;  // walking away from the camera, as the people of PCL's five_people.pcd
    sp.height_m = p.height_m;
    sp.look.shirt = p.shirt;
    sp.look.trousers = p.trousers;
    sp.look.skin = p.skin;
    world.people.push_back(sp);
  }
  SensorModel sensor;
  sensor.intrinsics = s.intrinsics;
  sensor.max_range_m = s.max_range_m;
  sensor.noise_coeff = s.noise_coeff;
  const float deg = float(M_PI) / 180.0f;
  const Eigen::Isometry3f T_world_camera =
      CameraOnBase(Eigen::Isometry3f::Identity(), s.camera_height_m, s.camera_pitch_deg * deg,
                   s.camera_roll_deg * deg);
  return RenderWorld(world, sensor, T_world_camera, s.seed).cloud;
}

Frame SyntheticSceneFrame(const CameraIntrinsics& intrinsics) {
  SyntheticSceneConfig scene = DefaultSyntheticScene();
  scene.intrinsics = intrinsics;
  Frame f;
  f.cloud = pcl::make_shared<Cloud>(RenderSyntheticScene(scene));
  f.has_color = true;
  f.intrinsics = intrinsics;
  f.image = ImageFromCloud(*f.cloud, intrinsics);
  f.name = "<built-in synthetic scene>";
  return f;
}

}  // namespace pptrack
