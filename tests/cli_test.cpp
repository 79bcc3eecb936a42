// The pptrack command line on good and bad input: exit codes, messages, nothing lost.
#include <gtest/gtest.h>
#include <pcl/io/pcd_io.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>
#include <sstream>
#include <thread>

#include "test_util.hpp"
#include "tests/mqtt_broker.hpp"
#include "tests/run_pptrack.hpp"

namespace fs = std::filesystem;

namespace pptrack {
namespace {

using test::CountLines;
using test::Pptrack;
using test::RunResult;
using test::Shell;

class CliTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::path(::testing::TempDir()) /
           ("cli_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  std::string Path(const std::string& n) const { return (dir_ / n).string(); }
  /// The built-in scene as a PCD file, written once by `pptrack sample`.
  std::string Scene() {
    const std::string p = Path("scene.pcd");
    if (!fs::exists(p)) {
      EXPECT_EQ(Pptrack("sample " + p).code, 0);
    }
    return p;
  }
  fs::path dir_;
};

TEST_F(CliTest, BuiltInDefaultIsTheSimulatorAndRuns) {
  const RunResult r = Pptrack("detect --classifier none --json " + Path("d.jsonl") + " --image " +
                              Path("d.png") + " --image-every 180");
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_EQ(CountLines(r.out, "\"people\":["), 360) << "sim:normal has 360 frames";
  EXPECT_EQ(CountLines(r.out, "\"source\":\"sim:normal#"), 360);
  EXPECT_TRUE(fs::exists(Path("d.jsonl")));
  EXPECT_GT(fs::file_size(Path("d_000000.png")), 10000u);
  EXPECT_TRUE(fs::exists(Path("d_000180.png")));
  EXPECT_FALSE(fs::exists(Path("d_000030.png")));
}

TEST_F(CliTest, SimulateWritesARecordingThatDetectReads) {
  // What the files hold is tested in-process (bench_test, Recording); here: the command.
  const RunResult r = Pptrack("simulate occlusion --seed 3 --frames 2 --out " + Path("sim"));
  ASSERT_EQ(r.code, 0) << r.out;
  const RunResult d = Pptrack("detect " + Path("sim") + " --classifier none");
  EXPECT_EQ(d.code, 0) << d.out;
  EXPECT_EQ(CountLines(d.out, "\"people\":["), 2);
}

TEST_F(CliTest, SimulateRejectsBadScenariosAndParameters) {
  const RunResult r = Pptrack("simulate party --out " + Path("x"));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("valid: normal, lighting, occlusion, interference, loss, crowd"),
            std::string::npos)
      << r.out;
  EXPECT_NE(Pptrack("simulate crowd --frames -3 --out " + Path("x")).code, 0);
  const RunResult spec = Pptrack("detect 'sim:crowd?sed=1'");
  EXPECT_EQ(spec.code, 1);
  EXPECT_NE(
      spec.out.find("unknown parameter 'sed' (valid: seed, frames, real, stall, people, size)"),
      std::string::npos)
      << spec.out;
}

TEST_F(CliTest, MissingFileIsOneLineAndNonZero) {
  const RunResult r = Pptrack("detect " + Path("missing.pcd"));
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.out.find("missing.pcd: no such file"), std::string::npos) << r.out;
}

TEST_F(CliTest, BadGroundTextIsRejected) {
  for (const char* g : {"1,2,3", "a,b,c,d", "1,2,3,4,5", "0,0,0,1", "1,2,,4"}) {
    const RunResult r = Pptrack("detect " + Scene() + " --ground " + g);
    EXPECT_EQ(r.code, 2) << g << ": " << r.out;
    EXPECT_NE(r.out.find("ground"), std::string::npos) << r.out;
    EXPECT_EQ(r.out.find("\"people\""), std::string::npos) << "no result for bad options";
  }
}

TEST_F(CliTest, BadValuesAndMissingSvmAreRejected) {
  EXPECT_EQ(Pptrack("detect " + Scene() + " --voxel -1").code, 2);
  EXPECT_EQ(Pptrack("detect " + Scene() + " --max-height 1.0").code, 2);
  const RunResult r = Pptrack("detect " + Scene() + " --svm " + Path("none.yaml"));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("none.yaml: cannot open SVM file"), std::string::npos) << r.out;
  EXPECT_NE(Pptrack("detect " + Scene() + " --classifier pcl").out.find("--svm"),
            std::string::npos);
}

TEST_F(CliTest, CorruptFileInADirectoryIsReportedAndTheRestProcessed) {
  const std::string scene = Scene();
  fs::create_directories(dir_ / "seq");
  fs::copy_file(scene, dir_ / "seq" / "a.pcd");
  fs::copy_file(scene, dir_ / "seq" / "b.pcd");
  fs::resize_file(dir_ / "seq" / "b.pcd", fs::file_size(scene) / 2);  // truncated in the middle
  fs::copy_file(scene, dir_ / "seq" / "c.pcd");
  const RunResult r = Pptrack("detect " + (dir_ / "seq").string() + " --classifier none --json " +
                              Path("seq.jsonl"));
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_NE(r.out.find("b.pcd: truncated PCD"), std::string::npos) << r.out;
  EXPECT_EQ(CountLines(r.out, "\"people\":["), 2) << "frames a and c are processed";
  std::ifstream json(Path("seq.jsonl"));
  std::stringstream all;
  all << json.rdbuf();
  EXPECT_EQ(CountLines(all.str(), "\"frame\":"), 3);
  EXPECT_EQ(CountLines(all.str(), "\"error\":"), 1);
}

TEST_F(CliTest, XyzOnlyCloudsWarnOnce) {
  pcl::PointCloud<pcl::PointXYZ> xyz;
  pcl::io::loadPCDFile(Scene(), xyz);
  fs::create_directories(dir_ / "xyz");
  pcl::io::savePCDFileBinary((dir_ / "xyz" / "1.pcd").string(), xyz);
  pcl::io::savePCDFileBinary((dir_ / "xyz" / "2.pcd").string(), xyz);
  const RunResult r = Pptrack("detect " + (dir_ / "xyz").string());
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_EQ(CountLines(r.out, "no colour"), 1) << r.out;
  EXPECT_EQ(CountLines(r.out, "\"hog\":false"), 2);
}

TEST_F(CliTest, AllNaNAndEmptyAndGarbage) {
  Cloud nan_cloud(4, 4);
  for (auto& p : nan_cloud) p.x = p.y = p.z = std::numeric_limits<float>::quiet_NaN();
  pcl::io::savePCDFileBinary(Path("nan.pcd"), nan_cloud);
  const RunResult nan_run = Pptrack("detect " + Path("nan.pcd"));
  EXPECT_EQ(nan_run.code, 1);
  EXPECT_NE(nan_run.out.find("nan.pcd: no finite point"), std::string::npos) << nan_run.out;
  std::ofstream(Path("junk.pcd")) << "junk";
  const RunResult junk = Pptrack("detect " + Path("junk.pcd"));
  EXPECT_EQ(junk.code, 1);
  EXPECT_NE(junk.out.find("junk.pcd: not a PCD file"), std::string::npos) << junk.out;
}

TEST_F(CliTest, TrackWritesItsOutputsAndEvalScoresThem) {
  const RunResult r = Pptrack("track 'sim:normal?frames=60' --classifier none --out " + Path("t"));
  ASSERT_EQ(r.code, 0) << r.out;
  for (const char* f : {"tracks.jsonl", "tracks_mot.csv", "similarity.png", "gt.csv"})
    EXPECT_TRUE(fs::exists(dir_ / "t" / f)) << f;
  std::ifstream jsonl(Path("t/tracks.jsonl"));
  std::stringstream all;
  all << jsonl.rdbuf();
  EXPECT_EQ(CountLines(all.str(), "\"tracks\":"), 60);
  EXPECT_GT(CountLines(all.str(), "\"is_target\":true"), 50);
  const RunResult e =
      Pptrack("eval --gt " + Path("t/gt.csv") + " --tracks " + Path("t/tracks_mot.csv"));
  ASSERT_EQ(e.code, 0) << e.out;
  EXPECT_NE(e.out.find("MOTA"), std::string::npos);
  EXPECT_NE(e.out.find("IDSW 0"), std::string::npos) << e.out;
  EXPECT_NE(e.out.find("under 25 % visible is an ignore region"), std::string::npos) << e.out;
  const RunResult old = Pptrack("eval --drop-below-visible --gt " + Path("t/gt.csv") +
                                " --tracks " + Path("t/tracks_mot.csv"));
  ASSERT_EQ(old.code, 0) << old.out;
  EXPECT_NE(old.out.find("0 on ignore regions"), std::string::npos) << old.out;
  // A track id twice in a frame: exit 2 and the line named.
  const std::string dup = Path("dup_tracks.csv");
  std::ofstream(dup) << "frame,id,x,y,is_target\n4,2,1,1,1\n4,2,1.5,1,0\n";
  const RunResult d = Pptrack("eval --gt " + Path("t/gt.csv") + " --tracks " + dup);
  EXPECT_EQ(d.code, 2) << d.out;
  EXPECT_NE(d.out.find("dup_tracks.csv:3: id 2 is twice in frame 4 (also on line 2)"),
            std::string::npos)
      << d.out;
}

/// Starts `pptrack args` with its output in `log`; the child's pid.
pid_t SpawnPptrack(const std::string& args, const std::string& log) {
  const std::string cmd = "exec " + std::string(PPTRACK_BIN) + " " + args + " > " + log + " 2>&1";
  const char* argv[] = {"/bin/sh", "-c", cmd.c_str(), nullptr};
  pid_t pid = -1;
  EXPECT_EQ(posix_spawn(&pid, "/bin/sh", nullptr, nullptr, const_cast<char**>(argv), environ), 0);
  return pid;
}

std::vector<std::string> Lines(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

/// Waits until `path` has at least n lines (a minute at most).
void WaitForLines(const std::string& path, std::size_t n) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (Lines(path).size() < n && std::chrono::steady_clock::now() < until)
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  ASSERT_GE(Lines(path).size(), n) << path;
}

TEST_F(CliTest, ARunKilledMidwayKeepsEveryCompletedFrame) {
  const std::string out = Path("k");
  const pid_t pid = SpawnPptrack("track sim:follow --map --out " + out, Path("k.log"));
  WaitForLines(out + "/commands.jsonl", 40);
  ASSERT_EQ(kill(pid, SIGKILL), 0);
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFSIGNALED(status));
  // Every line written is a whole frame; the frames and commands agree up to where it stopped.
  const auto frames = Lines(out + "/tracks.jsonl"), commands = Lines(out + "/commands.jsonl");
  ASSERT_GE(frames.size(), 40u);
  for (std::size_t i = 0; i < frames.size(); ++i) {
    const auto j = nlohmann::json::parse(frames[i], nullptr, false);
    ASSERT_FALSE(j.is_discarded()) << "line " << i + 1 << ": " << frames[i];
    EXPECT_EQ(j["frame"], int(i));
  }
  for (const auto& c : commands)
    EXPECT_FALSE(nlohmann::json::parse(c, nullptr, false).is_discarded());
  EXPECT_GE(commands.size() + 1, frames.size());
  EXPECT_LE(commands.size(), frames.size());
  EXPECT_TRUE(fs::exists(out + "/config.yaml"));
  EXPECT_FALSE(fs::exists(out + "/map.bt")) << "written only at the end";
  for (const auto& e : fs::directory_iterator(out))
    EXPECT_EQ(e.path().string().find(".partial"), std::string::npos) << e.path();
}

TEST_F(CliTest, SigintAndSigtermEndARunWithItsSummaryWritten) {
  for (int sig : {SIGINT, SIGTERM}) {
    const std::string out = Path("s" + std::to_string(sig));
    const pid_t pid = SpawnPptrack("track sim:follow --map --out " + out, out + ".log");
    WaitForLines(out + "/tracks.jsonl", 30);
    ASSERT_EQ(kill(pid, sig), 0);
    int status = 0;
    waitpid(pid, &status, 0);
    ASSERT_TRUE(WIFEXITED(status)) << "ended by itself, not by the signal";
    EXPECT_EQ(WEXITSTATUS(status), 128 + sig);
    std::ifstream log(out + ".log");
    std::stringstream text;
    text << log.rdbuf();
    EXPECT_NE(text.str().find(sig == SIGINT ? "stopped by SIGINT" : "stopped by SIGTERM"),
              std::string::npos)
        << text.str();
    const auto frames = Lines(out + "/tracks.jsonl");
    EXPECT_NE(text.str().find(std::to_string(frames.size()) + " frames"), std::string::npos)
        << "the summary counts the frames written: " << text.str();
    EXPECT_EQ(Lines(out + "/commands.jsonl").size(), frames.size());
    for (const char* f : {"similarity.png", "map.png", "map.bt", "config.yaml"}) {
      ASSERT_TRUE(fs::exists(out + "/" + f)) << f;
      EXPECT_GT(fs::file_size(out + "/" + f), 100u) << f;
    }
    const RunResult plan = Pptrack("plan --map " + out + "/map.bt --from 0.5,0 --to 1.5,0");
    EXPECT_NE(plan.code, 2) << "the map reads back: " << plan.out;
    EXPECT_EQ(plan.out.find("not an OctoMap"), std::string::npos) << plan.out;
  }
}

/// Waits for `pid` to end; its exit code, or -1 when a signal ended it.
int ExitCode(pid_t pid) {
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string FileText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream all;
  all << in.rdbuf();
  return all.str();
}

TEST_F(CliTest, BadCameraUpIsRejectedAndALevelOneChangesNothing) {
  for (const char* u : {"1,2", "a,b,c", "0,0,0", "1,2,3,4"}) {
    const RunResult r = Pptrack("detect " + Scene() + " --camera-up " + u);
    EXPECT_EQ(r.code, 2) << u << ": " << r.out;
    EXPECT_NE(r.out.find("camera"), std::string::npos) << r.out;
  }
  // The built-in scene's camera is level: its own -y as up gives the same plane and people.
  const RunResult plain = Pptrack("detect " + Scene() + " --json " + Path("plain.jsonl"));
  const RunResult given =
      Pptrack("detect " + Scene() + " --camera-up 0,-2,0 --json " + Path("given.jsonl"));
  ASSERT_EQ(plain.code, 0) << plain.out;
  ASSERT_EQ(given.code, 0) << given.out;
  const auto first = [](const std::string& text) {
    return nlohmann::json::parse(text.substr(0, text.find('\n')), nullptr, false);
  };
  const auto a = first(FileText(Path("plain.jsonl"))), b = first(FileText(Path("given.jsonl")));
  ASSERT_FALSE(a.is_discarded());
  ASSERT_FALSE(b.is_discarded());
  EXPECT_EQ(a["ground"], b["ground"]);
  EXPECT_EQ(a["people"].size(), b["people"].size());
  EXPECT_FALSE(a["people"].empty());
}

// Every command that writes files ends on SIGHUP as on SIGINT / SIGTERM: a stop after the item
// in hand, its files whole, exit 128 + the signal. Also when the input hangs (a stalled read,
// with or without --stall-timeout): the stop does not wait for it.
TEST_F(CliTest, EveryWritingCommandStopsOnASignalWithItsFilesWhole) {
  struct Case {
    const char* name;
    std::string args, wait_for;
    int sig;
  };
  const std::vector<Case> cases = {
      {"hup", "track sim:follow --classifier none --out " + Path("hup"), Path("hup/tracks.jsonl"),
       SIGHUP},
      {"stalled", "track 'sim:normal?frames=30&stall=5' --classifier none --out " + Path("stalled"),
       Path("stalled/tracks.jsonl"), SIGINT},
      {"no_timeout",
       "track 'sim:normal?frames=30&stall=5' --classifier none --stall-timeout 0 --out " +
           Path("no_timeout"),
       Path("no_timeout/tracks.jsonl"), SIGTERM},
      {"simulate", "simulate normal --frames 300 --out " + Path("simulate"),
       Path("simulate/gt.csv"), SIGINT},
      // --realtime at a frame an hour: the wait for the second frame ends on the signal.
      {"realtime",
       "track " + Path("rt") + " --classifier none --fps 0.0003 --realtime --out " +
           Path("realtime"),
       Path("realtime/tracks.jsonl"), SIGINT},
  };
  fs::create_directories(Path("rt"));
  for (const char* n : {"a.pcd", "b.pcd"}) fs::copy_file(Scene(), Path("rt/") + n);
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    const std::string log = Path(std::string(c.name) + ".log");
    const pid_t pid = SpawnPptrack(c.args, log);
    WaitForLines(c.wait_for, std::string(c.name) == "realtime" ? 1 : 5);
    ASSERT_EQ(kill(pid, c.sig), 0);
    EXPECT_EQ(ExitCode(pid), 128 + c.sig) << FileText(log);
    const std::string text = FileText(log);
    EXPECT_NE(text.find(std::string("stopped by ") + (c.sig == SIGHUP   ? "SIGHUP"
                                                      : c.sig == SIGINT ? "SIGINT"
                                                                        : "SIGTERM")),
              std::string::npos)
        << text;
  }
  // The tracks written are whole lines, and the summaries are there.
  for (const char* run : {"hup", "stalled", "no_timeout"}) {
    const auto lines = Lines(Path(std::string(run) + "/tracks.jsonl"));
    ASSERT_GE(lines.size(), 5u) << run;
    for (const auto& l : lines)
      EXPECT_FALSE(nlohmann::json::parse(l, nullptr, false).is_discarded());
    EXPECT_TRUE(fs::exists(Path(std::string(run) + "/similarity.png"))) << run;
  }
  // simulate: poses.txt and gt.csv match the frames on disk, line for frame.
  int pcd = 0;
  for (const auto& e : fs::directory_iterator(Path("simulate")))
    pcd += e.path().extension() == ".pcd";
  EXPECT_GT(pcd, 0);
  EXPECT_LT(pcd, 300);
  EXPECT_EQ(Lines(Path("simulate/poses.txt")).size(), std::size_t(pcd) + 1);
  EXPECT_TRUE(fs::exists(Path("simulate/scene.json")));
}

// A disk that fills (here a file-size limit: writes past it fail as on a full disk): the run
// ends with exit 1 and an error naming the file and the reason; every line written is whole,
// and the closing line does not list the file that failed.
TEST_F(CliTest, AFullDiskIsAnErrorAndTheFilesStayValid) {
  const auto limited = [&](const std::string& args) {
    return Shell("ulimit -f 40; trap '' XFSZ; " + std::string(PPTRACK_BIN) + " " + args + " 2>&1");
  };
  const RunResult t =
      limited("track 'sim:normal?frames=90' --classifier none --snapshots 0 --out " + Path("t"));
  EXPECT_EQ(t.code, 1) << t.out;
  EXPECT_NE(t.out.find(Path("t") + "/tracks.jsonl: cannot write (File too large)"),
            std::string::npos)
      << t.out;
  EXPECT_EQ(t.out.find("tracks.jsonl, "), std::string::npos) << "listed as written: " << t.out;
  const auto frames = Lines(Path("t/tracks.jsonl"));
  ASSERT_GT(frames.size(), 10u);
  EXPECT_LT(frames.size(), 90u);
  for (const auto& l : frames)
    ASSERT_FALSE(nlohmann::json::parse(l, nullptr, false).is_discarded());
  EXPECT_EQ(FileText(Path("t/tracks.jsonl")).back(), '\n');

  const RunResult d =
      limited("detect 'sim:normal?frames=200' --classifier none --json " + Path("d/d.jsonl"));
  EXPECT_EQ(d.code, 1) << d.out;
  EXPECT_NE(d.out.find(Path("d/d.jsonl") + ": cannot write (File too large)"), std::string::npos)
      << d.out;
  const auto lines = Lines(Path("d/d.jsonl"));
  ASSERT_GT(lines.size(), 5u);
  for (const auto& l : lines) ASSERT_FALSE(nlohmann::json::parse(l, nullptr, false).is_discarded());
}

// An output that is one of the inputs is refused before anything is written; a second run
// into a folder another run is writing is refused and told the holder's pid.
TEST_F(CliTest, AnOutputThatIsTheInputOrInUseIsRefused) {
  const std::string scene = Scene();
  const auto before = fs::file_size(scene);
  const RunResult same = Pptrack("detect " + scene + " --json " + scene);
  EXPECT_EQ(same.code, 2) << same.out;
  EXPECT_NE(same.out.find(scene + " is the input " + scene + ": refusing to overwrite it"),
            std::string::npos)
      << same.out;
  EXPECT_EQ(fs::file_size(scene), before);
  EXPECT_EQ(Pptrack("detect " + scene + " --image " + scene).code, 2);
  fs::create_directories(Path("seq"));
  fs::copy_file(scene, Path("seq/a.pcd"));
  EXPECT_EQ(Pptrack("detect " + Path("seq") + " --json " + Path("seq/b.pcd")).code, 2);

  const pid_t pid =
      SpawnPptrack("track sim:follow --classifier none --out " + Path("busy"), Path("busy.log"));
  WaitForLines(Path("busy/tracks.jsonl"), 3);
  const RunResult second =
      Pptrack("track 'sim:normal?frames=5' --classifier none --out " + Path("busy"));
  EXPECT_EQ(second.code, 1) << second.out;
  EXPECT_NE(second.out.find(Path("busy") + ": in use by another pptrack run (pid " +
                            std::to_string(pid) + ")"),
            std::string::npos)
      << second.out;
  kill(pid, SIGINT);
  EXPECT_EQ(ExitCode(pid), 130);
  for (const auto& l : Lines(Path("busy/tracks.jsonl")))
    ASSERT_FALSE(nlohmann::json::parse(l, nullptr, false).is_discarded());
  EXPECT_EQ(Pptrack("track 'sim:normal?frames=5' --classifier none --out " + Path("busy")).code, 0)
      << "free again once the first run ended";
}

// Inputs that used to end the process with an uncaught exception (exit 134) or a huge
// allocation: each is one line naming the problem and a non-zero exit.
TEST_F(CliTest, WhatUsedToAbortIsAClearError) {
  const std::string scene = Scene();
  std::ofstream(Path("afile")) << "x";
  fs::create_directories(Path("adir"));
  std::ofstream(Path("typed.yaml")) << "tracker:\n  particles: 1.5\n";
  std::ofstream(Path("nan.yaml")) << "tracker:\n  particles: .nan\n";
  std::ofstream(Path("twice.yaml")) << "tracker:\n  particles: 100\ntracker:\n  particles: 200\n";
  // A map whose header claims a resolution of 1e-7 m, and tracks.jsonl with wrong types.
  ASSERT_EQ(Pptrack("track 'sim:normal?frames=10' --classifier none --map --out " + Path("m")).code,
            0);
  {
    std::ifstream in(Path("m/map.bt"), std::ios::binary);
    std::stringstream all;
    all << in.rdbuf();
    std::string bt = all.str();
    const auto at = bt.find("\nres ");
    ASSERT_NE(at, std::string::npos);
    bt.replace(at, bt.find('\n', at + 1) - at, "\nres 1e-7");
    std::ofstream(Path("tiny.bt"), std::ios::binary) << bt;
  }
  for (const char* bad : {"null", "\"abc\""}) {
    const std::string dir = Path(std::string("r") + (bad[0] == 'n' ? "null" : "text"));
    fs::create_directories(dir);
    std::ofstream(dir + "/tracks.jsonl")
        << "{\"frame\":0,\"t\":0.0,\"tracks\":[]}\n{\"frame\":1,\"t\":" << bad
        << ",\"tracks\":[]}\n";
  }
  struct Case {
    std::string args;
    int code;
    std::string message;
  };
  const std::vector<Case> cases = {
      {"detect " + scene + " --json " + Path("afile/d.jsonl"), 1,
       Path("afile") + ": cannot create the folder (" + Path("afile") + " is a file)"},
      {"detect " + scene + " --image " + Path("afile/x.png"), 1, "is a file)"},
      {"sample " + Path("afile/x.pcd"), 1, "cannot create the folder"},
      {"sample " + Path("adir"), 1, Path("adir") + ": cannot write (it is a folder)"},
      {"track 'sim:normal?frames=3' --config " + Path("adir") + " --out " + Path("o"), 2,
       "the config file '" + Path("adir") + "' is a folder"},
      {"fixedcam /usr/share/doc/opencv-doc/examples/data/vtest.avi --calib " + Path("adir"), 1,
       Path("adir") + ": is a folder, not a calibration file"},
      {"plan --map " + Path("tiny.bt") + " --from 0,0 --to 1,0", 2,
       "map resolution 1e-07 m is out of range (0.001 to 10 m)"},
      {"report " + Path("rnull"), 1,
       Path("rnull") + "/tracks.jsonl:2: \"t\" is null, not a number"},
      {"report " + Path("rtext"), 1, "tracks.jsonl:2: \"t\" is string, not a number"},
      {"track 'sim:normal?frames=3' --particles 1000000000 --out " + Path("o"), 2,
       "2 <= tracker particles <= 100000"},
      {"detect " + scene + " --ground-iterations 2000000000", 2,
       "1 <= ground ransac_iterations <= 100000"},
      // Config values named with their file and line; a section or key given twice.
      {"track 'sim:normal?frames=3' --config " + Path("typed.yaml") + " --out " + Path("o"), 2,
       Path("typed.yaml") + ":2: 'particles': expected a whole number, got '1.5'"},
      {"track 'sim:normal?frames=3' --config " + Path("nan.yaml") + " --out " + Path("o"), 2,
       Path("nan.yaml") + ":2: 'particles'"},
      {"track 'sim:normal?frames=3' --config " + Path("twice.yaml") + " --out " + Path("o"), 2,
       Path("twice.yaml") + ":3: 'tracker' given twice (also at line 1)"},
      // What was accepted silently.
      {"detect " + scene + " --voxel 5", 2,
       "--voxel 5: Violated constraint: cluster min_points >= 1, a setting the voxel size derives"},
      {"track --fps 0 " + scene + " --out " + Path("o"), 2, "--fps: must be > 0"},
      {"track 'sim:normal?frames=3&size=0x0' --out " + Path("o"), 1,
       "size 0x0: width and height must be 16 to 4096 pixels"},
      {"detect " + scene + " --svm x.yaml --classifier opencv", 2,
       "--svm is PCL's classifier: with --classifier opencv it would go unused"},
      {"detect " + scene + " --hog-stride 12", 2,
       "hog stride_px a multiple of 8 with the pptrack classifier"},
      {"detect " + scene + " --no-such-flag", 2, "The following argument was not expected"},
  };
  for (const Case& c : cases) {
    const RunResult r = Pptrack(c.args);
    EXPECT_EQ(r.code, c.code) << c.args << "\n" << r.out;
    EXPECT_NE(r.out.find(c.message), std::string::npos) << c.args << "\n" << r.out;
    EXPECT_EQ(r.out.find("terminate called"), std::string::npos) << c.args;
  }
}

// Frames that fail say why; a frame that failed books its time under detection, not tracking;
// an --image for frames that all failed says none was written.
TEST_F(CliTest, FailedFramesSayWhyAndClaimNoImage) {
  fs::create_directories(Path("bad"));
  const std::string tiny =
      "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 3\nHEIGHT 1\n"
      "POINTS 3\nDATA ascii\n0 0 1\n0 0.1 1\n0.1 0 1\n";  // valid, but no floor in it
  for (const char* n : {"a.pcd", "b.pcd", "c.pcd"}) std::ofstream(Path("bad/") + n) << tiny;
  const RunResult t = Pptrack("track " + Path("bad") + " --out " + Path("t"));
  EXPECT_EQ(t.code, 1) << t.out;
  EXPECT_NE(t.out.find("3 frames, 3 failed"), std::string::npos) << t.out;
  EXPECT_NE(t.out.find("first failure(s):\n  no ground plane found"), std::string::npos) << t.out;
  for (const auto& line : Lines(Path("t/tracks.jsonl"))) {
    const auto j = nlohmann::json::parse(line);
    ASSERT_TRUE(j.contains("error")) << line;
    EXPECT_GT(j["ms"]["detection"].get<double>(), 0.0) << line;
  }
  const RunResult d = Pptrack("detect " + Path("bad/a.pcd") + " --image " + Path("x.png"));
  EXPECT_EQ(d.code, 1) << d.out;
  EXPECT_NE(d.out.find("no image written (no frame was detected)"), std::string::npos) << d.out;
  EXPECT_EQ(d.out.find("image(s) at"), std::string::npos) << d.out;
  EXPECT_FALSE(fs::exists(Path("x.png")));
}

// A live input that stops delivering (fault injection: the simulator hangs at frame 12) ends
// the run after --stall-timeout with everything up to there written, instead of waiting.
TEST_F(CliTest, AStalledInputEndsTheRunWithItsResultsWritten) {
  const std::string out = Path("stall");
  const RunResult r = Pptrack(
      "track 'sim:normal?frames=30&stall=12' --classifier none "
      "--stall-timeout 0.5 --map --out " +
      out);
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_NE(r.out.find("no frame from sim:normal for 0.5 s (the stream stalled)"),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("the input stalled after 12 frames"), std::string::npos) << r.out;
  const auto lines = Lines(out + "/tracks.jsonl");
  ASSERT_EQ(lines.size(), 13u);  // 12 frames and the error record
  EXPECT_NE(lines.back().find("stalled"), std::string::npos) << lines.back();
  EXPECT_EQ(Lines(out + "/commands.jsonl").size(), 12u);
  for (const char* f : {"similarity.png", "map.png", "map.bt", "config.yaml"})
    EXPECT_TRUE(fs::exists(out + "/" + f)) << f;
  EXPECT_EQ(Pptrack("track 'sim:normal?frames=3' --stall-timeout -1 --out " + out).code, 2);
}

// A short soak (the README's figures come from `bench soak` at 10 000 frames): the number of live
// tracks stays bounded by the people present, and memory does not grow once the run is going.
TEST_F(CliTest, ASoakRunKeepsTracksAndMemoryBounded) {
  const std::string out = Path("soak");
  const RunResult r = Pptrack("bench soak --frames 300 --every 50 --out " + out);
  ASSERT_EQ(r.code, 0) << r.out;
  const auto rows = Lines(out + "/soak.csv");
  ASSERT_EQ(rows.size(), 7u);  // the header and a sample every 50 frames
  double rss_first = 0, rss_last = 0;
  for (std::size_t i = 1; i < rows.size(); ++i) {
    int frame = 0, live = 0, confirmed = 0, present = 0, in_view = 0;
    double t = 0, rss = 0, ms = 0;
    ASSERT_EQ(std::sscanf(rows[i].c_str(), "%d,%lf,%lf,%d,%d,%d,%d,%lf", &frame, &t, &rss, &live,
                          &confirmed, &present, &in_view, &ms),
              8)
        << rows[i];
    EXPECT_EQ(frame, int(50 * i));
    EXPECT_EQ(present, 6);
    EXPECT_LE(live, present + 4) << "frame " << frame;
    EXPECT_LE(confirmed, present) << "frame " << frame;
    if (i == 2) rss_first = rss;
    rss_last = rss;
  }
#if defined(__SANITIZE_ADDRESS__)
  const double max_growth_mb = 200.0;  // ASan's quarantine holds up to 256 MB of freed memory
#else
  const double max_growth_mb = 10.0;
#endif
  EXPECT_LT(rss_last - rss_first, max_growth_mb) << "resident memory grew from frame 100 to 300";
  EXPECT_EQ(Lines(out + "/tracks.jsonl").size(), 300u);
  EXPECT_NE(r.out.find("live tracks at most"), std::string::npos) << r.out;
}

// --realtime plays a recording back at its stamps' pace; without it, as fast as it can.
TEST_F(CliTest, RealtimePlaysARecordingAtItsRecordedSpeed) {
  const std::string scene = Scene();
  fs::create_directories(dir_ / "rt");
  for (const char* n : {"a.pcd", "b.pcd", "c.pcd"}) fs::copy_file(scene, dir_ / "rt" / n);
  const auto timed = [&](const std::string& flags) {
    const auto t0 = std::chrono::steady_clock::now();
    const RunResult r = Pptrack("track " + Path("rt") + " --classifier none --fps 0.5 " + flags +
                                " --out " + Path("rt_out"));
    EXPECT_EQ(r.code, 0) << r.out;
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  };
  // Stamps 0, 2, 4 s: at least 4 s. Only a lower bound: a loaded machine may take longer with
  // or without --realtime (the loop's own pacing is tested in run_test).
  EXPECT_GE(timed("--realtime"), 4.0);
}

// A progress line (rate, ETA) on a terminal; none in a log.
TEST_F(CliTest, ProgressIsShownOnATerminalOnly) {
  const std::string run = std::string(PPTRACK_BIN) +
                          " track 'sim:normal?frames=90' --classifier none --out " + Path("pr");
  const RunResult logged = Pptrack(run.substr(std::string(PPTRACK_BIN).size() + 1));
  EXPECT_EQ(logged.code, 0) << logged.out;
  EXPECT_EQ(logged.out.find('\r'), std::string::npos) << "a progress line in a log";
  if (std::system("command -v script > /dev/null 2>&1") != 0)
    GTEST_SKIP() << "util-linux `script` (a pseudo-terminal) is not installed";
  FILE* pipe = popen(("script -qec \"" + run + "\" /dev/null 2>&1").c_str(), "r");
  std::string out;
  char buf[4096];
  while (std::size_t n = fread(buf, 1, sizeof(buf), pipe)) out.append(buf, n);
  EXPECT_EQ(pclose(pipe), 0) << out;
  EXPECT_NE(out.find("of 90, "), std::string::npos) << out;
  EXPECT_NE(out.find(" frames/s, ETA "), std::string::npos) << out;
}

// --video: every frame, at the input's size, the target's box drawn in magenta.
TEST_F(CliTest, TrackWritesAnAnnotatedVideo) {
  const std::string video = Path("run.mp4");
  const RunResult r =
      Pptrack("track 'sim:normal?frames=45' --video " + video + " --out " + Path("v"));
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("run.mp4 (45 frames)"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(Path("run.partial.mp4")));
  cv::VideoCapture in(video);
  ASSERT_TRUE(in.isOpened());
  int frames = 0, magenta_last = 0;
  for (cv::Mat f; in.read(f); ++frames) {
    ASSERT_EQ(f.cols, 640);
    ASSERT_EQ(f.rows, 480);
    magenta_last = 0;
    for (int v = 0; v < f.rows; ++v)
      for (int u = 0; u < f.cols; ++u) {
        const cv::Vec3b& p = f.at<cv::Vec3b>(v, u);  // B, G, R
        magenta_last += p[0] > 180 && p[2] > 180 && p[1] < 90;
      }
  }
  EXPECT_EQ(frames, 45);
  EXPECT_GT(magenta_last, 300) << "the target's box in the last frame";
  EXPECT_EQ(
      Pptrack("track 'sim:normal?frames=2' --video " + Path("v.gif") + " --out " + Path("v")).code,
      2);
}

// Debian's chromium, or empty when it is not installed (scripts/test installs it).
std::string Chromium() {
  for (const char* c : {"/usr/bin/chromium", "/usr/bin/chromium-browser"})
    if (fs::exists(c)) return c;
  return {};
}

TEST_F(CliTest, TrackKeepsAFewAnnotatedFramesSpreadOverTheRun) {
  const RunResult r =
      Pptrack("track 'sim:normal?frames=90' --snapshots 3 --no-progress --out " + Path("s"));
  ASSERT_EQ(r.code, 0) << r.out;
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(Path("s/frames")))
    names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  // Every 15th frame, thinned to every 30th when a fourth one came.
  EXPECT_EQ(names,
            (std::vector<std::string>{"frame_000000.jpg", "frame_000030.jpg", "frame_000060.jpg"}));
  const cv::Mat f = cv::imread(Path("s/frames/frame_000060.jpg"));
  ASSERT_EQ(f.cols, 640);
  // A second run into the same directory leaves none of the first run's frames.
  ASSERT_EQ(Pptrack("track 'sim:normal?frames=20' --no-progress --out " + Path("s")).code, 0);
  int left = 0;
  for (const auto& e : fs::directory_iterator(Path("s/frames")))
    left += e.path().filename() == "frame_000030.jpg" || e.path().filename() == "frame_000060.jpg";
  EXPECT_EQ(left, 0);
}

TEST_F(CliTest, ReportIsOneSelfContainedPageThatRendersInChromium) {
  const std::string run = Path("run");
  RunResult r = Pptrack("track 'sim:normal?frames=90' --map --no-progress --out " + run);
  ASSERT_EQ(r.code, 0) << r.out;
  r = Pptrack("report " + run);
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("90 frames (0 failed)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("MOTA"), std::string::npos) << r.out;
  const std::string html = Path("run/report.html");
  std::ifstream in(html);
  const std::string page((std::istreambuf_iterator<char>(in)), {});
  // Similarity plot, map and six frames, every one embedded; nothing fetched from elsewhere.
  int embedded = 0;
  for (std::size_t k = 0; (k = page.find("src=\"data:image/", k)) != std::string::npos; ++k)
    ++embedded;
  EXPECT_EQ(embedded, 8);
  EXPECT_EQ(page.find("src=\"http"), std::string::npos);
  EXPECT_EQ(page.find("href=\"http"), std::string::npos);
  for (const char* section : {"id=\"summary\"", "id=\"evaluation\"", "id=\"timings\"",
                              "id=\"plots\"", "id=\"frames\"", "<svg", "sim:normal?frames=90"})
    EXPECT_NE(page.find(section), std::string::npos) << section;

  const std::string chromium = Chromium();
  if (chromium.empty())
    GTEST_SKIP() << "Debian chromium is not installed (scripts/test installs it)";
  const std::string flags =
      " --headless --no-sandbox --disable-gpu --no-first-run --disable-background-networking "
      "--user-data-dir=" +
      Path("chromium-profile") + " ";
  const std::string url = "file://" + fs::absolute(html).string();
  // The page's own script counts the images the browser decoded after loading.
  const RunResult dom =
      Shell("timeout 120 " + chromium + flags + "--dump-dom " + url + " 2>/dev/null");
  ASSERT_EQ(dom.code, 0);
  EXPECT_NE(dom.out.find("data-images=\"8\" data-images-loaded=\"8\""), std::string::npos)
      << dom.out.substr(0, 400);
  const std::string shot = Path("report.png");
  ASSERT_EQ(
      std::system(("timeout 120 " + chromium + flags +
                   "--window-size=1400,1800 --screenshot=" + shot + " " + url + " >/dev/null 2>&1")
                      .c_str()),
      0);
  const cv::Mat img = cv::imread(shot);
  ASSERT_EQ(img.cols, 1400);
  ASSERT_EQ(img.rows, 1800);
  // Rendered, with its images: the trajectory and the frames' target boxes are magenta, the map's
  // unknown cells grey (170).
  int magenta = 0, grey = 0;
  for (int v = 0; v < img.rows; ++v)
    for (int u = 0; u < img.cols; ++u) {
      const cv::Vec3b& p = img.at<cv::Vec3b>(v, u);
      magenta += p[0] > 170 && p[2] > 170 && p[1] < 90;
      grey += std::abs(p[0] - 170) < 6 && std::abs(p[1] - 170) < 6 && std::abs(p[2] - 170) < 6;
    }
  EXPECT_GT(magenta, 1500);
  EXPECT_GT(grey, 5000);
}

TEST_F(CliTest, ReportNamesWhatIsMissingAndSkipsAnUnfinishedLine) {
  RunResult r = Pptrack("report " + Path("nothing-here"));
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.out.find("nothing-here: no such directory"), std::string::npos) << r.out;
  fs::create_directories(Path("empty"));
  r = Pptrack("report " + Path("empty"));
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.out.find("tracks.jsonl: cannot be read"), std::string::npos) << r.out;
  { std::ofstream(Path("empty/tracks.jsonl")) << "\n"; }
  r = Pptrack("report " + Path("empty"));
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.out.find("no frame in it"), std::string::npos) << r.out;
  // A run stopped mid-line, without its summary files: the page is made of what is there.
  ASSERT_EQ(
      Pptrack("track 'sim:normal?frames=20' --snapshots 0 --no-progress --out " + Path("cut")).code,
      0);
  fs::remove(Path("cut/similarity.png"));
  { std::ofstream(Path("cut/tracks.jsonl"), std::ios::app) << "{\"frame\":20,\"t\":0.6"; }
  r = Pptrack("report " + Path("cut") + " --out " + Path("cut.html"));
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("20 frames (0 failed)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("without similarity.png"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("1 line(s) of tracks.jsonl are not a frame"), std::string::npos) << r.out;
  EXPECT_TRUE(fs::exists(Path("cut.html")));
}

TEST_F(CliTest, LiveInputReportsDroppedFramesAndLatencyAndNoDeviceIsOneLine) {
  RunResult r = Pptrack("track 'sim:normal?frames=60' --live --no-progress --out " + Path("l"));
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("live input: "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("latency sensor to result: median "), std::string::npos) << r.out;
  std::ifstream in(Path("l/tracks.jsonl"));
  int lines = 0, with_latency = 0;
  for (std::string line; std::getline(in, line); ++lines) {
    const auto j = nlohmann::json::parse(line);
    with_latency +=
        j.contains("latency_ms") && j["latency_ms"].get<double>() >= 0 && j.contains("dropped");
  }
  EXPECT_GT(lines, 30);
  EXPECT_EQ(with_latency, lines);
  r = Pptrack("report " + Path("l"));
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("live: latency median "), std::string::npos) << r.out;
  EXPECT_EQ(Pptrack("track sim:normal --live --realtime --out " + Path("l2")).code, 2);
  r = Pptrack("track openni2 --out " + Path("o"));
  if (r.code == 0) GTEST_SKIP() << "an OpenNI2 device is connected";
  EXPECT_EQ(r.code, 1);
  EXPECT_EQ(CountLines(r.out, "no OpenNI2 device found"), 1) << r.out;
  EXPECT_FALSE(fs::exists(Path("o/tracks.jsonl"))) << "nothing written without input";
}

TEST_F(CliTest, ViewShowsTheCloudAndTheTargetsBoxUnderXvfb) {
  // Without a display: one line, exit 2, before any output is written.
  const RunResult r = Pptrack("track 'sim:normal?frames=5' --view --out " + Path("nd"));
  if (std::getenv("DISPLAY") == nullptr) {
    EXPECT_EQ(r.code, 2);
    EXPECT_NE(r.out.find("--view needs a display (DISPLAY is not set"), std::string::npos) << r.out;
    EXPECT_FALSE(fs::exists(Path("nd/tracks.jsonl")));
  }
  if (!fs::exists("/usr/bin/xvfb-run"))
    GTEST_SKIP() << "Debian xvfb is not installed (scripts/test installs it)";
  const std::string shot = Path("view.png");
  const RunResult run =
      Shell("xvfb-run -a -s '-screen 0 1280x1024x24' " + std::string(PPTRACK_BIN) +
            " track 'sim:normal?frames=20' --view-shot " + shot + " --no-progress --out " +
            Path("v") + " 2>&1");
  ASSERT_EQ(run.code, 0) << run.out;
  const cv::Mat img = cv::imread(shot);
  ASSERT_EQ(img.cols, 960) << run.out;
  ASSERT_EQ(img.rows, 720);
  // The corridor's cloud in its colours fills the view; the target's box is magenta.
  int magenta = 0, lit = 0;
  for (int v = 0; v < img.rows; ++v)
    for (int u = 0; u < img.cols; ++u) {
      const cv::Vec3b& p = img.at<cv::Vec3b>(v, u);
      magenta += p[0] > 200 && p[2] > 200 && p[1] < 60;
      lit += p[0] + p[1] + p[2] > 150;
    }
  EXPECT_GT(magenta, 300);
  EXPECT_GT(lit, img.total() / 3);
}

TEST_F(CliTest, ClusteringBenchSweepsASettingAndRefusesBadArguments) {
  // The measurement is tested in-process (bench_test, ClusteringMeasure); here: the flags.
  // pptrack's HOG with OpenCV's built-in SVM: PCL's, the default, is in the data folder, which a
  // checkout without ../shared/data does not have.
  const RunResult r = Pptrack(
      "bench clustering --crowds 1 --sizes 320x240 --repeats 1 --no-pcl --classifier pptrack "
      "--sweep voxel=0.06,0.09 --out " +
      Path("s"));
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_EQ(CountLines(r.out, "voxel=0.0"), 2) << r.out;
  EXPECT_TRUE(fs::exists(Path("s/clustering.csv")));
  EXPECT_EQ(Pptrack("bench clustering --sweep colour=1 --out " + Path("x")).code, 2);
  EXPECT_EQ(Pptrack("bench clustering --crowds 1,zero --out " + Path("x")).code, 1);
}

TEST_F(CliTest, TrackAndEvalRejectBadInput) {
  const std::string scene = Scene();
  fs::create_directories(dir_ / "seq");
  for (const char* n : {"a.pcd", "b.pcd", "c.pcd"}) fs::copy_file(scene, dir_ / "seq" / n);
  std::ofstream(Path("short.txt")) << "0 0 0 1 0 0 0 1\n0.1 0 0 1 0 0 0 1\n";
  RunResult r =
      Pptrack("track " + Path("seq") + " --poses " + Path("short.txt") + " --out " + Path("o"));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("has 2 poses, the input has 3 frames"), std::string::npos) << r.out;
  std::ofstream(Path("back.txt")) << "0 0 0 1 0 0 0 1\n0.2 0 0 1 0 0 0 1\n0.1 0 0 1 0 0 0 1\n";
  r = Pptrack("track " + Path("seq") + " --poses " + Path("back.txt") + " --out " + Path("o"));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("timestamps are not increasing at entry 3"), std::string::npos) << r.out;
  // A corrupt frame in a directory: the others are tracked, exit 1, and its reason is printed
  // after the closing line.
  std::ofstream(dir_ / "seq" / "b.pcd", std::ios::trunc) << "not a pcd\n";
  r = Pptrack("track " + Path("seq") + " --classifier none --out " + Path("o"));
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_NE(r.out.find("3 frames, 1 failed"), std::string::npos) << r.out;
  const std::size_t first = r.out.find("first failure(s):\n  ");
  ASSERT_NE(first, std::string::npos) << r.out;
  EXPECT_NE(r.out.find("b.pcd", first), std::string::npos) << r.out;
  r = Pptrack("track 'sim:normal?frames=5' --classifier none --target 42 --out " + Path("o"));
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.out.find("--target 42: no track 42 was ever created"), std::string::npos) << r.out;
  std::ofstream(Path("gt.csv")) << "frame,t,id,x,y,height,visible,u,v,w,h\n0,0,0,1,zz,1.7,1,,,,\n";
  std::ofstream(Path("tr.csv")) << "frame,id,x,y,is_target\n";
  r = Pptrack("eval --gt " + Path("gt.csv") + " --tracks " + Path("tr.csv"));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("gt.csv:2: malformed row"), std::string::npos) << r.out;
}

TEST_F(CliTest, TrackWithMapDrivesTheSimulatedRobotAndPlanUsesItsMap) {
  const RunResult r = Pptrack("track 'sim:follow?frames=90' --map --out " + Path("m"));
  ASSERT_EQ(r.code, 0) << r.out;
  for (const char* f : {"map.bt", "map.png", "commands.jsonl"})
    EXPECT_TRUE(fs::exists(dir_ / "m" / f)) << f;
  std::ifstream in(Path("m/commands.jsonl"));
  std::stringstream all;
  all << in.rdbuf();
  EXPECT_EQ(CountLines(all.str(), "\"mode\":"), 90);
  EXPECT_GT(CountLines(all.str(), "\"mode\":\"follow\""), 30) << "it follows the target";
  // The robot moved: the last pose is not where it started (0.5, 0).
  const std::string last = all.str().substr(all.str().rfind("\"robot\":["));
  EXPECT_EQ(last.find("\"robot\":[0.5,0.0"), std::string::npos) << last.substr(0, 40);

  // The free floor between the robot's start and the target's is a plan.
  RunResult p = Pptrack("plan --map " + Path("m/map.bt") + " --from 0.8,0 --to 2.5,0");
  ASSERT_EQ(p.code, 0) << p.out;
  EXPECT_NE(p.out.find("BFS path"), std::string::npos) << p.out;
  p = Pptrack("plan --map " + Path("m/map.bt") + " --from 0.8,0 --to 40,0");
  EXPECT_EQ(p.code, 1);
  EXPECT_NE(p.out.find("outside the map"), std::string::npos) << p.out;
  p = Pptrack("plan --map " + Path("m/map.bt") + " --from 0.8 --to 2,0");
  EXPECT_EQ(p.code, 2);
  EXPECT_NE(p.out.find("--from and --to take x,y"), std::string::npos) << p.out;
  p = Pptrack("plan --map " + Path("nothing.bt") + " --from 0,0 --to 2,0");
  EXPECT_EQ(p.code, 2);
  EXPECT_NE(p.out.find("cannot open the map"), std::string::npos) << p.out;
  p = Pptrack("track 'sim:follow?frames=3' --map --map-every 0 --out " + Path("bad"));
  EXPECT_EQ(p.code, 2);
  EXPECT_NE(p.out.find("map_every"), std::string::npos) << p.out;
}

TEST_F(CliTest, ABadThreadCountIsAUsageError) {
  // One thread against two is tested in-process (bench_test, RunTracking).
  EXPECT_EQ(Pptrack("track 'sim:follow?frames=5' --map --threads 0 --out " + Path("bad")).code, 2);
}

TEST_F(CliTest, ThermalSynthTrackAndEvalAndTheirBadInputs) {
  RunResult r = Pptrack("thermal synth s2 --out " + Path("s2"));
  ASSERT_EQ(r.code, 0) << r.out;
  ASSERT_TRUE(fs::exists(dir_ / "s2" / "img" / "00000120.png"));
  r = Pptrack("thermal track " + Path("s2") + " --out " + Path("t"));
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("120 frames, multi-feature tracker, locked on at frame 1 (1 lock-ons), "
                       "tracked in 120, lost in 0"),
            std::string::npos)
      << r.out;
  EXPECT_EQ(CountLines(FileText(Path("t/boxes.csv")), ","), 121);
  EXPECT_EQ(cv::imread(Path("t/strip.png")).cols, 8 * 320);
  r = Pptrack("thermal eval " + Path("s2"));
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("MAE"), std::string::npos) << r.out;
  // --thesis: the thesis's tracker, other boxes than the default's
  ASSERT_EQ(Pptrack("thermal track " + Path("s2") + " --thesis --out " + Path("th")).code, 0);
  EXPECT_NE(FileText(Path("th/boxes.csv")), FileText(Path("t/boxes.csv")));
  // The tracker follows the walking person through the drift: in the last frame the centre of
  // its box lies in the truth's box
  const std::string boxes = FileText(Path("t/boxes.csv"));
  const std::string last = boxes.substr(boxes.rfind("\n120,") + 1);
  float x = 0, y = 0, w = 0, h = 0;
  ASSERT_EQ(std::sscanf(last.c_str(), "120,%f,%f,%f,%f", &x, &y, &w, &h), 4) << last;
  const std::string gt = FileText(Path("s2/groundtruth_rect.txt"));
  float gx = 0, gy = 0, gw = 0, gh = 0;
  ASSERT_EQ(std::sscanf(gt.c_str() + gt.rfind('\n', gt.size() - 2) + 1, "%f,%f,%f,%f", &gx, &gy,
                        &gw, &gh),
            4);
  EXPECT_GT(x + w / 2, gx);
  EXPECT_LT(x + w / 2, gx + gw);
  EXPECT_GT(y + h / 2, gy);
  EXPECT_LT(y + h / 2, gy + gh);

  // Bad inputs: each a clear line and a non-zero exit, nothing crashes.
  auto fails = [&](const std::string& cmd, const std::string& message, int code) {
    const RunResult b = Pptrack(cmd);
    EXPECT_EQ(b.code, code) << cmd << "\n" << b.out;
    EXPECT_NE(b.out.find(message), std::string::npos) << cmd << "\n" << b.out;
  };
  fails("thermal track " + Path("s2") + " --init 900,10,20,40 --out " + Path("x"),
        "not (at least half) inside the 320x240 image", 1);
  fails("thermal track " + Path("s2") + " --init 1,2,3 --out " + Path("x"), "--init takes x,y,w,h",
        2);
  fs::copy(dir_ / "s2", dir_ / "short", fs::copy_options::recursive);
  // NaN rows (the target not visible) and a closing blank line, as real sets write them: the
  // frames without the target are not scored; the trackers need it in the first frame.
  {
    std::istringstream in(FileText(Path("s2/groundtruth_rect.txt")));
    std::string rows;
    int k = 0;
    for (std::string line; std::getline(in, line);)
      rows += (++k >= 50 && k < 60 ? std::string("NaN,NaN,NaN,NaN") : line) + "\n";
    std::ofstream(dir_ / "short" / "groundtruth_rect.txt") << rows << "\n";
    const RunResult nan = Pptrack("thermal eval " + Path("short"));
    EXPECT_EQ(nan.code, 0) << nan.out;
    EXPECT_NE(nan.out.find("MAE"), std::string::npos) << nan.out;
    std::ofstream(dir_ / "short" / "groundtruth_rect.txt") << "NaN,NaN,NaN,NaN\n"
                                                           << rows.substr(rows.find('\n') + 1);
    fails("thermal track " + Path("short") + " --out " + Path("x"),
          "the target is not visible in the first frame", 2);
  }
  { std::ofstream(dir_ / "short" / "groundtruth_rect.txt") << "1,2,3,4\n5,6,7\n"; }
  fails("thermal track " + Path("short") + " --out " + Path("x"),
        "groundtruth_rect.txt:2: expected x,y,w,h", 1);
  { std::ofstream(dir_ / "short" / "groundtruth_rect.txt") << "1,2,3,4\n"; }
  fails("thermal eval " + Path("short"), "1 boxes for 120 frames", 1);
  fs::remove(dir_ / "short" / "groundtruth_rect.txt");
  fails("thermal track " + Path("short") + " --out " + Path("x"), "give the target's first box", 2);
  fails("thermal eval " + Path("short"), "no groundtruth_rect.txt", 1);
  cv::imwrite((dir_ / "short" / "img" / "00000010.png").string(), cv::Mat(100, 100, CV_8UC1));
  fails("thermal track " + Path("short") + " --init 50,100,14,60 --out " + Path("x"),
        "00000010.png: 100x100, but the sequence's first frame is 320x240", 1);
  { std::ofstream(dir_ / "short" / "img" / "00000010.png") << "not a png"; }
  fails("thermal track " + Path("short") + " --init 50,100,14,60 --out " + Path("x"),
        "00000010.png: cannot read the image", 1);
  fails("thermal track " + Path("nothing") + " --out " + Path("x"),
        "neither a directory of images nor a video file", 1);
  fails("thermal synth s9 --out " + Path("x"), "s1, s2, s3 or lockon", 2);
  fails("thermal track " + Path("s2") + " --grey-bits 12 --out " + Path("x"), "grey_bits", 2);
  fails("thermal track " + Path("s2") + " --parts 0 --out " + Path("x"), "parts", 2);
  fails("thermal track " + Path("s2") + " --lock-on pose --out " + Path("x"), "needs --poses", 2);
  fails("thermal track " + Path("s2") + " --lock-on best --out " + Path("x"), "first or pose", 2);
  fails("thermal track " + Path("s2") + " --lock-on first --init 1,2,3,4 --out " + Path("x"),
        "exclude each other", 2);

  // A video file: the same frames through cv::VideoCapture (MJPEG in AVI, lossy but close).
  {
    cv::VideoWriter video(Path("s2.avi"), cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 10,
                          cv::Size(320, 240), false);
    ASSERT_TRUE(video.isOpened());
    for (int i = 1; i <= 30; ++i) {
      char name[32];
      std::snprintf(name, sizeof(name), "%08d.png", i);
      video << cv::imread((dir_ / "s2" / "img" / name).string(), cv::IMREAD_GRAYSCALE);
    }
  }
  const std::string gt_first = gt.substr(0, gt.find('\n'));
  r = Pptrack("thermal track " + Path("s2.avi") + " --init " + gt_first + " --out " + Path("v"));
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("30 frames, multi-feature tracker, locked on at frame 1 (1 lock-ons), "
                       "tracked in 30, lost in 0"),
            std::string::npos)
      << r.out;
  { std::ofstream(Path("bad.avi")) << "not a video"; }
  fails("thermal track " + Path("bad.avi") + " --init 1,2,30,40 --out " + Path("x"),
        "not a video OpenCV can open", 1);
}

TEST_F(CliTest, ThermalPosesAndDetectionAndTheirBadInputs) {
  RunResult r = Pptrack("thermal synth-poses --out " + Path("train"));
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_EQ(std::distance(fs::directory_iterator(dir_ / "train" / "T"), fs::directory_iterator()),
            25);
  ASSERT_EQ(Pptrack("thermal synth-poses --arms-down --seed 2 --out " + Path("test")).code, 0);
  r = Pptrack("thermal train-poses " + Path("train") + " --test " + Path("test") + " --out " +
              Path("poses.yml"));
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("3 classes from 75 silhouettes"), std::string::npos) << r.out;
  // Each test row: its own pose named in at least 23 of 25; arms down mostly rejected.
  for (const char* pose : {"T ", "Y ", "left_arm_raised ", "arms_down "}) {
    const std::size_t at = r.out.find(std::string("\n") + pose);
    ASSERT_NE(at, std::string::npos) << pose << r.out;
    std::istringstream row(r.out.substr(at + 1 + std::string(pose).size()));
    double d[3];
    int n = 0, named = 0, rejected = 0;
    row >> d[0] >> d[1] >> d[2] >> n >> named >> rejected;
    EXPECT_EQ(n, 25) << pose;
    if (std::string(pose) == "arms_down ") {
      EXPECT_GE(rejected, 20) << r.out;
    } else {
      EXPECT_GE(named, 23) << pose << r.out;
    }
  }
  EXPECT_TRUE(fs::exists(dir_ / "poses.yml"));

  // Fig. 3's flow: the person showing "T" is locked on to and tracked.
  ASSERT_EQ(Pptrack("thermal synth lockon --frames 30 --out " + Path("lk")).code, 0);
  r = Pptrack("thermal track " + Path("lk") + " --lock-on pose --poses " + Path("poses.yml") +
              " --pose T --out " + Path("lkt"));
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("locked on at frame 1 (1 lock-ons), tracked in 30, lost in 0"),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("IoU >= 0.5 in 30 of 30"), std::string::npos) << r.out;
  r = Pptrack("thermal track " + Path("lk") + " --lock-on pose --poses " + Path("poses.yml") +
              " --pose X --out " + Path("lkt"));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("has no pose 'X'"), std::string::npos) << r.out;

  ASSERT_EQ(Pptrack("thermal synth s3 --frames 3 --out " + Path("s3")).code, 0);
  r = Pptrack("thermal detect " + Path("s3") + "/img --detector warm --out " + Path("det"));
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("not scored"), std::string::npos) << r.out;
  // Two people apart in frames 1 and 3; in frame 2 they cross (one region or two).
  EXPECT_GE(CountLines(FileText(Path("det/detections.csv")), ",warm,"), 5);
  // The sequence's own ground truth marks the target only: its recall, no precision.
  r = Pptrack("thermal detect " + Path("s3") + " --detector warm --out " + Path("det2"));
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("the target in 3 frames of its ground truth"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("warm              -"), std::string::npos) << r.out;

  auto fails = [&](const std::string& cmd, const std::string& message, int code) {
    const RunResult b = Pptrack(cmd);
    EXPECT_EQ(b.code, code) << cmd << "\n" << b.out;
    EXPECT_NE(b.out.find(message), std::string::npos) << cmd << "\n" << b.out;
  };
  fails("thermal train-poses " + Path("none"), "not a directory", 1);
  fs::create_directories(dir_ / "few" / "T");
  for (int i = 0; i < 3; ++i)
    fs::copy_file(dir_ / "train" / "T" / ("person1_rep0" + std::to_string(i + 1) + ".png"),
                  dir_ / "few" / "T" / (std::to_string(i) + ".png"));
  fails("thermal train-poses " + Path("few") + " --out " + Path("p.yml"), "at least 8", 1);
  { std::ofstream(dir_ / "few" / "T" / "9.png") << "not a png"; }
  fails("thermal train-poses " + Path("few") + " --out " + Path("p.yml"),
        "9.png: not a readable image", 1);
  fails("thermal train-poses " + Path("train") + " --reject 0", "--reject must be > 0", 2);
  fails("thermal detect " + Path("s3") + " --cascade /nonexistent.xml --out " + Path("x"),
        "not found", 1);
  fails("thermal detect " + Path("s3") + " --detector haar --out " + Path("x"),
        "warm, cascade or both", 2);
  fails("thermal detect " + Path("none") + " --detector warm --out " + Path("x"),
        "neither a directory of images nor a video file", 1);
}

TEST_F(CliTest, BenchThermalRefusesTooShortASequence) {
  // The comparison is tested in-process (bench_test, ThermalTrackers).
  EXPECT_EQ(Pptrack("bench thermal --frames 1").code, 2);
  // A real sequence that is not there, or has no ground truth, is named before any run.
  RunResult r = Pptrack("bench thermal " + Path("nothing"));
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.out.find("nothing: "), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("S1 "), std::string::npos) << r.out;
  fs::create_directories(dir_ / "bare" / "img");
  cv::imwrite(Path("bare/img/00000001.png"), cv::Mat(24, 32, CV_8UC1, cv::Scalar(9)));
  r = Pptrack("bench thermal " + Path("bare"));
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.out.find("no ground truth with the target in the first frame"), std::string::npos)
      << r.out;
}

TEST_F(CliTest, FixedCamFindsBlobsWithMapPositionsAndRefusesBadCalibrations) {
  // A short video: a static textured scene, empty for 20 frames, then one person walking in.
  {
    cv::VideoWriter video(Path("cam.avi"), cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 10,
                          cv::Size(320, 240), true);
    ASSERT_TRUE(video.isOpened());
    for (int k = 0; k < 40; ++k) {
      cv::Mat img(240, 320, CV_8UC3);
      for (int v = 0; v < img.rows; ++v)
        for (int u = 0; u < img.cols; ++u)
          img.at<cv::Vec3b>(v, u) = cv::Vec3b(uchar(90 + (u * 7 + v * 3) % 40), 120, 100);
      if (k >= 20) cv::rectangle(img, cv::Rect(20 + 4 * (k - 20), 80, 20, 60), {40, 40, 200}, -1);
      video << img;
    }
  }
  std::ofstream(Path("calib.yaml"))
      << "cameras:\n  - name: c\n    pairs: [[0,0,0,0], [320,0,3.2,0], "
         "[320,240,3.2,2.4], [0,240,0,2.4]]\n";
  RunResult r = Pptrack("fixedcam " + Path("cam.avi") + " --calib " + Path("calib.yaml") +
                        " --out " + Path("fc"));
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("40 frames"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("map positions from the calibration"), std::string::npos) << r.out;
  // The person's rows: its feet at v = 140, so map y = 1.4 m.
  const std::string csv = FileText(Path("fc/blobs.csv"));
  std::istringstream lines(csv);
  std::string line;
  std::getline(lines, line);
  int rows = 0;
  while (std::getline(lines, line)) {
    double f, x, y, w, h, cu, cv_, mx, my;
    char c;
    std::istringstream ss(line);
    ASSERT_TRUE(ss >> f >> c >> x >> c >> y >> c >> w >> c >> h >> c >> cu >> c >> cv_ >> c >> mx >>
                c >> my)
        << line;
    EXPECT_GE(f, 21) << "nothing before the person enters";
    EXPECT_NEAR(my, 1.4, 0.1) << line;
    EXPECT_NEAR(mx, cu / 100, 1e-3) << line;
    ++rows;
  }
  EXPECT_GE(rows, 15);
  EXPECT_TRUE(fs::exists(dir_ / "fc" / "strip.png"));

  auto fails = [&](const std::string& cmd, const std::string& message, int code) {
    const RunResult b = Pptrack(cmd);
    EXPECT_EQ(b.code, code) << cmd << "\n" << b.out;
    EXPECT_NE(b.out.find(message), std::string::npos) << cmd << "\n" << b.out;
  };
  std::ofstream(Path("three.yaml")) << "cameras:\n  - name: c\n    pairs: [[0,0,0,0], [1,0,1,0], "
                                       "[1,1,1,1]]\n";
  fails("fixedcam " + Path("cam.avi") + " --calib " + Path("three.yaml"), "at least 4 are needed",
        1);
  fails("fixedcam " + Path("cam.avi") + " --calib " + Path("calib.yaml") + " --camera x",
        "has no camera 'x'", 2);
  fails("fixedcam " + Path("nothing.avi"), "neither a directory of images nor a video file", 1);
  fails("fixedcam", "give a video file", 2);
  fails("fixedcam eval " + Path("nothing"), "cannot open", 1);
  fails("fixedcam eval " + Path("nothing") + " --hog-upscale 0.5", "--hog-upscale", 2);
  fails("fixedcam eval " + Path("nothing") + " --hog-scale 0", "--hog-scale", 2);
  // The surveillance processes: bad worlds and settings exit 2, no broker exits 1 in time.
  fails("fixedcam " + Path("cam.avi") + " --mqtt 127.0.0.1:1883", "--mqtt is for sim:surveil", 2);
  fails("fixedcam 'sim:surveil?seed=0'", "seed must be an integer 1..1000000", 2);
  fails("robot 'sim:corridor'", "is not sim:surveil", 2);
  fails("robot sim:surveil --mqtt 127.0.0.1:99999", "the port must be 1..65535", 2);
  fails("centre --cameras 0", "--cameras >= 1", 2);
  fails("centre --tags " + Path("nothing.txt") + " --wait 1", "nothing.txt", 1);
  const int closed = FreePort();  // nobody listens there: the probe's listener is closed
  fails("robot sim:surveil --wait 1 --mqtt 127.0.0.1:" + std::to_string(closed) + " --out " +
            Path("rb"),
        "no broker at 127.0.0.1:" + std::to_string(closed) + " within 1 s", 1);
}

TEST_F(CliTest, ConfigFileIsReadFlagsOverrideItAndTheRunRecordsIt) {
  RunResult d = Pptrack("config dump");
  ASSERT_EQ(d.code, 0) << d.out;
  EXPECT_NE(d.out.find("gamma: 0.9  # Eq. 20 weight of motion"), std::string::npos) << d.out;
  std::ofstream(Path("c.yaml")) << "tracker:\n  gamma: 0.5\n  particles: 50\nconfirm-hits: 2\n";
  RunResult r = Pptrack("track 'sim:normal?frames=5' --classifier none --config " + Path("c.yaml") +
                        " --particles 70 --out " + Path("o"));
  ASSERT_EQ(r.code, 0) << r.out;
  std::ifstream in(Path("o/config.yaml"));
  std::stringstream used;
  used << in.rdbuf();
  EXPECT_NE(used.str().find("\n  gamma: 0.5 "), std::string::npos) << "from the file";
  EXPECT_NE(used.str().find("\n  particles: 70 "), std::string::npos) << "the flag wins";
  EXPECT_NE(used.str().find("\n  confirm-hits: 2 "), std::string::npos);
  // The recorded file runs again as it is.
  r = Pptrack("track 'sim:normal?frames=5' --config " + Path("o/config.yaml") + " --out " +
              Path("o2"));
  EXPECT_EQ(r.code, 0) << r.out;

  // One section per stage, and the dump is itself a config file that changes nothing.
  for (const char* section :
       {"\nrun:\n", "\ncamera:\n", "\nvoxel:\n", "\nground:\n", "\nclustering:\n", "\nperson:\n",
        "\nhog:\n", "\ntracker:\n", "\nmap:\n", "\ncontrol:\n", "\noutput:\n"})
    EXPECT_NE(d.out.find(section), std::string::npos) << section;
  std::ofstream(Path("dump.yaml")) << d.out;
  ASSERT_EQ(Pptrack("track 'sim:crowd?frames=20' --config " + Path("dump.yaml") + " --out " +
                    Path("with-dump"))
                .code,
            0);
  ASSERT_EQ(Pptrack("track 'sim:crowd?frames=20' --out " + Path("without")).code, 0);
  auto read = [](const std::string& p) {
    std::ifstream f(p);
    return std::string((std::istreambuf_iterator<char>(f)), {});
  };
  EXPECT_EQ(read(Path("with-dump/tracks_mot.csv")), read(Path("without/tracks_mot.csv")));

  std::ofstream(Path("typo.yaml")) << "gamma: 0.5\ngama: 0.4\n";
  r = Pptrack("track sim:normal --config " + Path("typo.yaml") + " --out " + Path("x"));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("typo.yaml:2: unknown key 'gama'"), std::string::npos) << r.out;
  std::ofstream(Path("range.yaml")) << "gamma: -1\n";
  r = Pptrack("track sim:normal --config " + Path("range.yaml") + " --out " + Path("x"));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("gamma, alpha, beta >= 0"), std::string::npos) << r.out;
  std::ofstream(Path("flag.yaml")) << "map: sometimes\n";
  r = Pptrack("track sim:normal --config " + Path("flag.yaml") + " --out " + Path("x"));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("'map' is a flag"), std::string::npos) << r.out;
  r = Pptrack("track sim:normal --config " + Path("missing.yaml") + " --out " + Path("x"));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("cannot open the config file"), std::string::npos) << r.out;
}

TEST_F(CliTest, FivePeopleWithPclSvm) {
  PPTRACK_REQUIRE_DATA(pcd, "pcl/five_people.pcd");
  PPTRACK_REQUIRE_DATA(svm, "pcl/trainedLinearSVMForPeopleDetectionWithHOG.yaml");
  const RunResult r = Pptrack("detect " + pcd + " --svm " + svm + " --image " + Path("five.png"));
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("5 people"), std::string::npos) << r.out;
  EXPECT_TRUE(fs::exists(Path("five.png")));
}

}  // namespace
}  // namespace pptrack
