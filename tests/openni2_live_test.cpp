// The live OpenNI2 path end to end (issue 25): the virtual camera (pipeline/io/openni2_sim), a
// driver loaded by the real libOpenNI2, read through pptrack's source (and PCL's OpenNI2Grabber,
// whose clouds pptrack's must equal);
// .oni record and playback through OpenNI2's Recorder and OniFile driver; faults at the device.
// CTest runs this under scripts/openni2-sim (a private mount namespace where OpenNI2 reads the
// build's OpenNI.ini); run alone, it skips.
#include <gtest/gtest.h>
#include <pcl/io/openni2_grabber.h>
#include <pthread.h>
#include <signal.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <sstream>
#include <thread>

#include "pipeline/io/openni2_record.hpp"
#include "pipeline/io/openni2_threads.hpp"
#include "pipeline/io/tum_source.hpp"
#include "pipeline/open_source.hpp"
#include "pipeline/people_tracking.hpp"
#include "pipeline/report/mot_io.hpp"
#include "pipeline/sim/simulator.hpp"
#include "pipeline/source.hpp"
#include "tests/run_pptrack.hpp"
#include "tests/scratch_dir.hpp"

namespace pptrack {
namespace {

namespace fs = std::filesystem;

bool VirtualCameraInstalled() {
  std::ifstream ini("/etc/openni2/OpenNI.ini");
  std::stringstream s;
  s << ini.rdbuf();
  return s.str().find("scripts/openni2-sim") != std::string::npos;
}

#define REQUIRE_VIRTUAL_CAMERA()                                             \
  if (!VirtualCameraInstalled())                                             \
  GTEST_SKIP() << "OpenNI2 does not see the virtual camera: run this under " \
                  "scripts/openni2-sim (CTest does)"

std::string TempDir(const std::string& name) { return test::ScratchDir("openni2_live_" + name); }

std::unique_ptr<FrameSource> Open(const std::string& spec, std::string* error) {
  return OpenSource(spec, CameraIntrinsics{}, 30, error);
}

/// Every frame a source gives until its end (or a status other than a frame).
struct Read {
  std::vector<Frame> frames;
  FrameSource::Status last = FrameSource::Status::kEnd;
  std::string error;
  std::size_t dropped = 0;
};
Read ReadAll(FrameSource& source) {
  Read r;
  for (;;) {
    Frame f;
    r.last = source.Next(&f, &r.error);
    if (r.last != FrameSource::Status::kFrame) break;
    r.frames.push_back(std::move(f));
  }
  r.dropped = source.dropped();
  return r;
}

/// The simulator's own frames of a scenario spec, by index.
std::vector<Frame> SimFrames(const std::string& sim_spec) {
  std::string name, error;
  SimOptions options;
  EXPECT_TRUE(ParseSimSpec(sim_spec, &name, &options, &error)) << error;
  auto sim = Simulator::Create(name, options, &error);
  EXPECT_TRUE(sim) << error;
  std::vector<Frame> out;
  std::vector<GroundTruth> truth;
  for (Frame f; sim && sim->Next(&f, &truth); f = Frame{}) out.push_back(f);
  return out;
}

int Finite(const Cloud& c) {
  return int(std::count_if(c.begin(), c.end(), [](const PointT& p) { return std::isfinite(p.z); }));
}

TEST(VirtualCamera, IsListedAndOpensAnyScenarioByItsUri) {
  REQUIRE_VIRTUAL_CAMERA();
  std::string error;
  // `openni2` alone: the first device OpenNI2 lists, the camera's default scenario.
  auto first = Open("openni2", &error);
  ASSERT_TRUE(first) << error;
  Frame f;
  ASSERT_EQ(first->Next(&f, &error), FrameSource::Status::kFrame) << error;
  EXPECT_EQ(f.cloud->width, 640u);
  EXPECT_EQ(f.cloud->height, 480u);
  EXPECT_GT(Finite(*f.cloud), 100000);
  first.reset();
  // A URI it does not list: OpenNI2 asks the drivers (tryDevice).
  auto crowd = Open("openni2:pptrack-sim://crowd?seed=2&frames=5&size=320x240", &error);
  ASSERT_TRUE(crowd) << error;
  const Read r = ReadAll(*crowd);
  EXPECT_EQ(r.last, FrameSource::Status::kEnd) << r.error;
  ASSERT_FALSE(r.frames.empty());
  EXPECT_EQ(r.frames[0].cloud->width, 320u);
  // One that no driver opens: named, with what OpenNI2 does list.
  EXPECT_FALSE(Open("openni2:pptrack-sim://nosuch", &error));
  EXPECT_NE(error.find("no OpenNI2 device 'pptrack-sim://nosuch' opens (found: "
                       "pptrack-sim://normal?seed=1&frames=90 (pptrack virtual RGB-D camera"),
            std::string::npos)
      << error;
}

// A consumer that keeps up gets the frames at the device's pace: every one, in order, each
// stamped as the simulator stamped it (30 frames/s), the run no faster than its pace. Served at
// half speed (pace=0.5, the stamps still 33 ms apart), so that a loaded sanitized build keeps up
// too: at full speed one lost 22 of 60 to the newest-wins queue.
TEST(VirtualCamera, DeliversTheFramesAtThirtyPerSecondWithTheDevicesIndicesAndStamps) {
  REQUIRE_VIRTUAL_CAMERA();
  const int n = 60;
  std::string error;
  auto source =
      Open("openni2:pptrack-sim://normal?seed=1&frames=" + std::to_string(n) + "&pace=0.5", &error);
  ASSERT_TRUE(source) << error;
  const Read r = ReadAll(*source);
  EXPECT_EQ(r.last, FrameSource::Status::kEnd) << r.error;
  const std::vector<Frame> sim = SimFrames("sim:normal?seed=1&frames=" + std::to_string(n));
  ASSERT_EQ(int(sim.size()), n);
  EXPECT_GE(r.frames.size(), std::size_t(0.95 * n)) << "frames dropped: " << r.dropped;
  EXPECT_EQ(r.frames.front().index, 0) << "the device's first frame is the first delivered";
  std::string indices;
  for (const Frame& f : r.frames) indices += std::to_string(f.index) + " ";
  EXPECT_EQ(r.frames.size() + r.dropped, std::size_t(n))
      << "every frame delivered or counted: " << indices;
  for (std::size_t k = 0; k < r.frames.size(); ++k) {
    const Frame& f = r.frames[k];
    ASSERT_GE(f.index, 0);
    ASSERT_LT(f.index, n);
    if (k > 0) {
      EXPECT_GT(f.index, r.frames[k - 1].index);
    }
    EXPECT_NEAR(f.stamp_s, sim[std::size_t(f.index)].stamp_s - sim[0].stamp_s, 1e-6);
    ASSERT_TRUE(f.received);
  }
  ASSERT_GE(r.frames.size(), 2u);
  const double span_s =
      std::chrono::duration<double>(*r.frames.back().received - *r.frames.front().received).count();
  const double stamps_s = r.frames.back().stamp_s - r.frames.front().stamp_s;
  EXPECT_GE(span_s, 0.9 * stamps_s) << "the device serves at its pace, not faster";
}

// A pipeline slower than the camera (100 ms a frame against 33): it always gets the newest
// frame, the ones in between are counted as dropped, and none is lost uncounted.
TEST(VirtualCamera, ASlowPipelineGetsTheNewestFramesAndTheRestAreCounted) {
  REQUIRE_VIRTUAL_CAMERA();
  const int n = 45;
  std::string error;
  auto source = Open("openni2:pptrack-sim://normal?seed=1&frames=" + std::to_string(n), &error);
  ASSERT_TRUE(source) << error;
  std::vector<int> indices;
  for (;;) {
    Frame f;
    const auto status = source->Next(&f, &error);
    if (status != FrameSource::Status::kFrame) break;
    indices.push_back(f.index);
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  ASSERT_FALSE(indices.empty());
  EXPECT_EQ(indices.back(), n - 1) << "the last frame is never the one dropped";
  EXPECT_EQ(indices.size() + source->dropped(), std::size_t(n));
  EXPECT_GT(source->dropped(), std::size_t(n / 3));
}

// Depth → points as PCL's grabber makes them (1 mm units, its focal length from the reported
// field of view, centre (w-1)/2) against the simulator's exact geometry: each point within the
// 1 mm quantisation, each colour the same, the same pixels without depth.
TEST(VirtualCamera, PointsAndColoursAreTheSimulatorsWithinTheDepthQuantisation) {
  REQUIRE_VIRTUAL_CAMERA();
  std::string error;
  auto source = Open("openni2:pptrack-sim://normal?seed=3&frames=8&pace=0.5", &error);
  ASSERT_TRUE(source) << error;
  const Read r = ReadAll(*source);
  ASSERT_FALSE(r.frames.empty()) << r.error;
  const std::vector<Frame> sim = SimFrames("sim:normal?seed=3&frames=8");
  for (const Frame& f : r.frames) {
    const Frame& s = sim[std::size_t(f.index)];
    EXPECT_NEAR(f.intrinsics.fx, s.intrinsics.fx, 1e-3);
    EXPECT_NEAR(f.intrinsics.fy, s.intrinsics.fy, 1e-3);
    EXPECT_NEAR(f.intrinsics.cx, s.intrinsics.cx, 1e-6);
    EXPECT_NEAR(f.intrinsics.cy, s.intrinsics.cy, 1e-6);
    ASSERT_EQ(f.cloud->size(), s.cloud->size());
    int compared = 0, worst_colour = 0;
    double worst_z = 0, worst_xy = 0;
    for (std::size_t i = 0; i < s.cloud->size(); ++i) {
      const PointT& a = (*f.cloud)[i];
      const PointT& b = (*s.cloud)[i];
      const bool sim_depth = std::isfinite(b.z) && b.z > 0.0005f && b.z <= 10.0f;
      ASSERT_EQ(std::isfinite(a.z), sim_depth) << "pixel " << i << " z " << b.z;
      worst_colour =
          std::max({worst_colour, std::abs(a.r - b.r), std::abs(a.g - b.g), std::abs(a.b - b.b)});
      if (!sim_depth) continue;
      ++compared;
      worst_z = std::max(worst_z, double(std::abs(a.z - b.z)));
      worst_xy = std::max({worst_xy, double(std::abs(a.x - b.x)) / (1 + std::abs(b.x / b.z)),
                           double(std::abs(a.y - b.y)) / (1 + std::abs(b.y / b.z))});
    }
    EXPECT_GT(compared, 100000);
    EXPECT_LE(worst_z, 0.0005 + 1e-6) << "frame " << f.index;
    EXPECT_LE(worst_xy, 0.0005 + 1e-5) << "frame " << f.index;
    EXPECT_EQ(worst_colour, 0) << "frame " << f.index;
  }
}

// pptrack pairs the grabber's depth and colour images itself (at once, not a frame later as
// PCL's XYZRGBA callback does) and makes the points as PCL's grabber does: the same clouds as
// that callback's, frame by frame.
TEST(VirtualCamera, TheCloudsAreThoseOfPclsGrabber) {
  REQUIRE_VIRTUAL_CAMERA();
  const std::string uri = "pptrack-sim://normal?seed=2&frames=8&pace=0.5";
  std::map<int, pcl::PointCloud<pcl::PointXYZRGBA>::ConstPtr> pcl_clouds;
  {
    pcl::io::OpenNI2Grabber grabber(uri);
    std::mutex m;
    std::function<pcl::io::OpenNI2Grabber::sig_cb_openni_point_cloud_rgba> cb =
        [&](const pcl::PointCloud<pcl::PointXYZRGBA>::ConstPtr& c) {
          std::lock_guard<std::mutex> lock(m);
          pcl_clouds[int(c->header.seq)] = c;
        };
    auto connection = grabber.registerCallback(cb);
    grabber.start();
    std::this_thread::sleep_for(std::chrono::seconds(4));  // 8 frames at 15 per second, and more
    grabber.stop();
    connection.disconnect();
  }
  ASSERT_GE(pcl_clouds.size(), 6u);
  std::string error;
  auto source = Open("openni2:" + uri, &error);
  ASSERT_TRUE(source) << error;
  const Read r = ReadAll(*source);
  ASSERT_EQ(r.frames.size(), 8u) << "every frame, the last one too";
  int compared = 0;
  for (const Frame& f : r.frames) {
    const auto it = pcl_clouds.find(f.index + 1);  // device frame indices count from 1
    if (it == pcl_clouds.end()) continue;
    const auto& c = *it->second;
    ASSERT_EQ(c.size(), f.cloud->size());
    int differ = 0;
    for (std::size_t i = 0; i < c.size(); ++i) {
      const auto& a = c[i];
      const PointT& b = (*f.cloud)[i];
      const bool same = std::isfinite(a.z) ? std::abs(a.x - b.x) < 1e-6f &&
                                                 std::abs(a.y - b.y) < 1e-6f && a.z == b.z
                                           : !std::isfinite(b.z);
      differ += !same || a.r != b.r || a.g != b.g || a.b != b.b;
    }
    EXPECT_EQ(differ, 0) << "frame " << f.index;
    ++compared;
  }
  EXPECT_GE(compared, 6);
}

// A device whose lens differs from pptrack's default (an Xtion's 58 degrees): the frame's
// intrinsics are the ones the grabber made the points with, so every point projects back onto
// its own pixel (the image, HOG's patches and the map all rely on it).
TEST(VirtualCamera, TheFramesIntrinsicsAreTheDevicesLens) {
  REQUIRE_VIRTUAL_CAMERA();
  std::string error;
  auto source = Open("openni2:pptrack-sim://normal?seed=1&frames=3&hfov=58&pace=0.5", &error);
  ASSERT_TRUE(source) << error;
  const Read r = ReadAll(*source);
  ASSERT_FALSE(r.frames.empty()) << r.error;
  const Frame& f = r.frames.front();
  EXPECT_NEAR(f.intrinsics.fx, 320.0 / std::tan(29.0 * M_PI / 180.0), 0.01);
  EXPECT_NEAR(f.intrinsics.fy, f.intrinsics.fx, 1e-6);
  double worst = 0;
  for (int v = 0; v < 480; ++v)
    for (int u = 0; u < 640; ++u) {
      const PointT& p = f.cloud->at(u, v);
      if (!std::isfinite(p.z)) continue;
      const Eigen::Vector2f px = f.intrinsics.Project(p.getVector3fMap());
      worst = std::max({worst, double(std::abs(px.x() - u)), double(std::abs(px.y() - v))});
    }
  EXPECT_LT(worst, 1e-2) << "pixels off between the cloud and the frame's intrinsics";
}

std::vector<TrackerFrame> Track(const std::vector<Frame>& frames) {
  std::string error;
  auto tracking = PeopleTracking::Create(TrackingConfig{}, &error);
  EXPECT_TRUE(tracking) << error;
  std::vector<TrackerFrame> out;
  for (const Frame& f : frames) out.push_back(tracking->Process(f).tracks);
  return out;
}

// `pptrack record` → .oni → `openni2:FILE.oni`: OpenNI2's Recorder and its OniFile player give
// back every frame (lossless), so the clouds and tracks are the live run's.
TEST(OniRecording, PlaysBackTheLiveFramesAndTracksExactly) {
  REQUIRE_VIRTUAL_CAMERA();
  const int n = 24;
  const std::string uri = "pptrack-sim://normal?seed=1&frames=" + std::to_string(n) + "&pace=0.5";
  const std::string path = TempDir("record") + "/normal.oni";
  const OniRecording rec = RecordOni(uri, path, n);
  ASSERT_TRUE(rec.error.empty()) << rec.error;
  EXPECT_EQ(rec.frames, n);
  ASSERT_TRUE(fs::is_regular_file(path));

  std::string error;
  auto live = Open("openni2:" + uri, &error);
  ASSERT_TRUE(live) << error;
  const Read l = ReadAll(*live);
  live.reset();
  ASSERT_EQ(l.dropped, 0u) << "at half speed nothing should be lost; the comparison needs all";
  ASSERT_EQ(int(l.frames.size()), n);
  auto playback = Open("openni2:" + path, &error);
  ASSERT_TRUE(playback) << error;
  EXPECT_EQ(playback->size(), std::optional<std::size_t>(n));
  const Read p = ReadAll(*playback);
  EXPECT_EQ(p.last, FrameSource::Status::kEnd) << p.error;
  ASSERT_EQ(int(p.frames.size()), n) << "a recording plays once, every frame";
  for (std::size_t k = 0; k < l.frames.size(); ++k) {
    const Frame& a = l.frames[k];
    const Frame& b = p.frames[k];
    EXPECT_EQ(a.index, b.index);
    EXPECT_NEAR(a.stamp_s, b.stamp_s, 1e-6);
    EXPECT_FALSE(b.received) << "a recording has no sensor latency";
    EXPECT_NEAR(a.intrinsics.fx, b.intrinsics.fx, 1e-3);
    EXPECT_EQ(a.intrinsics.cx, b.intrinsics.cx);
    ASSERT_EQ(a.cloud->size(), b.cloud->size());
    // OpenNI2's lossless depth codec (16z, the only one its Recorder writes depth with) gives
    // back two of the image's last three pixels changed in some frames (the bottom-right corner:
    // 2188 mm played back as 2203 here); every other pixel is the live one.
    const std::size_t corner = a.cloud->size() - 3;
    int differ = 0;
    for (std::size_t i = 0; i < corner; ++i) {
      const PointT& x = (*a.cloud)[i];
      const PointT& y = (*b.cloud)[i];
      const bool same = std::isfinite(x.z)
                            ? std::isfinite(y.z) && std::abs(x.z - y.z) < 1e-6f &&
                                  std::abs(x.x - y.x) < 1e-5f && std::abs(x.y - y.y) < 1e-5f
                            : !std::isfinite(y.z);
      if (!same || x.r != y.r || x.g != y.g || x.b != y.b) {
        if (differ < 3)
          ADD_FAILURE() << "frame " << k << " pixel " << i << ": " << x.x << " " << x.y << " "
                        << x.z << " rgb " << int(x.r) << "," << int(x.g) << "," << int(x.b)
                        << " vs " << y.x << " " << y.y << " " << y.z << " rgb " << int(y.r) << ","
                        << int(y.g) << "," << int(y.b);
        ++differ;
      }
    }
    EXPECT_EQ(differ, 0) << "frame " << k << ": pixels that differ from PCL's grabber";
  }
  const std::vector<TrackerFrame> ta = Track(l.frames), tb = Track(p.frames);
  ASSERT_EQ(ta.size(), tb.size());
  int tracked = 0;
  for (std::size_t k = 0; k < ta.size(); ++k) {
    ASSERT_EQ(ta[k].tracks.size(), tb[k].tracks.size()) << "frame " << k;
    EXPECT_EQ(ta[k].target_id, tb[k].target_id);
    for (std::size_t j = 0; j < ta[k].tracks.size(); ++j) {
      EXPECT_EQ(ta[k].tracks[j].id, tb[k].tracks[j].id);
      EXPECT_LT((ta[k].tracks[j].x - tb[k].tracks[j].x).norm(), 1e-4);
    }
    tracked += int(ta[k].tracks.size());
  }
  EXPECT_GE(tracked, int(ta.size())) << "the comparison saw tracks";
}

TEST(OniRecording, ATruncatedOrForeignFileIsAClearError) {
  REQUIRE_VIRTUAL_CAMERA();
  const std::string dir = TempDir("bad");
  const std::string foreign = dir + "/foreign.oni";
  std::ofstream(foreign) << "this is not an OpenNI2 recording\n";
  std::string error;
  EXPECT_FALSE(Open("openni2:" + foreign, &error));
  EXPECT_NE(error.find("openni2:" + foreign + ": OpenNI2 cannot open it"), std::string::npos)
      << error;

  const std::string whole = dir + "/whole.oni";
  ASSERT_TRUE(RecordOni("pptrack-sim://normal?seed=1&frames=12&pace=0.5", whole, 12).error.empty());
  const std::string cut = dir + "/cut.oni";
  {
    std::ifstream in(whole, std::ios::binary);
    std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    std::ofstream(cut, std::ios::binary).write(bytes.data(), std::streamsize(bytes.size() / 3));
  }
  auto source = Open("openni2:" + cut, &error);
  if (!source) {  // refused at open: named
    EXPECT_NE(error.find(cut), std::string::npos) << error;
    return;
  }
  const Read r = ReadAll(*source);  // or it plays what is whole, then ends
  EXPECT_LT(r.frames.size(), 12u);
}

TEST(DeviceFaults, FramesTheDeviceLosesAreCountedAndTheirIndicesSkipped) {
  REQUIRE_VIRTUAL_CAMERA();
  std::string error;
  auto source = Open("openni2:pptrack-sim://normal?seed=1&frames=40&drop=4&pace=0.5", &error);
  ASSERT_TRUE(source) << error;
  const Read r = ReadAll(*source);
  EXPECT_EQ(r.last, FrameSource::Status::kEnd) << r.error;
  for (const Frame& f : r.frames) EXPECT_NE(f.index % 4, 3) << "device frame " << f.index + 1;
  // Device frames 4, 8, ..., 36 are gaps between delivered ones; 40, the last, leaves none.
  EXPECT_EQ(r.frames.size() + r.dropped, 39u);
  EXPECT_GE(r.dropped, 9u);
}

TEST(DeviceFaults, AnUnpluggedDeviceEndsTheRunWithWhatCameBefore) {
  REQUIRE_VIRTUAL_CAMERA();
  std::string error;
  auto source = Open("openni2:pptrack-sim://normal?seed=1&frames=40&unplug=12", &error);
  ASSERT_TRUE(source) << error;
  const Read r = ReadAll(*source);
  EXPECT_EQ(r.last, FrameSource::Status::kGone);
  EXPECT_NE(r.error.find("the device was unplugged (OpenNI2 reports it disconnected) after"),
            std::string::npos)
      << r.error;
  EXPECT_GE(r.frames.size(), 1u);
  EXPECT_LE(r.frames.size(), 12u);
}

TEST(DeviceFaults, AFrozenStreamIsAStallAndTheFramesAfterItStillCome) {
  REQUIRE_VIRTUAL_CAMERA();
  std::string error;
  auto source = Open("openni2:pptrack-sim://normal?seed=1&frames=16&freeze=6&freeze_s=2", &error);
  ASSERT_TRUE(source) << error;
  auto guarded = WithStallTimeout(std::move(source), 0.5);
  int frames = 0, stalls = 0, last_index = -1, after_freeze = 0;
  for (;;) {
    Frame f;
    const auto status = guarded->Next(&f, &error);
    if (status == FrameSource::Status::kEnd) break;
    if (status == FrameSource::Status::kStalled) {
      EXPECT_NE(error.find("(the stream stalled)"), std::string::npos) << error;
      ++stalls;
      continue;
    }
    ASSERT_EQ(status, FrameSource::Status::kFrame) << error;
    ++frames;
    if (f.index > 6) ++after_freeze;
    last_index = f.index;
  }
  EXPECT_GE(stalls, 1);
  EXPECT_EQ(last_index, 15) << "the frames after the freeze came";
  EXPECT_GE(after_freeze, 1);
  // How many a slow (sanitized, loaded) reader gets depends on its speed; none goes uncounted.
  EXPECT_EQ(std::size_t(frames) + guarded->dropped(), 16u);
}

TEST(DeviceFaults, AFrameWithoutDepthIsTrackedAsEmptyAndTheRunGoesOn) {
  REQUIRE_VIRTUAL_CAMERA();
  std::string error;
  auto source = Open("openni2:pptrack-sim://normal?seed=1&frames=10&nodepth=4&pace=0.5", &error);
  ASSERT_TRUE(source) << error;
  const Read r = ReadAll(*source);
  ASSERT_EQ(r.frames.size(), 10u) << r.error;
  for (const Frame& f : r.frames) EXPECT_EQ(Finite(*f.cloud) == 0, f.index == 4) << f.index;
  const std::vector<TrackerFrame> t = Track(r.frames);
  ASSERT_EQ(t.size(), 10u);
  EXPECT_FALSE(t[9].tracks.empty()) << "tracking goes on after the empty frame";
}

// ---- The threads OpenNI2 frames are waited for on (openni2_threads.hpp) ----

// libOpenNI2 reads the descriptor of every thread that ever waited for a frame when another
// waits for the first time; one whose stack is unmapped by then is a SIGSEGV. So the work runs
// on threads still alive after it, which later work reuses; two pieces at once run at once.
TEST(OpenNI2Threads, WorkRunsOnThreadsThatOutliveItAndAreReused) {
  std::mutex m;
  std::condition_variable cv;
  int arrived = 0;
  pthread_t a{}, b{};
  auto meet = [&](pthread_t* self) {
    *self = pthread_self();
    std::unique_lock<std::mutex> lock(m);
    ++arrived;
    cv.notify_all();
    cv.wait_for(lock, std::chrono::seconds(10), [&] { return arrived == 2; });
  };
  openni2::Task first = openni2::Start([&] { meet(&a); });
  openni2::Task second = openni2::Start([&] { meet(&b); });
  first.Join();
  second.Join();
  ASSERT_EQ(arrived, 2);
  EXPECT_FALSE(pthread_equal(a, b)) << "two pieces of work at once on two threads";
  EXPECT_EQ(pthread_kill(a, 0), 0) << "the thread is alive after its work";
  EXPECT_EQ(pthread_kill(b, 0), 0) << "the thread is alive after its work";
  pthread_t c{};
  openni2::Run([&] { c = pthread_self(); });
  EXPECT_TRUE(pthread_equal(c, a) || pthread_equal(c, b)) << "an idle thread is reused";
  EXPECT_FALSE(pthread_equal(c, pthread_self()));
}

// ---- The command line (normal builds; the sanitized one builds no pptrack executable) ----

using test::CountLines;
using test::Pptrack;
using test::RunResult;

#define REQUIRE_PPTRACK()       \
  if (!fs::exists(PPTRACK_BIN)) \
  GTEST_SKIP() << PPTRACK_BIN " is not built (the sanitized suite builds no executable)"

TEST(LiveCommandLine, AnUnpluggedDeviceKeepsTheResultsAndExitsNonZero) {
  REQUIRE_VIRTUAL_CAMERA();
  REQUIRE_PPTRACK();
  const std::string out = TempDir("unplug_cli");
  const RunResult r = Pptrack(
      "track 'openni2:pptrack-sim://normal?seed=1&frames=40&unplug=20' "
      "--classifier none --out " +
      out);
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_EQ(CountLines(r.out, "unplugged"), 1) << r.out;
  EXPECT_EQ(CountLines(r.out, "the input is gone after"), 1) << r.out;
  std::ifstream jsonl(out + "/tracks.jsonl");
  int lines = 0;
  for (std::string line; std::getline(jsonl, line);) ++lines;
  EXPECT_GE(lines, 5) << "the frames before the unplug are kept";
}

void WriteTruth(const std::string& sim_spec, const std::string& dir) {
  std::string name, error;
  SimOptions options;
  ASSERT_TRUE(ParseSimSpec(sim_spec, &name, &options, &error)) << error;
  auto sim = Simulator::Create(name, options, &error);
  ASSERT_TRUE(sim) << error;
  std::ofstream gt(dir + "/gt.csv"), poses(dir + "/poses.txt");
  gt << GroundTruthCsvHeader() << "\n";
  std::vector<GroundTruth> truth;
  for (Frame f; sim->Next(&f, &truth); f = Frame{}) {
    poses << TumPoseLine(f.stamp_s, *f.T_world_camera) << "\n";
    for (const GroundTruth& g : truth) gt << GroundTruthCsvRow(g) << "\n";
  }
}

MotMetrics Score(const std::string& gt, const std::string& tracks) {
  std::vector<MotObject> g, h;
  std::string error;
  EXPECT_TRUE(ReadGroundTruthCsv(gt, 0.25f, &g, &error)) << error;
  EXPECT_TRUE(ReadTracksCsv(tracks, &h, &error)) << error;
  return EvaluateMot(g, h, 0.5f);
}

// `track openni2:` through the whole pipeline, its poses from a file (as a robot's odometry
// would give them), scored against the simulator's ground truth: as good as the simulator's own
// frames, the latency and drops reported.
TEST(LiveCommandLine, TracksThroughTheVirtualCameraAsWellAsOnTheSimulatorsFrames) {
  REQUIRE_VIRTUAL_CAMERA();
  REQUIRE_PPTRACK();
  const std::string dir = TempDir("scored");
  const std::string spec = "normal?seed=1&frames=60";
  WriteTruth("sim:" + spec, dir);
  const RunResult direct = Pptrack("track 'sim:" + spec + "' --out " + dir + "/direct");
  ASSERT_EQ(direct.code, 0) << direct.out;
  const RunResult live = Pptrack("track 'openni2:pptrack-sim://" + spec + "&pace=0.25' --poses " +
                                 dir + "/poses.txt --out " + dir + "/live");
  ASSERT_EQ(live.code, 0) << live.out;
  // At a quarter of the pace a frame is 133 ms apart: the pipeline keeps up (a loaded machine
  // may still lose one or two, which the score below then counts as misses).
  const auto at = live.out.find("live input: ");
  ASSERT_NE(at, std::string::npos) << live.out;
  EXPECT_LE(std::stoi(live.out.substr(at + 12)), 2) << live.out;
  EXPECT_EQ(CountLines(live.out, "latency sensor to result: median"), 1) << live.out;
  const MotMetrics a = Score(dir + "/gt.csv", dir + "/direct/tracks_mot.csv");
  const MotMetrics b = Score(dir + "/gt.csv", dir + "/live/tracks_mot.csv");
  EXPECT_GE(a.gt, 60);
  EXPECT_EQ(a.gt, b.gt);
  EXPECT_NEAR(b.mota, a.mota, 0.05) << "direct " << a.mota << ", through OpenNI2 " << b.mota;
  EXPECT_NEAR(b.idf1, a.idf1, 0.05) << "direct " << a.idf1 << ", through OpenNI2 " << b.idf1;
}

TEST(LiveCommandLine, RecordWritesAnOniThatTrackPlaysAndABadOneExitsOne) {
  REQUIRE_VIRTUAL_CAMERA();
  REQUIRE_PPTRACK();
  const std::string dir = TempDir("record_cli");
  RunResult r = Pptrack("record 'openni2:pptrack-sim://normal?seed=1&frames=10&pace=0.5' " + dir +
                        "/r.oni --frames 10");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_EQ(CountLines(r.out, "10 frame(s) of openni2:"), 1) << r.out;
  r = Pptrack("track openni2:" + dir + "/r.oni --classifier none --out " + dir + "/t");
  EXPECT_EQ(r.code, 0) << r.out;
  std::ifstream jsonl(dir + "/t/tracks.jsonl");
  int lines = 0;
  for (std::string line; std::getline(jsonl, line);) ++lines;
  EXPECT_EQ(lines, 10);
  std::ofstream(dir + "/bad.oni") << "garbage";
  r = Pptrack("track openni2:" + dir + "/bad.oni --out " + dir + "/b");
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_EQ(CountLines(r.out, "OpenNI2 cannot open it"), 1) << r.out;
  r = Pptrack("record 'openni2:pptrack-sim://nosuch' " + dir + "/n.oni");
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_EQ(CountLines(r.out, "does not open"), 1) << r.out;
}

}  // namespace
}  // namespace pptrack
