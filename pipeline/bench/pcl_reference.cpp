// The one translation unit that instantiates PCL's people app (heavy templates).
#include "pipeline/bench/pcl_reference.hpp"

#include <pcl/console/print.h>
#include <pcl/people/ground_based_people_detection_app.h>

#include <fstream>

namespace pptrack {

struct PclReferenceDetector::Impl {
  ReferenceConfig config;
  pcl::people::PersonClassifier<pcl::RGB> classifier;
};

std::unique_ptr<PclReferenceDetector> PclReferenceDetector::Create(const ReferenceConfig& config,
                                                                   std::string* error) {
  auto d = std::unique_ptr<PclReferenceDetector>(new PclReferenceDetector);
  d->impl_ = std::make_unique<Impl>();
  d->impl_->config = config;
  if (!std::ifstream(config.svm_path) || !d->impl_->classifier.loadSVMFromFile(config.svm_path)) {
    *error = config.svm_path + ": PCL's PersonClassifier cannot load this SVM file";
    return nullptr;
  }
  return d;
}

PclReferenceDetector::~PclReferenceDetector() = default;

bool PclReferenceDetector::Detect(const Cloud::Ptr& cloud, const Eigen::Vector4f& ground,
                                  std::vector<ReferencePerson>* people) {
  const ReferenceConfig& c = impl_->config;
  pcl::people::GroundBasedPeopleDetectionApp<PointT> app;
  Eigen::Matrix3f K;
  K << c.intrinsics.fx, 0, c.intrinsics.cx, 0, c.intrinsics.fy, c.intrinsics.cy, 0, 0, 1;
  app.setVoxelSize(c.voxel_size_m);
  app.setIntrinsics(K);
  app.setClassifier(impl_->classifier);
  app.setFOV(c.min_depth_m, c.max_depth_m);
  app.setPersonClusterLimits(c.min_height_m, c.max_height_m, c.min_width_m, c.max_width_m);
  app.setMinimumDistanceBetweenHeads(c.heads_min_distance_m);
  Eigen::VectorXf g = ground;
  app.setGround(g);
  Cloud::Ptr input = cloud;
  app.setInputCloud(input);
  std::vector<pcl::people::PersonCluster<PointT>> clusters;
  if (!app.compute(clusters)) return false;
  people->clear();
  for (auto& cl : clusters) {
    people->push_back({cl.getTBottom(), cl.getTCenter(), cl.getHeight(), cl.getPersonConfidence()});
  }
  return true;
}

}  // namespace pptrack
