// The one translation unit of pipeline/ that includes pcl/io.
#include "pipeline/io/pcd_source.hpp"

#include <pcl/conversions.h>
#include <pcl/io/pcd_io.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <regex>
#include <sstream>
#include <vector>

#include "pipeline/files.hpp"

namespace fs = std::filesystem;

namespace pptrack {
namespace {

const pcl::PCLPointField* FindField(const pcl::PCLPointCloud2& c, const std::string& name) {
  for (const auto& f : c.fields)
    if (f.name == name) return &f;
  return nullptr;
}

std::string FieldNames(const pcl::PCLPointCloud2& c) {
  std::string s;
  for (const auto& f : c.fields) s += (s.empty() ? "" : " ") + f.name;
  return s.empty() ? "none" : s;
}

/// Float x, y, z fields and at least one point.
bool CheckPoints(const std::string& path, const pcl::PCLPointCloud2& blob,
                 const std::string& format, std::string* error) {
  for (const char* axis : {"x", "y", "z"}) {
    const auto* f = FindField(blob, axis);
    if (!f || f->datatype != pcl::PCLPointField::FLOAT32 || f->count != 1) {
      *error = path + ": " + format + " lacks a float32 '" + axis +
               "' field (fields: " + FieldNames(blob) + ")";
      return false;
    }
  }
  if (blob.width * std::uint64_t(blob.height) == 0) {
    *error = path + ": empty cloud (0 points)";
    return false;
  }
  return true;
}

/// Every field must lie inside a point (PCL's header parser accepts SIZE / TYPE / COUNT lines
/// that disagree, and its conversion then reads past the point: found by fuzzing).
bool CheckFieldLayout(const std::string& path, const pcl::PCLPointCloud2& c,
                      const std::string& format, std::string* error) {
  if (c.point_step == 0) {
    *error = path + ": corrupt " + format + " header (points of 0 bytes)";
    return false;
  }
  for (const auto& f : c.fields) {
    const int size = pcl::getFieldSize(f.datatype);
    if (size == 0 || f.count == 0 ||
        std::uint64_t(f.offset) + std::uint64_t(size) * f.count > c.point_step) {
      *error = path + ": corrupt " + format + " header (field '" + f.name +
               "': its SIZE, TYPE and COUNT do not fit a point of " + std::to_string(c.point_step) +
               " bytes)";
      return false;
    }
  }
  return true;
}

/// Binary bodies must hold every point; a compressed body must hold its whole block.
bool CheckBodyComplete(const std::string& path, const pcl::PCLPointCloud2& header, int data_type,
                       unsigned data_idx, std::string* error) {
  std::error_code ec;
  const std::uintmax_t file_size = fs::file_size(path, ec);
  const std::uint64_t expected = std::uint64_t(header.width) * header.height * header.point_step;
  if (data_type == 1) {  // binary
    if (file_size < data_idx + expected) {
      *error = path + ": truncated PCD (binary data has " +
               std::to_string(file_size - std::min<std::uintmax_t>(file_size, data_idx)) +
               " bytes, " + std::to_string(expected) + " expected)";
      return false;
    }
  } else if (data_type == 2) {  // binary_compressed: u32 compressed size, u32 raw size, LZF block
    std::ifstream in(path, std::ios::binary);
    in.seekg(data_idx);
    std::uint32_t sizes[2] = {0, 0};
    if (!in.read(reinterpret_cast<char*>(sizes), sizeof(sizes))) {
      *error = path + ": truncated PCD (compressed data missing)";
      return false;
    }
    if (sizes[1] != expected) {
      *error = path + ": corrupt PCD (compressed block holds " + std::to_string(sizes[1]) +
               " bytes, the header needs " + std::to_string(expected) + ")";
      return false;
    }
    if (file_size < data_idx + 8 + std::uint64_t(sizes[0])) {
      *error = path + ": truncated PCD (compressed block cut short)";
      return false;
    }
  }
  return true;
}

bool LoadCheckedPcd(const std::string& path, const CameraIntrinsics& intrinsics, Frame* frame,
                    std::string* error);

/// The header's claims against the file's size, before PCL sees them: PCL's header parser
/// allocates the whole body the header claims (a 300-byte file with COUNT 10^50 took 1.9 GB and
/// 10 s: found by fuzzing). A binary body holds every byte of every point; a compressed one at
/// most ~100 × its size (LZF's best ratio is below that); an ASCII one at least 2 bytes a value.
bool CheckAsciiBody(const std::string& path, std::istream& in, std::uint64_t points,
                    std::uint64_t values, std::string* error);

bool CheckHeaderClaims(const std::string& path, std::string* error) {
  std::error_code ec;
  const std::uint64_t file_size = fs::file_size(path, ec);
  std::ifstream in(path, std::ios::binary);
  std::uint64_t width = 1, height = 1, points = 0, step = 0, values = 0;
  std::vector<std::uint64_t> sizes, counts;
  std::string data;
  const auto bad = [&](const std::string& what) {
    *error = path + ": corrupt PCD header (" + what + ")";
    return false;
  };
  const auto number = [](const std::string& t, std::uint64_t* v) {
    if (t.empty() || t.size() > 12 || t.find_first_not_of("0123456789") != std::string::npos)
      return false;
    *v = std::stoull(t);
    return true;
  };
  std::string line;
  for (int n = 0; n < 64 && data.empty() && std::getline(in, line); ++n) {
    std::istringstream ss(line);
    std::string key, t;
    ss >> key;
    std::vector<std::string> tokens;
    while (ss >> t) tokens.push_back(t);
    std::uint64_t v = 0;
    if (key == "SIZE" || key == "COUNT") {
      auto& out = key == "SIZE" ? sizes : counts;
      for (const std::string& x : tokens) {
        if (!number(x, &v) || v == 0 || v > (key == "SIZE" ? 8u : 1u << 20))
          return bad(key + " '" + x + "'");
        out.push_back(v);
      }
    } else if (key == "WIDTH" || key == "HEIGHT" || key == "POINTS") {
      if (tokens.size() != 1 || !number(tokens[0], &v) || v > 0xffffffffull)
        return bad(key + " '" + (tokens.empty() ? "" : tokens[0]) + "'");
      (key == "WIDTH" ? width : key == "HEIGHT" ? height : points) = v;
    } else if (key == "DATA") {
      data = tokens.empty() ? "?" : tokens[0];
    }
  }
  if (data.empty()) {
    *error = path + ": not a PCD file or corrupt PCD header (no DATA line)";
    return false;
  }
  for (std::size_t i = 0; i < sizes.size(); ++i) {
    const std::uint64_t c = i < counts.size() ? counts[i] : 1;
    step += sizes[i] * c;
    values += c;
  }
  const long double n = std::max<long double>(points, (long double)width * height);
  const long double body = n * step, size = file_size;  // no overflow of 64-bit products
  const bool fits = data == "binary"              ? body <= size
                    : data == "binary_compressed" ? body <= 100 * size + (1u << 20)
                                                  : n * values * 2 <= size;
  std::ostringstream count;
  count << std::fixed << std::setprecision(0) << n;
  if (!fits && data == "binary") {  // the message CheckBodyComplete gives
    const std::uint64_t body_start = std::uint64_t(std::max<std::streamoff>(0, in.tellg()));
    std::ostringstream expected;
    expected << std::fixed << std::setprecision(0) << body;
    *error = path + ": truncated PCD (binary data has " +
             std::to_string(file_size - std::min(file_size, body_start)) + " bytes, " +
             expected.str() + " expected)";
    return false;
  }
  if (!fits)
    return bad(count.str() + " points of " + std::to_string(step) +
               " bytes cannot be in a file of " + std::to_string(file_size) + " bytes");
  if (data == "ascii") return CheckAsciiBody(path, in, std::uint64_t(n), values, error);
  return true;
}

/// An ASCII body holds one line of `values` numbers per point, `points` lines (PCL's reader
/// accepts words, short lines and a missing last line, and fills in zeros: a cut recording
/// would pass as a whole one).
bool CheckAsciiBody(const std::string& path, std::istream& in, std::uint64_t points,
                    std::uint64_t values, std::string* error) {
  std::string line;
  std::uint64_t rows = 0;
  const auto bad = [&](const std::string& what) {
    *error = path + ": corrupt PCD data (ASCII point " + std::to_string(rows) + ": " + what + ")";
    return false;
  };
  while (std::getline(in, line)) {
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    if (rows == points) return bad("more lines than the header's " + std::to_string(points));
    const char* s = line.c_str();
    for (std::uint64_t v = 0; v < values; ++v) {
      char* end = nullptr;
      std::strtod(s, &end);
      if (end == s) {
        while (*s == ' ' || *s == '\t') ++s;
        return *s == '\0' || *s == '\r'
                   ? bad(std::to_string(v) + " of " + std::to_string(values) + " values")
                   : bad("'" + std::string(s).substr(0, 16) + "' is not a number");
      }
      s = end;
    }
    while (*s == ' ' || *s == '\t' || *s == '\r') ++s;
    if (*s != '\0') return bad("more than " + std::to_string(values) + " values");
    ++rows;
  }
  if (rows < points)
    return bad("the file ends; the header says " + std::to_string(points) + " points");
  return true;
}

}  // namespace

bool LoadPcdFrame(const std::string& path, const CameraIntrinsics& intrinsics, Frame* frame,
                  std::string* error) {
  std::error_code ec;
  if (!fs::exists(path, ec)) {
    *error = path + ": no such file";
    return false;
  }
  if (!fs::is_regular_file(path, ec)) {
    *error = path + ": not a regular file";
    return false;
  }
  // PCL's header parser throws (std::out_of_range) on some malformed headers: found by fuzzing.
  try {
    return CheckHeaderClaims(path, error) && LoadCheckedPcd(path, intrinsics, frame, error);
  } catch (const std::exception& e) {
    *error = path + ": not a PCD file or corrupt PCD header (" + e.what() + ")";
    return false;
  }
}

namespace {

bool LoadCheckedPcd(const std::string& path, const CameraIntrinsics& intrinsics, Frame* frame,
                    std::string* error) {
  pcl::PCDReader reader;
  pcl::PCLPointCloud2 blob;
  Eigen::Vector4f origin;
  Eigen::Quaternionf orientation;
  int version = 0, data_type = 0;
  unsigned data_idx = 0;
  if (reader.readHeader(path, blob, origin, orientation, version, data_type, data_idx) != 0 ||
      blob.fields.empty()) {
    *error = path + ": not a PCD file or corrupt PCD header";
    return false;
  }
  if (!CheckPoints(path, blob, "PCD", error)) return false;
  if (!CheckBodyComplete(path, blob, data_type, data_idx, error)) return false;
  if (reader.read(path, blob) != 0) {
    *error = path + ": corrupt PCD data (PCL could not read the body)";
    return false;
  }
  return FrameFromCloudBlob(blob, path, "PCD", intrinsics, frame, error);
}

}  // namespace

bool FrameFromCloudBlob(const pcl::PCLPointCloud2& blob, const std::string& name,
                        const std::string& format, const CameraIntrinsics& intrinsics,
                        Frame* frame, std::string* error) {
  const std::string& path = name;
  if (!CheckPoints(path, blob, format, error) || !CheckFieldLayout(path, blob, format, error))
    return false;
  if (blob.data.size() < std::uint64_t(blob.width) * blob.height * blob.point_step) {
    *error = path + ": corrupt " + format + " data (fewer bytes than the header's points need)";
    return false;
  }
  auto cloud = pcl::make_shared<Cloud>();
  pcl::fromPCLPointCloud2(blob, *cloud);
  const bool has_color = FindField(blob, "rgb") || FindField(blob, "rgba");
  const std::size_t finite = std::count_if(cloud->begin(), cloud->end(), [](const PointT& p) {
    return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z);
  });
  if (finite == 0) {
    *error = path + ": no finite point (all " + std::to_string(cloud->size()) + " points are NaN)";
    return false;
  }
  frame->cloud = cloud;
  frame->has_color = has_color;
  frame->intrinsics = intrinsics;
  if (cloud->isOrganized() && cloud->height > 1) {
    frame->intrinsics.width = int(cloud->width);
    frame->intrinsics.height = int(cloud->height);
  }
  frame->image = has_color ? ImageFromCloud(*cloud, frame->intrinsics) : RgbImage{};
  frame->name = path;
  return true;
}

std::optional<double> StampFromGrabberName(const std::string& filename) {
  static const std::regex kStamp(R"((\d{4})(\d{2})(\d{2})T(\d{2})(\d{2})(\d{2})(\.\d+)?)");
  std::smatch m;
  const std::string base = fs::path(filename).filename().string();
  if (!std::regex_search(base, m, kStamp)) return std::nullopt;
  std::tm tm{};
  tm.tm_year = std::stoi(m[1]) - 1900;
  tm.tm_mon = std::stoi(m[2]) - 1;
  tm.tm_mday = std::stoi(m[3]);
  tm.tm_hour = std::stoi(m[4]);
  tm.tm_min = std::stoi(m[5]);
  tm.tm_sec = std::stoi(m[6]);
  if (tm.tm_mon > 11 || tm.tm_mday < 1 || tm.tm_mday > 31 || tm.tm_hour > 23 || tm.tm_min > 59 ||
      tm.tm_sec > 60)
    return std::nullopt;
  const double frac = m[7].matched ? std::stod("0" + m[7].str()) : 0.0;
  return double(timegm(&tm)) + frac;
}

std::unique_ptr<PcdSource> PcdSource::Open(const std::string& path,
                                           const CameraIntrinsics& intrinsics, double fps,
                                           std::string* error) {
  std::error_code ec;
  auto src = std::unique_ptr<PcdSource>(new PcdSource);
  src->intrinsics_ = intrinsics;
  src->fps_ = fps;
  if (fs::is_directory(path, ec)) {
    for (const auto& e : fs::directory_iterator(path, ec)) {
      if (e.is_regular_file() && e.path().extension() == ".pcd") src->files_.push_back(e.path());
    }
    std::sort(src->files_.begin(), src->files_.end());
    if (src->files_.empty()) {
      *error = path + ": directory holds no .pcd file";
      return nullptr;
    }
  } else if (fs::exists(path, ec)) {
    src->files_.push_back(path);
  } else {
    *error = path + ": no such file or directory";
    return nullptr;
  }
  return src;
}

bool PcdSource::Read(std::size_t i, Frame* frame, std::string* error) const {
  if (!LoadPcdFrame(files_[i], intrinsics_, frame, error)) return false;
  frame->index = int(i);
  frame->stamp_s = StampFromGrabberName(files_[i]).value_or(double(i) / fps_);
  return true;
}

bool WritePcdFile(const std::string& path, const Cloud& cloud, std::string* error) {
  std::error_code ec;
  if (fs::is_directory(path, ec)) {
    *error = path + ": cannot write (it is a folder)";
    return false;
  }
  return WriteAtomically(
      path,
      [&](const std::string& tmp, std::string* e) {
        try {  // PCL throws when it cannot open the file
          if (pcl::io::savePCDFileBinaryCompressed(tmp, cloud) == 0 && fs::file_size(tmp, ec) > 0 &&
              !ec)
            return true;
        } catch (const std::exception&) {
        }
        *e = WriteError(path, errno);
        return false;
      },
      error);
}

}  // namespace pptrack
