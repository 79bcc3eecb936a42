#include "pipeline/io/image_sequence.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>
#include <sstream>

#include "pipeline/files.hpp"
#include "pipeline/text_lines.hpp"

namespace fs = std::filesystem;

namespace pptrack {

bool ReadGroundTruthRects(const std::string& path, std::vector<ImageBox>* boxes,
                          std::string* error) {
  boxes->clear();
  int blank = 0;  // the first blank line: only blank lines may follow it (a file's end)
  auto box = [&](int line_no, std::string line) {
    if (line.find_first_not_of(" \t") == std::string::npos) {
      if (!blank) blank = line_no;
      return true;
    }
    if (blank) {
      *error = LineError(path, blank, "a blank line between boxes (each line is one frame)");
      return false;
    }
    std::replace(line.begin(), line.end(), ',', ' ');
    std::istringstream ss(line);
    std::vector<double> v;
    bool numbers = true;
    for (std::string t; numbers && ss >> t;) {
      char* end = nullptr;
      v.push_back(std::strtod(t.c_str(), &end));
      numbers = *end == '\0' && (std::isnan(v.back()) || std::fabs(v.back()) < 1e6);
    }
    const auto nans = std::count_if(v.begin(), v.end(), [](double x) { return std::isnan(x); });
    if (!numbers || (v.size() != 4 && v.size() != 8) || (nans != 0 && nans != long(v.size()))) {
      *error = LineError(path, line_no,
                         "expected x,y,w,h (4 numbers) or a VOT polygon x1,y1,...,x4,y4 (8), or "
                         "as many NaN: not visible");
      return false;
    }
    if (nans != 0) {  // the target is not visible in this frame (an empty box)
      boxes->push_back(ImageBox{});
    } else if (v.size() == 4) {
      boxes->push_back({float(v[0]), float(v[1]), float(v[2]), float(v[3])});
    } else {  // VOT: the polygon's axis-aligned bounding box
      double x0 = v[0], x1 = v[0], y0 = v[1], y1 = v[1];
      for (int k = 2; k < 8; k += 2) {
        x0 = std::min(x0, v[k]), x1 = std::max(x1, v[k]);
        y0 = std::min(y0, v[k + 1]), y1 = std::max(y1, v[k + 1]);
      }
      boxes->push_back({float(x0), float(y0), float(x1 - x0), float(y1 - y0)});
    }
    return true;
  };
  return ReadLines(path, box, error);
}

bool WriteGroundTruthRects(const std::string& path, const std::vector<ImageBox>& boxes,
                           std::string* error) {
  std::ostringstream out;
  for (const ImageBox& b : boxes)
    out << b.x << ',' << b.y << ',' << b.width << ',' << b.height << '\n';
  return WriteTextFile(path, out.str(), error);
}

bool WriteImageSequence(const std::string& dir, const std::vector<cv::Mat>& frames,
                        const std::vector<ImageBox>& truth, std::string* error) {
  std::error_code ec;
  fs::create_directories(fs::path(dir) / "img", ec);
  for (std::size_t i = 0; i < frames.size(); ++i) {
    char name[32];
    std::snprintf(name, sizeof(name), "%08zu.png", i + 1);
    if (!cv::imwrite((fs::path(dir) / "img" / name).string(), frames[i])) {
      *error = dir + ": cannot write there";
      return false;
    }
  }
  return WriteGroundTruthRects((fs::path(dir) / "groundtruth_rect.txt").string(), truth, error);
}

bool ReadLabelledPoses(const std::string& dir, std::vector<std::string>* labels,
                       std::vector<HuFeature>* features, std::string* error) {
  if (!fs::is_directory(dir)) {
    *error = dir + ": not a directory (one sub-folder of silhouette images per pose)";
    return false;
  }
  std::vector<fs::path> folders;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.is_directory()) folders.push_back(e.path());
  std::sort(folders.begin(), folders.end());
  for (const fs::path& folder : folders) {
    std::vector<fs::path> files;
    for (const auto& e : fs::directory_iterator(folder)) {
      std::string ext = e.path().extension().string();
      std::transform(ext.begin(), ext.end(), ext.begin(), ::tolower);
      if (ext == ".png" || ext == ".jpg" || ext == ".jpeg" || ext == ".bmp")
        files.push_back(e.path());
    }
    std::sort(files.begin(), files.end());
    for (const fs::path& f : files) {
      const cv::Mat grey = cv::imread(f.string(), cv::IMREAD_GRAYSCALE);
      if (grey.empty()) {
        *error = f.string() + ": not a readable image";
        return false;
      }
      HuFeature h;
      if (!ComputeHuFeature(ExtractSilhouette(grey), &h)) {
        *error = f.string() + ": no silhouette found (no warm region against the background)";
        return false;
      }
      labels->push_back(folder.filename().string());
      features->push_back(h);
    }
  }
  if (labels->empty()) {
    *error = dir + ": no labelled images (expected DIR/<pose>/*.png)";
    return false;
  }
  return true;
}

ImageSequence::ImageSequence() = default;
ImageSequence::~ImageSequence() = default;

std::unique_ptr<ImageSequence> ImageSequence::Open(const std::string& dir,
                                                   const GreyScaling& scaling, std::string* error) {
  std::error_code ec;
  if (fs::is_regular_file(dir, ec)) return OpenVideo(dir, scaling, error);
  if (!fs::is_directory(dir, ec)) {
    *error = dir + ": neither a directory of images nor a video file";
    return nullptr;
  }
  // The images in DIR/img/ (OTB-style thermal sets), DIR/img1/ (MOTChallenge) or DIR itself.
  fs::path images = fs::path(dir);
  for (const char* sub : {"img", "img1"})
    if (fs::is_directory(fs::path(dir) / sub, ec)) {
      images = fs::path(dir) / sub;
      break;
    }
  auto s = std::unique_ptr<ImageSequence>(new ImageSequence);
  s->scaling_ = scaling;
  for (const auto& e : fs::directory_iterator(images, ec)) {
    std::string ext = e.path().extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), ::tolower);
    if (e.is_regular_file() && (ext == ".png" || ext == ".jpg" || ext == ".jpeg" || ext == ".bmp"))
      s->files_.push_back(e.path().string());
  }
  std::sort(s->files_.begin(), s->files_.end());
  if (s->files_.empty()) {
    *error = images.string() + ": no PNG, JPEG or BMP images";
    return nullptr;
  }
  // OTB's groundtruth_rect.txt (x,y,w,h), else VOT's groundtruth.txt (polygons or x,y,w,h).
  fs::path gt = fs::path(dir) / "groundtruth_rect.txt";
  if (!fs::exists(gt, ec)) gt = fs::path(dir) / "groundtruth.txt";
  if (fs::exists(gt, ec)) {
    if (!ReadGroundTruthRects(gt.string(), &s->truth_, error)) return nullptr;
    if (s->truth_.size() != s->files_.size()) {
      *error = gt.string() + ": " + std::to_string(s->truth_.size()) + " boxes for " +
               std::to_string(s->files_.size()) + " frames";
      return nullptr;
    }
  }
  return s;
}

std::unique_ptr<ImageSequence> ImageSequence::OpenVideo(const std::string& path,
                                                        const GreyScaling& scaling,
                                                        std::string* error) {
  auto s = std::unique_ptr<ImageSequence>(new ImageSequence);
  s->scaling_ = scaling;
  s->video_path_ = path;
  s->video_ = std::make_unique<cv::VideoCapture>();
  bool opened = false;
  try {
    // FFmpeg only: letting OpenCV try every backend on a file that is no video also runs
    // GStreamer and camera probes, which print warnings and leak (LeakSanitizer, libusb).
    opened = s->video_->open(path, cv::CAP_FFMPEG);
  } catch (const cv::Exception&) {
    opened = false;
  }
  if (!opened) {
    *error = path + ": not a video OpenCV can open (and not a directory of images)";
    return nullptr;
  }
  // Count the frames by grabbing them (a container's own count can be wrong), then rewind.
  std::size_t n = 0;
  while (s->video_->grab()) ++n;
  if (n == 0) {
    *error = path + ": a video without a single frame";
    return nullptr;
  }
  s->video_->open(path, cv::CAP_FFMPEG);
  for (std::size_t i = 0; i < n; ++i) {
    char name[64];
    std::snprintf(name, sizeof(name), "%s#%zu", path.c_str(), i + 1);
    s->files_.push_back(name);
  }
  return s;
}

bool ImageSequence::ReadRaw(std::size_t i, cv::Mat* raw, std::string* error) {
  const std::string& f = files_.at(i);
  if (video_) {  // frames in order; going back reopens the file and skips ahead
    if (i < next_frame_) {
      video_->open(video_path_, cv::CAP_FFMPEG);
      next_frame_ = 0;
    }
    for (; next_frame_ < i; ++next_frame_) video_->grab();
    if (!video_->read(*raw)) raw->release();
    ++next_frame_;
    if (raw->empty()) {
      *error = f + ": cannot decode this frame of the video";
      return false;
    }
  } else {
    *raw = cv::imread(f, cv::IMREAD_ANYDEPTH | cv::IMREAD_ANYCOLOR);
  }
  if (raw->empty()) {
    *error = f + ": cannot read the image (missing, empty or not an image)";
    return false;
  }
  if (size_.empty()) size_ = raw->size();
  if (raw->size() != size_) {
    *error = f + ": " + std::to_string(raw->cols) + "x" + std::to_string(raw->rows) +
             ", but the sequence's first frame is " + std::to_string(size_.width) + "x" +
             std::to_string(size_.height);
    return false;
  }
  return true;
}

bool ImageSequence::To8Bit(const std::string& f, cv::Mat image, cv::Mat* out, std::string* error) {
  if (image.depth() == CV_16U) {  // radiometric: a fixed range, or the first frame's own
    if (!scaling_.low || !scaling_.high) {
      double lo = 0, hi = 0;
      cv::minMaxLoc(image.reshape(1), &lo, &hi);
      scaling_.low = lo, scaling_.high = std::max(hi, lo + 1);
    }
    const double scale = 255.0 / (*scaling_.high - *scaling_.low);
    image.convertTo(*out, CV_8U, scale, -*scaling_.low * scale);
    return true;
  }
  if (image.depth() == CV_8U) {
    *out = image;
    return true;
  }
  *error = f + ": neither 8- nor 16-bit";
  return false;
}

bool ImageSequence::Read(std::size_t i, cv::Mat* grey, std::string* error) {
  cv::Mat raw, one;
  if (!ReadRaw(i, &raw, error)) return false;
  if (raw.channels() == 3)
    cv::cvtColor(raw, one, cv::COLOR_BGR2GRAY);
  else if (raw.channels() == 4)
    cv::cvtColor(raw, one, cv::COLOR_BGRA2GRAY);
  else
    one = raw;
  return To8Bit(files_[i], one, grey, error);
}

bool ImageSequence::ReadColour(std::size_t i, cv::Mat* bgr, std::string* error) {
  cv::Mat raw, eight;
  if (!ReadRaw(i, &raw, error) || !To8Bit(files_[i], raw, &eight, error)) return false;
  if (eight.channels() == 1)
    cv::cvtColor(eight, *bgr, cv::COLOR_GRAY2BGR);
  else if (eight.channels() == 4)
    cv::cvtColor(eight, *bgr, cv::COLOR_BGRA2BGR);
  else
    *bgr = eight;
  return true;
}

}  // namespace pptrack
