// Result files under faults: a full disk (a file-size limit, the same ENOSPC-like failure a
// write gets on a full filesystem), a folder in the way, two runs into one folder, an output that
// is the input, and the process-wide stop.
#include "pipeline/files.hpp"

#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "pipeline/stop.hpp"

namespace fs = std::filesystem;

namespace pptrack {
namespace {

class FilesTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ =
        fs::path(::testing::TempDir()) /
        ("files_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  std::string Path(const std::string& n) const { return (dir_ / n).string(); }
  fs::path dir_;
};

std::string Read(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// In a child limited to 1000 bytes of file (RLIMIT_FSIZE, SIGXFSZ ignored: writes past it fail
// with EFBIG, a short write first, as on a disk that fills): 30-byte records until one fails.
// The file keeps exactly the whole records before it, and the error names the file and reason.
TEST_F(FilesTest, AWriteThatFailsLeavesTheWholeRecordsBeforeIt) {
  const std::string path = Path("records.txt"), report = Path("report.txt");
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    std::signal(SIGXFSZ, SIG_IGN);
    const rlimit limit{1000, 1000};
    setrlimit(RLIMIT_FSIZE, &limit);
    RecordFile f;
    std::string error;
    int written = 0;
    if (!f.Open(path, &error)) _exit(3);
    const std::string record = std::string(29, 'x') + "\n";
    while (written < 100 && f.Write(record, &error)) ++written;
    std::string again;
    const bool refused = !f.Write("y\n", &again) && again == error;
    std::string close_error;
    f.Close(&close_error);
    std::ofstream(report) << written << "\n" << error << "\n" << refused << "\n" << close_error;
    _exit(0);
  }
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0);
  std::istringstream r(Read(report));
  int written = 0;
  std::string error, refused, close_error;
  r >> written;
  r.ignore();
  std::getline(r, error);
  std::getline(r, refused);
  std::getline(r, close_error);
  EXPECT_EQ(written, 33);  // 33 × 30 = 990 bytes fit; the 34th is cut at 1000
  EXPECT_EQ(fs::file_size(path), 990u) << "cut back to the last whole record";
  EXPECT_EQ(error, path + ": cannot write (File too large)");
  EXPECT_EQ(refused, "1") << "a later write fails with the same error";
  EXPECT_EQ(close_error, error) << "Close reports the failure too";
  const std::string text = Read(path);
  EXPECT_EQ(text.back(), '\n');
}

TEST_F(FilesTest, AFolderThatCannotBeMadeIsNamedWithWhatIsInTheWay) {
  std::ofstream(Path("afile")) << "x";
  std::string error;
  EXPECT_FALSE(MakeDirectories(Path("afile/sub/deeper"), &error));
  EXPECT_EQ(error, Path("afile/sub/deeper") + ": cannot create the folder (" + Path("afile") +
                       " is a file)");
  EXPECT_FALSE(MakeParentDirectories(Path("afile/x.pcd"), &error));
  EXPECT_TRUE(MakeParentDirectories("bare_name.txt", &error));
  EXPECT_TRUE(MakeDirectories(Path("a/b/c"), &error));
  EXPECT_TRUE(fs::is_directory(Path("a/b/c")));
  RecordFile f;
  EXPECT_FALSE(f.Open(Path("a"), &error));
  EXPECT_EQ(error, Path("a") + ": cannot write (it is a folder)");
  EXPECT_FALSE(WriteTextFile(Path("a/b"), "text", &error));
  EXPECT_TRUE(WriteTextFile(Path("a/t.txt"), "text\n", &error)) << error;
  EXPECT_EQ(Read(Path("a/t.txt")), "text\n");
  EXPECT_FALSE(fs::exists(Path("a/t.partial.txt")));
}

TEST_F(FilesTest, AnOutputThatIsAnInputIsRefused) {
  std::ofstream(Path("v.pcd")) << "x";
  fs::create_directories(Path("seq"));
  std::string error;
  EXPECT_FALSE(NotAnInput(Path("v.pcd"), {Path("v.pcd")}, &error));
  EXPECT_EQ(error, Path("v.pcd") + " is the input " + Path("v.pcd") + ": refusing to overwrite it");
  // The same file by another name (a hard link), and a .pcd the folder input would read.
  fs::create_hard_link(Path("v.pcd"), Path("seq/w.json"));
  EXPECT_FALSE(NotAnInput(Path("seq/w.json"), {Path("v.pcd")}, &error));
  EXPECT_FALSE(NotAnInput(Path("seq/../seq/new.pcd"), {Path("seq")}, &error));
  EXPECT_TRUE(NotAnInput(Path("seq/new.jsonl"), {Path("seq")}, &error));
  EXPECT_TRUE(NotAnInput(Path("out.jsonl"), {Path("v.pcd"), "sim:normal", ""}, &error));
}

// Two runs into one folder: the second is refused and told who holds it; once the first is
// done (or dies: the lock goes with the process), the folder is free again.
TEST_F(FilesTest, OneRunAtATimeWritesIntoAFolder) {
  std::string error;
  auto first = OutputLock::Acquire(Path("out"), &error);
  ASSERT_TRUE(first) << error;
  int pipe_fd[2];
  ASSERT_EQ(pipe(pipe_fd), 0);
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {  // another process: flock locks are per open file, across processes
    std::string e;
    const bool got = bool(OutputLock::Acquire(Path("out"), &e));
    const std::string msg = (got ? "got" : e) + "\n";
    (void)!write(pipe_fd[1], msg.data(), msg.size());
    _exit(0);
  }
  waitpid(pid, nullptr, 0);
  char buf[512] = {0};
  ASSERT_GT(read(pipe_fd[0], buf, sizeof(buf) - 1), 0);
  close(pipe_fd[0]);
  close(pipe_fd[1]);
  EXPECT_EQ(std::string(buf), Path("out") + ": in use by another pptrack run (pid " +
                                  std::to_string(getpid()) + ")\n");
  first.reset();
  EXPECT_TRUE(OutputLock::Acquire(Path("out"), &error)) << error;
}

// A signal asks for a stop instead of ending the process; the handlers go back after.
TEST(Stop, ASignalRequestsAStopAndTheHandlersAreRestored) {
  {
    const StopOnSignals on_signals;
    EXPECT_FALSE(StopRequested());
    std::raise(SIGHUP);  // would end the process without the handler
    EXPECT_TRUE(StopRequested());
    EXPECT_EQ(StopSignal(), SIGHUP);
    EXPECT_EQ(StopSignalName(StopSignal()), "SIGHUP");
  }
  const StopOnSignals again;  // clears the earlier stop
  EXPECT_FALSE(StopRequested());
  RequestStop();
  EXPECT_TRUE(StopRequested());
  EXPECT_EQ(StopSignal(), 0);
  EXPECT_EQ(StopSignalName(0), "a stop request");
}

}  // namespace
}  // namespace pptrack
