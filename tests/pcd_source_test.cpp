#include "pipeline/io/pcd_source.hpp"

#include <gtest/gtest.h>
#include <pcl/io/pcd_io.h>

#include <filesystem>
#include <fstream>
#include <limits>

#include "test_util.hpp"

namespace fs = std::filesystem;

namespace pptrack {
namespace {

class PcdSourceTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::path(::testing::TempDir()) /
           ("pcd_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    SyntheticSceneConfig s = DefaultSyntheticScene();
    s.intrinsics.width = 160;  // small frames keep the tests fast
    s.intrinsics.height = 120;
    s.intrinsics.fx = s.intrinsics.fy = 131.25f;
    s.intrinsics.cx = 79.5f;
    s.intrinsics.cy = 59.5f;
    scene_ = RenderSyntheticScene(s);
  }
  std::string Path(const std::string& name) const { return (dir_ / name).string(); }
  std::string Load(const std::string& path, Frame* f = nullptr) {
    Frame local;
    std::string error;
    if (LoadPcdFrame(path, CameraIntrinsics{}, f ? f : &local, &error)) return "";
    return error;
  }
  /// The file with its last `cut` bytes removed.
  std::string Truncated(const std::string& src, const std::string& name, std::size_t cut) {
    const std::string dst = Path(name);
    fs::copy_file(src, dst, fs::copy_options::overwrite_existing);
    fs::resize_file(dst, fs::file_size(dst) - cut);
    return dst;
  }

  fs::path dir_;
  Cloud scene_;
};

TEST_F(PcdSourceTest, ReadsAllThreeEncodingsAlike) {
  pcl::io::savePCDFileASCII(Path("a.pcd"), scene_);
  pcl::io::savePCDFileBinary(Path("b.pcd"), scene_);
  pcl::io::savePCDFileBinaryCompressed(Path("c.pcd"), scene_);
  for (const char* name : {"a.pcd", "b.pcd", "c.pcd"}) {
    Frame f;
    ASSERT_EQ(Load(Path(name), &f), "") << name;
    EXPECT_EQ(f.cloud->width, 160u);
    EXPECT_EQ(f.cloud->height, 120u);
    EXPECT_TRUE(f.has_color);
    EXPECT_EQ(f.image.width, 160);
    EXPECT_EQ(f.intrinsics.width, 160);
    EXPECT_EQ(f.image.At(80, 60)[0], scene_(80, 60).r) << name;
  }
}

TEST_F(PcdSourceTest, MissingFileIsNamed) {
  const std::string e = Load(Path("nope.pcd"));
  EXPECT_NE(e.find("nope.pcd: no such file"), std::string::npos) << e;
}

TEST_F(PcdSourceTest, TruncatedFilesAreErrorsNotShortClouds) {
  pcl::io::savePCDFileBinary(Path("b.pcd"), scene_);
  pcl::io::savePCDFileBinaryCompressed(Path("c.pcd"), scene_);
  pcl::io::savePCDFileASCII(Path("a.pcd"), scene_);
  EXPECT_NE(Load(Truncated(Path("b.pcd"), "bt.pcd", 1000)).find("truncated"), std::string::npos);
  EXPECT_NE(Load(Truncated(Path("c.pcd"), "ct.pcd", 1000)).find("truncated"), std::string::npos);
  const std::string ascii =
      Load(Truncated(Path("a.pcd"), "at.pcd", fs::file_size(Path("a.pcd")) / 2));
  EXPECT_NE(ascii.find("at.pcd"), std::string::npos) << ascii;
  EXPECT_NE(ascii, "");
}

TEST_F(PcdSourceTest, CorruptHeaderAndGarbage) {
  std::ofstream(Path("garbage.pcd")) << "this is not a point cloud\n";
  EXPECT_NE(Load(Path("garbage.pcd")).find("not a PCD file or corrupt PCD header"),
            std::string::npos);
  pcl::io::savePCDFileBinaryCompressed(Path("c.pcd"), scene_);
  // Flip bytes inside the compressed block.
  std::fstream io(Path("c.pcd"), std::ios::in | std::ios::out | std::ios::binary);
  io.seekp(-5000, std::ios::end);
  for (int i = 0; i < 64; ++i) io.put(char(0xA5));
  io.close();
  const std::string e = Load(Path("c.pcd"));
  // LZF either fails or yields the wrong size; either way the file is reported, never loaded.
  EXPECT_NE(e, "");
  EXPECT_NE(e.find("c.pcd"), std::string::npos) << e;
}

// PCL's reader takes an ASCII body with words, short lines or a cut last line and fills in
// zeros; a header without its DATA line it reads as points. Each is a corrupt file, named.
TEST_F(PcdSourceTest, AsciiBodiesThatAreNotWholeAreCorrupt) {
  const std::string head =
      "# .PCD v0.7\nVERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 3\n"
      "HEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 3\n";
  const auto load = [&](const std::string& name, const std::string& body) {
    std::ofstream(Path(name)) << head << body;
    return Load(Path(name));
  };
  EXPECT_EQ(load("whole.pcd", "DATA ascii\n1 2 3\nnan nan nan\n4 5 6e-1\n\n"), "");
  EXPECT_EQ(load("no_newline.pcd", "DATA ascii\n1 2 3\n1 2 3\n4 5 6"), "");
  std::string e = load("word.pcd", "DATA ascii\n1 2 3\n1 abc 3\n4 5 6\n");
  EXPECT_NE(e.find("word.pcd: corrupt PCD data (ASCII point 1: 'abc 3' is not a number)"),
            std::string::npos)
      << e;
  e = load("short.pcd", "DATA ascii\n1 2 3\n1 3\n4 5 6\n");
  EXPECT_NE(e.find("short.pcd: corrupt PCD data (ASCII point 1: 2 of 3 values)"), std::string::npos)
      << e;
  e = load("cut.pcd", "DATA ascii\n1 2 3\n1 2 3\n4 5");
  EXPECT_NE(e.find("cut.pcd: corrupt PCD data (ASCII point 2: 2 of 3 values)"), std::string::npos)
      << e;
  e = load("few.pcd", "DATA ascii\n1 2 3\n1 2 3\n");
  EXPECT_NE(e.find("the file ends; the header says 3 points"), std::string::npos) << e;
  e = load("long.pcd", "DATA ascii\n1 2 3 4\n1 2 3\n1 2 3\n");
  EXPECT_NE(e.find("(ASCII point 0: more than 3 values)"), std::string::npos) << e;
  e = load("nodata.pcd", "1 2 3\n1 2 3\n4 5 6\n");
  EXPECT_NE(e.find("nodata.pcd: not a PCD file or corrupt PCD header (no DATA line)"),
            std::string::npos)
      << e;
  // PCL's own ASCII writer is read as it is.
  pcl::io::savePCDFileASCII(Path("pcl.pcd"), scene_);
  EXPECT_EQ(Load(Path("pcl.pcd")), "");
}

// Found by fuzzing (tests/fuzz/corpus/pcd/finding-c65f18a14a23): a SIZE of 0 gave a field
// of no type that PCL's conversion then read past the end of the point.
TEST_F(PcdSourceTest, FieldsThatDoNotFitAPointAreACorruptHeader) {
  std::ofstream(Path("sizes.pcd"), std::ios::binary)
      << "VERSION 0.7\nFIELDS x y z rgb\nSIZE 4 4 4 0\nTYPE F F F F\nCOUNT 1 1 1 1\nWIDTH 1\n"
         "HEIGHT 1\nPOINTS 1\nDATA binary\n"
      << std::string(16, '\x01');
  const std::string e = Load(Path("sizes.pcd"));
  EXPECT_NE(e.find("sizes.pcd: "), std::string::npos) << e;
  EXPECT_NE(e.find("sizes.pcd: corrupt PCD header (SIZE '0')"), std::string::npos) << e;
}

// Found by fuzzing (tests/fuzz/corpus/pcd/finding-e8cb0b85d4f6): a DATA line without its type made
// PCL's header parser throw std::out_of_range, which ended the whole run.
TEST_F(PcdSourceTest, AHeaderThatMakesPclThrowIsACorruptHeader) {
  std::ofstream(Path("data.pcd")) << "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nDATA\n";
  const std::string e = Load(Path("data.pcd"));
  EXPECT_NE(e.find("data.pcd: not a PCD file or corrupt PCD header"), std::string::npos) << e;
}

// Found by fuzzing (tests/fuzz/corpus/pcd/finding-e01f035d8f8e): PCL's header parser allocates the
// body the header claims, so a 300-byte file claiming huge points took gigabytes and seconds.
TEST_F(PcdSourceTest, AHeaderClaimingMoreThanTheFileHoldsIsRejectedBeforeReading) {
  const std::string head = "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\n";
  std::ofstream(Path("count.pcd"))
      << head << "COUNT 1 99999999999999999 1\nWIDTH 4\nHEIGHT 1\nPOINTS 4\nDATA binary\n";
  std::string e = Load(Path("count.pcd"));
  EXPECT_NE(e.find("count.pcd: corrupt PCD header (COUNT '99999999999999999')"), std::string::npos)
      << e;
  std::ofstream(Path("wide.pcd")) << head
                                  << "COUNT 1 1 1\nWIDTH 4000000000\nHEIGHT 4000000000\nPOINTS 16\n"
                                  << "DATA binary_compressed\n"
                                  << std::string(64, '\0');
  e = Load(Path("wide.pcd"));
  EXPECT_NE(e.find("wide.pcd: corrupt PCD header (16000000000000000000 points of 12 bytes cannot "
                   "be in a file of"),
            std::string::npos)
      << e;
  std::ofstream(Path("many.pcd"))
      << head << "COUNT 1 1 1\nWIDTH 1000\nHEIGHT 1\nPOINTS 1000\nDATA ascii\n1 2 3\n";
  e = Load(Path("many.pcd"));
  EXPECT_NE(e.find("many.pcd: corrupt PCD header (1000 points of 12 bytes"), std::string::npos)
      << e;
}

TEST_F(PcdSourceTest, MissingXyzFieldsAreNamed) {
  pcl::PointCloud<pcl::PointXY> xy;
  xy.push_back({1.0f, 2.0f});
  pcl::io::savePCDFileBinary(Path("xy.pcd"), xy);
  const std::string e = Load(Path("xy.pcd"));
  EXPECT_NE(e.find("lacks a float32 'z' field (fields: x y)"), std::string::npos) << e;
}

TEST_F(PcdSourceTest, EmptyAndAllNaNCloudsAreErrors) {
  Cloud nan_cloud(8, 8);
  for (auto& p : nan_cloud) p.x = p.y = p.z = std::numeric_limits<float>::quiet_NaN();
  pcl::io::savePCDFileBinary(Path("nan.pcd"), nan_cloud);
  EXPECT_NE(Load(Path("nan.pcd")).find("all 64 points are NaN"), std::string::npos);
  std::ofstream(Path("empty.pcd"))
      << "# .PCD v0.7\nVERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\n"
         "WIDTH 0\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 0\nDATA ascii\n";
  const std::string e = Load(Path("empty.pcd"));
  EXPECT_NE(e, "");
  EXPECT_NE(e.find("empty.pcd"), std::string::npos);
}

TEST_F(PcdSourceTest, XyzOnlyCloudHasNoColour) {
  pcl::PointCloud<pcl::PointXYZ> xyz;
  pcl::copyPointCloud(scene_, xyz);
  pcl::io::savePCDFileBinary(Path("xyz.pcd"), xyz);
  Frame f;
  ASSERT_EQ(Load(Path("xyz.pcd"), &f), "");
  EXPECT_FALSE(f.has_color);
  EXPECT_TRUE(f.image.empty());
}

TEST_F(PcdSourceTest, OldStyleRgbFieldLoadsColour) {
  pcl::PointCloud<pcl::PointXYZRGB> rgb;
  pcl::copyPointCloud(scene_, rgb);
  pcl::io::savePCDFileBinary(Path("rgb.pcd"), rgb);
  Frame f;
  ASSERT_EQ(Load(Path("rgb.pcd"), &f), "");
  EXPECT_TRUE(f.has_color);
  EXPECT_EQ(f.image.At(80, 60)[1], scene_(80, 60).g);
}

TEST(GrabberStamp, ParsesPclGrabberNames) {
  const auto t = StampFromGrabberName("/x/frame_20121214T142255.814212.pcd");
  ASSERT_TRUE(t.has_value());
  EXPECT_NEAR(*t, 1355494975.814212, 1e-5);  // 2012-12-14 14:22:55.814212 UTC
  EXPECT_FALSE(StampFromGrabberName("cloud_0001.pcd").has_value());
  EXPECT_FALSE(StampFromGrabberName("frame_20121314T142255.pcd").has_value());  // month 13
}

TEST_F(PcdSourceTest, DirectoryInNameOrderWithStamps) {
  pcl::io::savePCDFileBinary(Path("frame_20121214T142256.000000.pcd"), scene_);
  pcl::io::savePCDFileBinary(Path("frame_20121214T142255.500000.pcd"), scene_);
  std::ofstream(Path("notes.txt")) << "ignored";
  std::string error;
  const auto src = PcdSource::Open(dir_.string(), CameraIntrinsics{}, 30.0, &error);
  ASSERT_TRUE(src) << error;
  ASSERT_EQ(src->size(), 2u);
  Frame a, b;
  ASSERT_TRUE(src->Read(0, &a, &error)) << error;
  ASSERT_TRUE(src->Read(1, &b, &error)) << error;
  EXPECT_NEAR(b.stamp_s - a.stamp_s, 0.5, 1e-6);
  EXPECT_EQ(a.index, 0);

  fs::create_directories(dir_ / "none");
  EXPECT_FALSE(PcdSource::Open((dir_ / "none").string(), CameraIntrinsics{}, 30.0, &error));
  EXPECT_NE(error.find("no .pcd file"), std::string::npos);
}

TEST_F(PcdSourceTest, StampsFromFpsWithoutGrabberNames) {
  pcl::io::savePCDFileBinary(Path("000.pcd"), scene_);
  pcl::io::savePCDFileBinary(Path("001.pcd"), scene_);
  std::string error;
  const auto src = PcdSource::Open(dir_.string(), CameraIntrinsics{}, 10.0, &error);
  ASSERT_TRUE(src);
  Frame f;
  ASSERT_TRUE(src->Read(1, &f, &error));
  EXPECT_DOUBLE_EQ(f.stamp_s, 0.1);
}

}  // namespace
}  // namespace pptrack
