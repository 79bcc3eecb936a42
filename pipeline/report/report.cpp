// `pptrack report DIR`: one self-contained HTML page of a tracking run (issue 8).
#include "pipeline/report/report.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "pipeline/report/mot_io.hpp"
#include "pipeline/report/output.hpp"

namespace fs = std::filesystem;

namespace pptrack {
namespace {

std::string Escape(const std::string& s) {
  std::string out;
  out.reserve(s.size());
  for (char c : s) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

std::string Base64(const std::string& bytes) {
  static const char* kAlphabet = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  std::size_t i = 0;
  for (; i + 2 < bytes.size(); i += 3) {
    const unsigned v = (unsigned(std::uint8_t(bytes[i])) << 16) |
                       (unsigned(std::uint8_t(bytes[i + 1])) << 8) | std::uint8_t(bytes[i + 2]);
    out += kAlphabet[(v >> 18) & 63];
    out += kAlphabet[(v >> 12) & 63];
    out += kAlphabet[(v >> 6) & 63];
    out += kAlphabet[v & 63];
  }
  if (i + 1 == bytes.size()) {
    const unsigned v = unsigned(std::uint8_t(bytes[i])) << 16;
    out += kAlphabet[(v >> 18) & 63];
    out += kAlphabet[(v >> 12) & 63];
    out += "==";
  } else if (i + 2 == bytes.size()) {
    const unsigned v =
        (unsigned(std::uint8_t(bytes[i])) << 16) | (unsigned(std::uint8_t(bytes[i + 1])) << 8);
    out += kAlphabet[(v >> 18) & 63];
    out += kAlphabet[(v >> 12) & 63];
    out += kAlphabet[(v >> 6) & 63];
    out += '=';
  }
  return out;
}

std::optional<std::string> ReadBytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  if (!in) return std::nullopt;
  std::ostringstream s;
  s << in.rdbuf();
  if (in.bad()) return std::nullopt;
  return s.str();
}

/// An <img> holding the file, or nothing when it cannot be read.
std::string ImageTag(const fs::path& p, const std::string& alt, int* images) {
  const auto bytes = ReadBytes(p);
  if (!bytes || bytes->empty()) return {};
  const std::string ext = p.extension().string();
  const std::string type = ext == ".png" ? "image/png" : "image/jpeg";
  ++*images;
  return "<img alt=\"" + Escape(alt) + "\" src=\"data:" + type + ";base64," + Base64(*bytes) +
         "\">";
}

struct Point {
  float x, y;
};

struct TrackPath {
  std::vector<Point> points;
  bool target = false;
};

std::string Fixed(double v, int digits) {
  if (std::isnan(v)) return "undefined";  // e.g. MOTA without ground truth
  char b[64];
  std::snprintf(b, sizeof(b), "%.*f", digits, v);
  return b;
}

// A colour per track id (golden-angle hues), the target magenta.
std::string Colour(int id) {
  return "hsl(" + std::to_string(int(std::fmod(id * 137.508, 360.0))) + ",65%,42%)";
}

/// The confirmed tracks' paths on the floor (and the robot's, when it was driven), 1 m grid,
/// +y up, as inline SVG.
std::string TrajectorySvg(const std::map<int, TrackPath>& paths, const std::vector<Point>& robot) {
  float x0 = 1e9f, x1 = -1e9f, y0 = 1e9f, y1 = -1e9f;
  auto extend = [&](const Point& q) {
    x0 = std::min(x0, q.x), x1 = std::max(x1, q.x);
    y0 = std::min(y0, q.y), y1 = std::max(y1, q.y);
  };
  for (const auto& [id, p] : paths)
    for (const Point& q : p.points) extend(q);
  for (const Point& q : robot) extend(q);
  if (x0 > x1) return "<p>No confirmed track.</p>";
  x0 = std::floor(x0 - 0.5f), y0 = std::floor(y0 - 0.5f);
  x1 = std::ceil(x1 + 0.5f), y1 = std::ceil(y1 + 0.5f);
  const float w = 640, scale = std::min(w / (x1 - x0), 480.0f / (y1 - y0));
  const float h = (y1 - y0) * scale;
  auto X = [&](float x) { return Fixed((x - x0) * scale, 1); };
  auto Y = [&](float y) { return Fixed((y1 - y) * scale, 1); };
  std::string s = "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" + Fixed(w, 0) +
                  "\" height=\"" + Fixed(h, 0) + "\" viewBox=\"0 0 " + Fixed(w, 0) + " " +
                  Fixed(h, 0) + "\" class=\"traj\">";
  s += "<rect width=\"100%\" height=\"100%\" fill=\"#fafafa\"/>";
  for (float x = x0; x <= x1; x += 1)
    s += "<line x1=\"" + X(x) + "\" y1=\"0\" x2=\"" + X(x) + "\" y2=\"" + Fixed(h, 0) +
         "\" stroke=\"#ddd\"/>";
  for (float y = y0; y <= y1; y += 1)
    s += "<line x1=\"0\" y1=\"" + Y(y) + "\" x2=\"" + Fixed(w, 0) + "\" y2=\"" + Y(y) +
         "\" stroke=\"#ddd\"/>";
  if (!robot.empty()) {
    s += "<polyline fill=\"none\" stroke=\"#36c\" stroke-width=\"2\" stroke-dasharray=\"6 4\" "
         "points=\"";
    for (const Point& q : robot) s += X(q.x) + "," + Y(q.y) + " ";
    s += "\"/><text x=\"" + X(robot.back().x) + "\" y=\"" + Y(robot.back().y) +
         "\" font-size=\"12\" fill=\"#36c\">robot</text>";
  }
  // Others first, the target on top.
  for (int pass = 0; pass < 2; ++pass)
    for (const auto& [id, p] : paths) {
      if (p.target != (pass == 1) || p.points.empty()) continue;
      const std::string c = p.target ? "#d0d" : Colour(id);
      s += "<polyline fill=\"none\" stroke=\"" + c + "\" stroke-width=\"" +
           (p.target ? "3" : "1.5") + "\" points=\"";
      for (const Point& q : p.points) s += X(q.x) + "," + Y(q.y) + " ";
      const bool right = (p.points.back().x - x0) * scale > w - 70;  // keep the label inside
      s += "\"/><text x=\"" + X(p.points.back().x) + "\" y=\"" + Y(p.points.back().y) +
           (right ? "\" text-anchor=\"end" : "") + "\" font-size=\"12\" fill=\"" + c + "\">" +
           (p.target ? "target " : "") + std::to_string(id) + "</text>";
    }
  s += "<text x=\"4\" y=\"" + Fixed(h - 4, 0) + "\" font-size=\"11\" fill=\"#666\">grid 1 m; x " +
       Fixed(x0, 0) + "…" + Fixed(x1, 0) + " m, y " + Fixed(y0, 0) + "…" + Fixed(y1, 0) +
       " m</text></svg>";
  return s;
}

double Percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, std::size_t(q * double(v.size() - 1) + 0.5))];
}

/// What the report is made of: the summary and the paths read from a run's files.
struct RunData {
  RunSummary s;
  std::map<int, TrackPath> paths;     // confirmed tracks on the floor
  std::vector<Point> robot;           // the robot's poses (commands.jsonl of a --map run)
  std::optional<std::string> config;  // config.yaml
};

/// What a value of tracks.jsonl must be, as text for the error ("a number"); empty: it is.
std::string WrongType(const nlohmann::json& v, char kind) {
  const bool ok = kind == 'n'   ? v.is_number()
                  : kind == 'i' ? v.is_number_integer()
                  : kind == 'b' ? v.is_boolean()
                                : v.is_string();
  if (ok) return {};
  return std::string("is ") + v.type_name() + ", not " +
         (kind == 'n'   ? "a number"
          : kind == 'i' ? "a whole number"
          : kind == 'b' ? "true or false"
                        : "a string");
}

/// The keys the report reads from a line, each of its type when present (pptrack writes them
/// so); false + *why ("\"t\" is null, not a number") for the first that is not.
bool LineTypesOk(const nlohmann::json& j, std::string* why) {
  static const std::pair<const char*, char> kFrame[] = {
      {"frame", 'i'}, {"t", 'n'},           {"detections", 'i'}, {"target", 'i'},
      {"alert", 'b'}, {"target_lost", 'b'}, {"latency_ms", 'n'}, {"dropped", 'i'}};
  static const std::pair<const char*, char> kTrack[] = {
      {"id", 'i'}, {"x", 'n'}, {"y", 'n'}, {"state", 's'}, {"is_target", 'b'}};
  for (const auto& [key, kind] : kFrame)
    if (j.contains(key))
      if (const std::string w = WrongType(j[key], kind); !w.empty())
        return *why = std::string("\"") + key + "\" " + w, false;
  if (j.contains("tracks") && j["tracks"].is_array())
    for (const auto& tr : j["tracks"])
      for (const auto& [key, kind] : kTrack)
        if (tr.is_object() && tr.contains(key))
          if (const std::string w = WrongType(tr[key], kind); !w.empty())
            return *why = std::string("a track's \"") + key + "\" " + w, false;
  return true;
}

// tracks.jsonl: frames, failures, the target, tracks' paths, stage times and latency.
bool ReadTracksJsonl(const fs::path& dir, RunData* d, std::string* error) {
  std::ifstream jsonl(dir / "tracks.jsonl");
  if (!jsonl) {
    *error = (dir / "tracks.jsonl").string() +
             ": cannot be read (is this the output directory of pptrack track?)";
    return false;
  }
  RunSummary& s = d->s;
  std::map<int, TrackPath>& paths = d->paths;
  static const char* kStages[] = {"voxel",     "ground",   "cluster", "subcluster", "hog",
                                  "detection", "tracking", "map",     "total"};
  std::map<std::string, std::vector<double>> times;
  std::set<int> confirmed;
  double first_t = NAN, last_t = NAN;
  long detections = 0;
  int line_number = 0;
  for (std::string line; std::getline(jsonl, line);) {
    ++line_number;
    if (line.empty()) continue;
    const nlohmann::json j = nlohmann::json::parse(line, nullptr, false);
    if (j.is_discarded() || !j.is_object() || !j.contains("frame")) {
      ++s.unreadable_lines;
      continue;
    }
    if (std::string why; !LineTypesOk(j, &why)) {
      *error = (dir / "tracks.jsonl").string() + ":" + std::to_string(line_number) + ": " + why;
      return false;
    }
    ++s.frames;
    if (j.contains("error")) ++s.failed_frames;
    if (!j.contains("tracks") || !j["tracks"].is_array()) continue;  // an unread frame
    const double t = j.value("t", NAN);
    if (std::isfinite(t)) {
      if (!std::isfinite(first_t)) first_t = t;
      last_t = t;
    }
    detections += j.value("detections", 0);
    const int target = j.value("target", -1);
    if (target > 0) {
      if (s.target_chosen_frame < 0) s.target_chosen_frame = s.frames - 1;
      if (std::find(s.target_ids.begin(), s.target_ids.end(), target) == s.target_ids.end())
        s.target_ids.push_back(target);
    }
    if (s.target_chosen_frame >= 0 && j.value("target_lost", false)) ++s.target_lost_frames;
    if (j.value("alert", false)) ++s.alert_frames;
    bool target_tracked = false;
    for (const auto& tr : j["tracks"]) {
      if (!tr.is_object()) continue;
      const std::string state = tr.value("state", "");
      if (state != "confirmed" && state != "occluded") continue;
      const int id = tr.value("id", -1);
      const float x = tr.value("x", NAN), y = tr.value("y", NAN);
      const bool is_target = tr.value("is_target", false);
      confirmed.insert(id);
      target_tracked |= is_target;
      TrackPath& p = paths[id];
      p.target |= is_target;
      if (std::isfinite(x) && std::isfinite(y) &&
          (p.points.empty() || std::hypot(x - p.points.back().x, y - p.points.back().y) > 0.05f))
        p.points.push_back({x, y});
    }
    s.target_tracked_frames += target_tracked;
    if (j.contains("latency_ms") && j["latency_ms"].is_number())
      times["latency"].push_back(j["latency_ms"].get<double>());
    if (j.contains("dropped") && j["dropped"].is_number_integer())
      s.dropped_frames = std::max<long>(s.dropped_frames, j["dropped"].get<long>());
    if (j.contains("ms") && j["ms"].is_object())
      for (const char* k : kStages)
        if (j["ms"].contains(k) && j["ms"][k].is_number())
          times[k].push_back(j["ms"][k].get<double>());
  }
  if (s.frames == 0) {
    *error = (dir / "tracks.jsonl").string() + ": no frame in it";
    return false;
  }
  s.people = int(confirmed.size());
  if (std::isfinite(first_t)) s.duration_s = last_t - first_t;
  if (s.target_chosen_frame >= 0)
    s.target_kept = double(s.target_tracked_frames) / double(s.frames - s.target_chosen_frame);
  s.detections_per_frame = double(detections) / s.frames;
  for (const char* k : kStages) {
    const auto it = times.find(k);
    if (it == times.end() || it->second.empty()) continue;
    double sum = 0;
    for (double v : it->second) sum += v;
    s.stages.push_back({k, Percentile(it->second, 0.5), Percentile(it->second, 0.95),
                        sum / double(it->second.size())});
  }
  if (const auto it = times.find("latency"); it != times.end() && !it->second.empty()) {
    double sum = 0;
    for (double v : it->second) sum += v;
    s.latency = StageSummary{"latency", Percentile(it->second, 0.5), Percentile(it->second, 0.95),
                             sum / double(it->second.size())};
  }
  return true;
}

// commands.jsonl of a --map run: the robot's pose per frame (moves under 5 cm left out).
std::vector<Point> ReadRobotPath(const fs::path& dir) {
  std::vector<Point> robot;
  if (std::ifstream commands(dir / "commands.jsonl"); commands) {
    for (std::string line; std::getline(commands, line);) {
      const nlohmann::json j = nlohmann::json::parse(line, nullptr, false);
      if (j.is_discarded() || !j.is_object() || !j.contains("robot") || !j["robot"].is_array() ||
          j["robot"].size() < 2 || !j["robot"][0].is_number() || !j["robot"][1].is_number())
        continue;
      const Point q{j["robot"][0].get<float>(), j["robot"][1].get<float>()};
      if (std::isfinite(q.x) && std::isfinite(q.y) &&
          (robot.empty() || std::hypot(q.x - robot.back().x, q.y - robot.back().y) > 0.05f))
        robot.push_back(q);
    }
  }
  return robot;
}

// CLEAR MOT / IDF1 when the run has ground truth (as `pptrack eval`).
void Evaluate(const fs::path& dir, RunSummary* summary) {
  RunSummary& s = *summary;
  if (fs::exists(dir / "gt.csv") && fs::exists(dir / "tracks_mot.csv")) {
    std::vector<MotObject> gt, hyp;
    std::string e;
    if (ReadGroundTruthCsv((dir / "gt.csv").string(), 0.25f, &gt, &e) &&
        ReadTracksCsv((dir / "tracks_mot.csv").string(), &hyp, &e))
      s.mot = EvaluateMot(gt, hyp, 0.5f);
    else
      s.missing.push_back("evaluation (" + e + ")");
  }
}

// The page's head, the summary figures.
void AddSummary(const std::string& dir_name, const fs::path& dir, const RunSummary& s,
                std::string* page) {
  std::string& h = *page;
  h += "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">";
  h += "<title>pptrack run: " + Escape(s.input.empty() ? dir_name : s.input) + "</title>";
  h += "<style>body{font:14px/1.4 sans-serif;margin:24px;color:#222;max-width:1400px}"
       "h1{font-size:22px}h2{font-size:17px;margin-top:22px;border-bottom:1px solid #ccc}"
       "table{border-collapse:collapse}td,th{padding:3px 10px;text-align:right;"
       "border-bottom:1px solid #eee}td:first-child,th:first-child{text-align:left}"
       ".figs{display:flex;gap:24px;flex-wrap:wrap}.figs .fig{flex:0 0 auto}"
       ".kpi{display:flex;gap:12px;flex-wrap:wrap}.kpi div{background:#f3f3f6;padding:8px 12px;"
       "border-radius:6px}.kpi b{display:block;font-size:20px}"
       ".strip{display:flex;gap:8px;overflow-x:auto}.strip figure{margin:0}"
       ".strip img{height:150px}figcaption{font-size:12px;color:#555}"
       ".fig img{max-width:640px}.bar{background:#69c;height:10px;display:inline-block}"
       ".warn{color:#a40}pre{background:#f6f6f6;padding:8px;font-size:12px}</style></head>"
       "<body>\n";
  h += "<h1>pptrack run: " + Escape(s.input.empty() ? "(input not recorded)" : s.input) + "</h1>";
  h += "<p>Results in <code>" + Escape(fs::absolute(dir).string()) + "</code>.</p>";
  if (s.unreadable_lines)
    h += "<p class=\"warn\">" + std::to_string(s.unreadable_lines) +
         " line(s) of tracks.jsonl are not a frame (a run stopped while writing?) and are left "
         "out.</p>";
  auto kpi = [&](const std::string& name, const std::string& value) {
    h += "<div><b>" + Escape(value) + "</b>" + Escape(name) + "</div>";
  };
  h += "<h2 id=\"summary\">Summary</h2><div class=\"kpi\" id=\"kpi\">";
  kpi("frames", std::to_string(s.frames));
  kpi("failed frames", std::to_string(s.failed_frames));
  kpi("seconds of input", Fixed(s.duration_s, 1));
  kpi("people (confirmed)", std::to_string(s.people));
  std::string targets;
  for (int id : s.target_ids) targets += (targets.empty() ? "" : ", ") + std::to_string(id);
  kpi("target id", targets.empty() ? "none" : targets);
  kpi("target kept", s.target_chosen_frame < 0 ? "-" : Fixed(100 * s.target_kept, 1) + " %");
  kpi("frames target lost", std::to_string(s.target_lost_frames));
  kpi("detections / frame", Fixed(s.detections_per_frame, 2));
  for (const StageSummary& st : s.stages)
    if (st.stage == "total") kpi("ms / frame (median)", Fixed(st.median_ms, 1));
  if (s.latency) {
    kpi("latency ms (median, live)", Fixed(s.latency->median_ms, 1));
    kpi("frames dropped (live)", std::to_string(s.dropped_frames));
  }
  h += "</div>";
}

// The evaluation and the time per stage, side by side.
void AddTables(const RunSummary& s, std::string* page) {
  std::string& h = *page;
  h += "<div class=\"figs\">";  // evaluation and timings side by side
  if (s.mot) {
    const MotMetrics& m = *s.mot;
    h += "<div class=\"fig\"><h2 id=\"evaluation\">Evaluation against the ground "
         "truth</h2><table><tr><th>metric</th>"
         "<th>value</th></tr>";
    auto row = [&](const std::string& k, const std::string& v) {
      h += "<tr><td>" + k + "</td><td>" + v + "</td></tr>";
    };
    row("MOTA", Fixed(m.mota, 3));
    row("MOTP [m]", Fixed(m.motp_m, 3));
    row("IDF1", Fixed(m.idf1, 3));
    row("identity switches", std::to_string(m.id_switches));
    row("false positives", std::to_string(m.false_positives));
    row("misses", std::to_string(m.misses));
    row("mostly tracked / partially / mostly lost", std::to_string(m.mostly_tracked) + " / " +
                                                        std::to_string(m.partially_tracked) +
                                                        " / " + std::to_string(m.mostly_lost));
    h += "</table><p>As <code>pptrack eval</code>: matched within 0.50 m on the floor;<br>ground "
         "truth under 25 % visible is an ignore region (" +
         std::to_string(m.ignored) + " track points on one).</p></div>";
  }
  if (!s.stages.empty()) {
    double top = 0;
    for (const StageSummary& st : s.stages) top = std::max(top, st.p95_ms);
    h += "<div class=\"fig\"><h2 id=\"timings\">Time per "
         "stage</h2><table><tr><th>stage</th><th>median [ms]</th>"
         "<th>95th pct [ms]</th><th>mean [ms]</th><th></th></tr>";
    for (const StageSummary& st : s.stages)
      h += "<tr><td>" + st.stage + "</td><td>" + Fixed(st.median_ms, 2) + "</td><td>" +
           Fixed(st.p95_ms, 2) + "</td><td>" + Fixed(st.mean_ms, 2) +
           "</td><td style=\"text-align:left\"><span class=\"bar\" style=\"width:" +
           Fixed(top > 0 ? 160 * st.median_ms / top : 0, 0) + "px\"></span></td></tr>";
    h += "</table><p>Wall time on the machine that ran it.</p></div>";
  }
  h += "</div>";
}

// The target's similarity, the trajectories and the map.
void AddPlots(const fs::path& dir, RunData* d, std::string* page) {
  std::string& h = *page;
  RunSummary& s = d->s;
  h += "<h2 id=\"plots\">Similarity and trajectories</h2><div class=\"figs\">";
  const std::string sim = ImageTag(dir / "similarity.png", "similarity plot", &s.images);
  if (sim.empty()) s.missing.push_back("similarity.png");
  h += "<div class=\"fig\">" + (sim.empty() ? "<p>No similarity.png.</p>" : sim) +
       "<figcaption>The target's joint similarity (Eq. 19) and its motion, colour and HOG "
       "terms.</figcaption></div>";
  h += "<div class=\"fig\">" + TrajectorySvg(d->paths, d->robot) +
       "<figcaption>Confirmed tracks on the floor (world frame); the target thick magenta" +
       (d->robot.empty() ? "" : ", the robot dashed blue") + ".</figcaption></div>";
  const std::string map = ImageTag(dir / "map.png", "floor map", &s.images);
  if (!map.empty())
    h += "<div class=\"fig\">" + map +
         "<figcaption>OctoMap floor grid: robot (blue), target (red), plan (green), search points "
         "(orange).</figcaption></div>";
  else
    s.missing.push_back("map.png (run with --map)");
  h += "</div>";
}

// The annotated frames of --snapshots, and the configuration.
void AddFramesAndConfig(const fs::path& dir, RunData* d, std::string* page) {
  std::string& h = *page;
  RunSummary& s = d->s;
  std::error_code ec;
  std::vector<fs::path> shots;
  if (fs::is_directory(dir / "frames", ec))
    for (const auto& e : fs::directory_iterator(dir / "frames", ec))
      if (e.path().filename().string().rfind("frame_", 0) == 0) shots.push_back(e.path());
  std::sort(shots.begin(), shots.end());
  h += "<h2 id=\"frames\">Frames</h2>";
  if (shots.empty()) {
    s.missing.push_back("frames/ (track --snapshots)");
    h += "<p>No annotated frames (track --snapshots 0).</p>";
  } else {
    h += "<div class=\"strip\">";
    for (const fs::path& p : shots) {
      const std::string name = p.stem().string();
      const std::string frame = std::to_string(std::atoi(name.c_str() + 6));
      const std::string tag = ImageTag(p, "frame " + frame, &s.images);
      if (!tag.empty())
        h += "<figure>" + tag + "<figcaption>frame " + frame + "</figcaption></figure>";
    }
    h += "</div>";
  }
  if (d->config)
    h += "<h2 id=\"config\">Configuration</h2><details><summary>config.yaml (repeat the run with "
         "<code>pptrack track INPUT --config config.yaml</code>)</summary><pre>" +
         Escape(*d->config) + "</pre></details>";
  // The page records how many of its images the browser decoded (a test reads it).
  h += "\n<script>window.addEventListener('load',function(){var im=document.images,n=0;"
       "for(var i=0;i<im.length;i++)if(im[i].complete&&im[i].naturalWidth>0)n++;"
       "document.body.setAttribute('data-images',im.length);"
       "document.body.setAttribute('data-images-loaded',n);});</script>\n";
  h += "</body></html>\n";
}

}  // namespace

bool WriteRunReport(const std::string& dir_name, const std::string& html, RunSummary* summary,
                    std::string* error) {
  const fs::path dir(dir_name);
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) {
    *error = dir_name + ": no such directory (the output directory of pptrack track)";
    return false;
  }
  RunData d;
  d.config = ReadBytes(dir / "config.yaml");
  if (d.config) {
    std::istringstream in(*d.config);
    for (std::string line; std::getline(in, line);)
      if (line.rfind("# input: ", 0) == 0) d.s.input = line.substr(9, line.find("  (") - 9);
  }
  if (!ReadTracksJsonl(dir, &d, error)) return false;
  d.robot = ReadRobotPath(dir);
  Evaluate(dir, &d.s);
  std::string h;
  AddSummary(dir_name, dir, d.s, &h);
  AddTables(d.s, &h);
  AddPlots(dir, &d, &h);
  AddFramesAndConfig(dir, &d, &h);
  if (!WriteTextFile(html, h, error)) return false;
  *summary = std::move(d.s);
  return true;
}

}  // namespace pptrack
