#pragma once
/// @file Image sequences for the image-space branches (thermal): a directory of PNG / JPEG / BMP
/// frames in name order — or its `img/` folder, the tracking benchmarks' layout — with
/// `groundtruth_rect.txt` (OTB: one `x,y,w,h` line per frame, comma- or whitespace-separated)
/// or `groundtruth.txt` (VOT: the same or one polygon x1,y1,…,x4,y4 per line, read as its
/// bounding box) when there is one; or a video file (anything cv::VideoCapture decodes).
#include <memory>
#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <vector>

#include "people/mean_shift.hpp"
#include "people/pose.hpp"
#include "pipeline/image_run.hpp"

namespace cv {
class VideoCapture;
}

namespace pptrack {

/// @brief How 16-bit (radiometric) frames become 8-bit grey.
struct GreyScaling {
  /// The raw range mapped to 0–255: fixed when both are set, else each sequence's own minimum
  /// and maximum over its first frame (then kept for the whole sequence).
  std::optional<double> low, high;
};

/// @brief Reads `groundtruth_rect.txt` / VOT's `groundtruth.txt`: one box a line, 4 numbers
/// (x,y,w,h) or 8 (a VOT polygon: its corners' bounding box), commas or white space, all NaN for
/// a frame without the target; false + *error naming the line otherwise.
bool ReadGroundTruthRects(const std::string& path, std::vector<ImageBox>* boxes,
                          std::string* error);

/// @brief Writes boxes in the same format (`x,y,w,h` lines).
bool WriteGroundTruthRects(const std::string& path, const std::vector<ImageBox>& boxes,
                           std::string* error);

/// @brief A sequence in the layout ImageSequence::Open reads: `dir`/img/00000001.png, ... and
/// `dir`/groundtruth_rect.txt; false + *error naming what could not be written.
bool WriteImageSequence(const std::string& dir, const std::vector<cv::Mat>& frames,
                        const std::vector<ImageBox>& truth, std::string* error);

/// @brief The silhouette images of each labelled sub-folder of `dir` (label = the folder's name,
/// folders and files in name order) as Hu-moment features (thermal-tracking.txt §3.2); false +
/// *error naming the image that is unreadable or shows no warm silhouette.
bool ReadLabelledPoses(const std::string& dir, std::vector<std::string>* labels,
                       std::vector<HuFeature>* features, std::string* error);

/// @brief A sequence's frame files and ground truth; frames are read one at a time.
class ImageSequence {
 public:
  /// @brief nullptr + *error when `dir` holds no image, or its ground truth does not have one
  /// box of 4 numbers per frame. A regular file is opened as a video (no ground truth); its
  /// frames are named `FILE#N`.
  static std::unique_ptr<ImageSequence> Open(const std::string& dir, const GreyScaling& scaling,
                                             std::string* error);
  ~ImageSequence();
  std::size_t size() const { return files_.size(); }
  const std::string& file(std::size_t i) const { return files_[i]; }
  /// @brief The ground truth, empty when the sequence has none.
  const std::vector<ImageBox>& truth() const { return truth_; }
  /// @brief Frame i as 8-bit grey (colour converted, 16-bit scaled). False + *error naming the
  /// file when it cannot be read, is empty, or differs in size from the first frame. A video is
  /// fastest read in order (going back reopens it).
  bool Read(std::size_t i, cv::Mat* grey, std::string* error);
  /// @brief Frame i as 8-bit BGR (grey frames repeated in the three channels), the same checks.
  bool ReadColour(std::size_t i, cv::Mat* bgr, std::string* error);

 private:
  ImageSequence();
  static std::unique_ptr<ImageSequence> OpenVideo(const std::string& path,
                                                  const GreyScaling& scaling, std::string* error);
  bool ReadRaw(std::size_t i, cv::Mat* raw, std::string* error);
  bool To8Bit(const std::string& f, cv::Mat image, cv::Mat* out, std::string* error);
  std::unique_ptr<cv::VideoCapture> video_;  // set for a video file
  std::string video_path_;
  std::size_t next_frame_ = 0;
  std::vector<std::string> files_;
  std::vector<ImageBox> truth_;
  GreyScaling scaling_;
  cv::Size size_;
};

/// @brief A sequence as the frames of an image branch: grey (thermal) or BGR (fixed cameras),
/// stamped with their index.
class SequenceImages final : public ImageSource {
 public:
  SequenceImages(ImageSequence& sequence, bool colour) : seq_(sequence), colour_(colour) {}
  std::size_t size() const override { return seq_.size(); }
  bool Read(std::size_t i, ImageFrame* frame, std::string* error) override {
    frame->stamp = double(i);
    return colour_ ? seq_.ReadColour(i, &frame->image, error) : seq_.Read(i, &frame->image, error);
  }

 private:
  ImageSequence& seq_;
  bool colour_;
};

}  // namespace pptrack
