#include "pipeline/report/mot_io.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>

#include "pipeline/text_lines.hpp"

namespace pptrack {
namespace {

/// Comma-separated fields of a line; empty fields kept.
std::vector<std::string> Split(const std::string& line) {
  std::vector<std::string> f;
  std::stringstream ss(line);
  for (std::string item; std::getline(ss, item, ',');) f.push_back(item);
  if (!line.empty() && line.back() == ',') f.push_back("");
  return f;
}

/// A whole field as a number that fits the float and int types it is stored in (a field with a
/// NUL byte or a value like 9e99 is malformed, not silently cut or overflowed: found by fuzzing).
bool Number(const std::string& s, double* v) {
  char* end = nullptr;
  *v = std::strtod(s.c_str(), &end);
  return !s.empty() && end == s.c_str() + s.size() && std::isfinite(*v) && std::fabs(*v) < 1e9;
}

bool Integer(double v) { return v == std::floor(v); }

/// Reads rows whose header starts with `header`; `row` turns the fields of one line into objects.
/// Field 0 is the frame and field `id_field` an id that may appear once per frame.
template <typename Row>
bool ReadCsv(const std::string& path, const std::string& header_text, std::size_t min_fields,
             std::size_t id_field, Row row, std::string* error) {
  bool read = false, header = false;
  std::map<std::pair<double, double>, int> line_of;  // (frame, id) → the line it is on
  auto line = [&](int n, const std::string& text) {
    read = true;
    if (n == 1) return header = text.rfind(header_text, 0) == 0;
    if (text.empty()) return true;
    const auto f = Split(text);
    std::vector<double> v(min_fields);
    bool ok = f.size() >= min_fields;
    for (std::size_t i = 0; ok && i < min_fields; ++i) ok = Number(f[i], &v[i]);
    if (!ok || !row(f, v)) {
      *error = LineError(path, n, "malformed row '" + text + "'");
      return false;
    }
    const auto [it, first] = line_of.emplace(std::make_pair(v[0], v[id_field]), n);
    if (first) return true;
    *error = LineError(path, n,
                       "id " + f[id_field] + " is twice in frame " + f[0] + " (also on line " +
                           std::to_string(it->second) + ")");
    return false;
  };
  const bool ok = ReadLines(path, line, error);
  if (!ok && (!read || header)) return false;  // cannot open, or a malformed row
  if (!header) {
    *error = LineError(path, 1, "expected the header '" + header_text + "...'");
    return false;
  }
  return true;
}

}  // namespace

std::string GroundTruthCsvHeader() { return "frame,t,id,x,y,height,visible,u,v,w,h"; }

std::string GroundTruthCsvRow(const GroundTruth& g) {
  char row[256];
  int n = std::snprintf(row, sizeof(row), "%d,%.6f,%d,%.4f,%.4f,%.3f,%.4f", g.frame, g.t, g.id,
                        g.position.x(), g.position.y(), g.height_m, g.visible_fraction);
  if (g.has_box)
    std::snprintf(row + n, sizeof(row) - n, ",%d,%d,%d,%d", g.u, g.v, g.w, g.h);
  else
    std::snprintf(row + n, sizeof(row) - n, ",,,,");  // no pixel of this person is visible
  return row;
}

bool ReadGroundTruthCsv(const std::string& path, float min_visible, std::vector<MotObject>* out,
                        std::string* error, BelowVisible below) {
  out->clear();
  return ReadCsv(
      path, "frame,t,id,x,y,height,visible", 7, 2,
      [&](const std::vector<std::string>&, const std::vector<double>& v) {
        if (v[0] < 0 || !Integer(v[0]) || !Integer(v[2]) || v[6] < 0 || v[6] > 1) return false;
        MotObject o;
        if (GroundTruthObject(int(v[0]), int(v[2]), Eigen::Vector2f(float(v[3]), float(v[4])),
                              float(v[6]), min_visible, below, &o))
          out->push_back(o);
        return true;
      },
      error);
}

bool ReadTracksCsv(const std::string& path, std::vector<MotObject>* out, std::string* error) {
  out->clear();
  return ReadCsv(
      path, "frame,id,x,y", 4, 1,
      [&](const std::vector<std::string>&, const std::vector<double>& v) {
        if (v[0] < 0 || !Integer(v[0]) || !Integer(v[1])) return false;
        out->push_back({int(v[0]), int(v[1]), Eigen::Vector2f(float(v[2]), float(v[3]))});
        return true;
      },
      error);
}

bool ReadMotChallengeBoxes(const std::string& path, std::map<int, std::vector<ImageBox>>* truth,
                           std::string* error, std::map<int, std::vector<ImageBox>>* ignore) {
  auto row = [&](int line_no, std::string line) {
    if (line.empty()) return true;
    std::replace(line.begin(), line.end(), ',', ' ');
    std::istringstream ss(line);
    double v[9];
    int got = 0;
    while (got < 9 && ss >> v[got]) ++got;
    if (got < 6) {
      *error = LineError(path, line_no, "expected frame,id,x,y,w,h[,conf,class,vis]");
      return false;
    }
    if (!(v[0] >= 0 && v[0] <= 1e8 && v[0] == std::floor(v[0])) ||
        !std::all_of(v + 1, v + got,
                     [](double x) { return std::isfinite(x) && std::abs(x) < 1e7; })) {
      *error = LineError(path, line_no,
                         "a frame number that is not a whole number in [0, 1e8], or a field out "
                         "of range");
      return false;
    }
    const bool considered = got < 8 || (v[6] == 1 && v[7] == 1);
    const bool distractor = got >= 8 && (v[7] == 2 || v[7] == 7 || v[7] == 8 || v[7] == 12);
    const ImageBox box{float(v[2] - 1), float(v[3] - 1), float(v[4]), float(v[5])};  // 1-based
    if (considered) (*truth)[int(v[0])].push_back(box);
    if (distractor && ignore) (*ignore)[int(v[0])].push_back(box);
    return true;
  };
  return ReadLines(path, row, error);
}

}  // namespace pptrack
