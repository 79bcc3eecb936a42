#include "pipeline/surveil/surveillance.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "pipeline/text_lines.hpp"

namespace pptrack {

bool ReadTagStream(const std::string& path, std::vector<TagFix>* fixes, std::string* error) {
  fixes->clear();
  auto fix = [&](int line_no, std::string line) {
    const std::size_t hash = line.find('#');
    if (hash != std::string::npos) line.erase(hash);
    std::replace(line.begin(), line.end(), ',', ' ');
    std::istringstream ss(line);
    TagFix f;
    std::string rest;
    if (!(ss >> f.t)) {
      if (line.find_first_not_of(" \t\r") == std::string::npos) return true;  // blank
      *error = LineError(path, line_no, "expected t, tag, x, y");
      return false;
    }
    float x = 0, y = 0;
    if (!(ss >> f.tag >> x >> y) || (ss >> rest) || !std::isfinite(f.t) || !std::isfinite(x) ||
        !std::isfinite(y)) {
      *error = LineError(path, line_no, "expected t, tag, x, y");
      return false;
    }
    if (!fixes->empty() && f.t < fixes->back().t) {
      *error = LineError(path, line_no, "time goes back");
      return false;
    }
    f.xy = {x, y};
    fixes->push_back(f);
    return true;
  };
  return ReadLines(path, fix, error);
}

std::vector<TagFix> TagsAt(const std::vector<TagFix>& fixes, double t, double max_age) {
  std::map<std::string, TagFix> latest;
  for (const TagFix& f : fixes)
    if (f.t <= t && f.t >= t - max_age) latest[f.tag] = f;
  std::vector<TagFix> out;
  for (const auto& kv : latest) out.push_back(kv.second);
  return out;
}

std::vector<LocalisedPerson> MergeSightings(const std::vector<CameraSighting>& s, float radius) {
  std::vector<LocalisedPerson> people;
  for (const CameraSighting& c : s) {
    LocalisedPerson p;
    p.xy = c.xy;
    p.sightings = {c};
    people.push_back(p);
  }
  // Repeatedly merge the closest pair of people seen by disjoint cameras within the radius.
  for (;;) {
    float best = radius;
    int bi = -1, bj = -1;
    for (std::size_t i = 0; i < people.size(); ++i)
      for (std::size_t j = i + 1; j < people.size(); ++j) {
        const float d = (people[i].xy - people[j].xy).norm();
        if (d >= best) continue;
        bool shared = false;
        for (const auto& a : people[i].sightings)
          for (const auto& b : people[j].sightings) shared |= a.camera == b.camera;
        if (!shared) best = d, bi = int(i), bj = int(j);
      }
    if (bi < 0) break;
    LocalisedPerson& a = people[std::size_t(bi)];
    a.sightings.insert(a.sightings.end(), people[std::size_t(bj)].sightings.begin(),
                       people[std::size_t(bj)].sightings.end());
    Eigen::Vector2f sum(0, 0);
    for (const auto& c : a.sightings) sum += c.xy;
    a.xy = sum / float(a.sightings.size());
    people.erase(people.begin() + bj);
  }
  return people;
}

void IdentifyIntruders(std::vector<LocalisedPerson>* people, const std::vector<TagFix>& tags,
                       float radius) {
  struct Pair {
    float d;
    std::size_t p, t;
  };
  std::vector<Pair> pairs;
  for (std::size_t p = 0; p < people->size(); ++p)
    for (std::size_t t = 0; t < tags.size(); ++t) {
      const float d = ((*people)[p].xy - tags[t].xy).norm();
      if (d <= radius) pairs.push_back({d, p, t});
    }
  std::sort(pairs.begin(), pairs.end(), [](const Pair& a, const Pair& b) { return a.d < b.d; });
  std::vector<bool> p_used(people->size()), t_used(tags.size());
  for (LocalisedPerson& p : *people) p.tag.clear();
  for (const Pair& q : pairs) {
    if (p_used[q.p] || t_used[q.t]) continue;
    p_used[q.p] = t_used[q.t] = true;
    (*people)[q.p].tag = tags[q.t].tag;
  }
  for (LocalisedPerson& p : *people) p.intruder = p.tag.empty();
}

namespace {

// A colour model as "model": [bins], which must be a histogram (bins >= 0, sum 1).
bool ModelFromJson(const nlohmann::json& j, const std::string& what, ColorHistogram* model,
                   std::string* error) {
  const auto& m = j.contains("model") ? j["model"] : nlohmann::json();
  if (!m.is_array() || m.size() != std::size_t(ColorHistogram::kBins)) {
    *error =
        what + ": \"model\" is not an array of " + std::to_string(ColorHistogram::kBins) + " bins";
    return false;
  }
  double sum = 0;
  for (std::size_t i = 0; i < m.size(); ++i) {
    if (!m[i].is_number() || !(m[i].get<double>() >= 0) || !std::isfinite(m[i].get<double>())) {
      *error = what + ": model bin " + std::to_string(i) + " is not a number >= 0";
      return false;
    }
    model->bins[i] = m[i].get<float>();
    sum += model->bins[i];
  }
  if (std::abs(sum - 1) > 1e-3) {
    *error = what + ": the model's bins sum to " + std::to_string(sum) + ", not 1";
    return false;
  }
  model->mass = 1;
  return true;
}

// The message's object and its version; false + *error otherwise.
bool VersionedObject(const std::string& text, const std::string& what, int version,
                     nlohmann::json* j, std::string* error) {
  *j = nlohmann::json::parse(text, nullptr, false);
  if (j->is_discarded() || !j->is_object()) {
    *error = what + ": not a JSON object";
    return false;
  }
  if (!j->contains("version") || !(*j)["version"].is_number_integer()) {
    *error = what + ": no integer \"version\"";
    return false;
  }
  if ((*j)["version"].get<long long>() != version) {
    *error = what + ": version " + std::to_string((*j)["version"].get<long long>()) +
             ", this build reads version " + std::to_string(version);
    return false;
  }
  return true;
}

/// Numbers a message may hold: a time [s] within ±1e10, a floor position [m] within ±10 km
/// (1e30 m overflowed the hand-off error into `inf`, 1e39 the float it is kept in).
bool FiniteNumbers(const nlohmann::json& j, const std::string& what,
                   std::initializer_list<const char*> keys, std::string* error) {
  for (const char* k : keys) {
    const bool time = std::string(k) == "t";
    const double limit = time ? 1e10 : 1e4;
    if (!j.contains(k) || !j[k].is_number() || !std::isfinite(j[k].get<double>())) {
      *error = what + ": \"" + k + "\" is not a finite number";
      return false;
    }
    if (std::abs(j[k].get<double>()) > limit) {
      *error = what + ": \"" + k + "\" is out of range (" +
               (time ? "|t| <= 1e10 s" : "|x|, |y| <= 1e4 m") + ")";
      return false;
    }
  }
  return true;
}

std::vector<float> Bins(const ColorHistogram& h) { return {h.bins.begin(), h.bins.end()}; }

}  // namespace

std::string SightingsToJson(const SightingsMessage& m) {
  nlohmann::json j;
  j["version"] = SightingsMessage::kVersion;
  j["camera"] = m.camera;
  j["frame"] = m.frame;
  j["t"] = m.t;
  j["sightings"] = nlohmann::json::array();
  for (const auto& s : m.sightings)
    j["sightings"].push_back({{"box", {s.box.x, s.box.y, s.box.width, s.box.height}},
                              {"x", s.xy.x()},
                              {"y", s.xy.y()},
                              {"model", Bins(s.model)}});
  return j.dump();
}

bool SightingsFromJson(const std::string& text, SightingsMessage* m, std::string* error) {
  nlohmann::json j;
  const std::string what = "detections";
  if (!VersionedObject(text, what, SightingsMessage::kVersion, &j, error) ||
      !FiniteNumbers(j, what, {"t"}, error))
    return false;
  if (!j.contains("camera") || !j["camera"].is_string() || !j.contains("frame") ||
      !j["frame"].is_number_integer() || !j.contains("sightings") || !j["sightings"].is_array()) {
    *error = what + ": needs \"camera\" (string), \"frame\" (integer), \"sightings\" (array)";
    return false;
  }
  SightingsMessage out;
  out.camera = j["camera"].get<std::string>();
  out.frame = j["frame"].get<long long>();
  out.t = j["t"].get<double>();
  for (std::size_t i = 0; i < j["sightings"].size(); ++i) {
    const auto& e = j["sightings"][i];
    const std::string w = what + " sighting " + std::to_string(i);
    if (!e.is_object() || !FiniteNumbers(e, w, {"x", "y"}, error)) {
      if (!e.is_object()) *error = w + ": not an object";
      return false;
    }
    const auto& b = e.contains("box") ? e["box"] : nlohmann::json();
    if (!b.is_array() || b.size() != 4) {
      *error = w + ": \"box\" is not [x, y, width, height]";
      return false;
    }
    CameraSighting s;
    float v[4];
    for (int k = 0; k < 4; ++k) {
      if (!b[k].is_number() || !std::isfinite(b[k].get<double>())) {
        *error = w + ": a box value is not a finite number";
        return false;
      }
      v[k] = b[k].get<float>();
    }
    if (!(v[2] > 0) || !(v[3] > 0)) {
      *error = w + ": the box's width and height must be > 0";
      return false;
    }
    s.box = {v[0], v[1], v[2], v[3]};
    s.camera = out.camera;
    s.xy = {e["x"].get<float>(), e["y"].get<float>()};
    if (!ModelFromJson(e, w, &s.model, error)) return false;
    out.sightings.push_back(s);
  }
  *m = std::move(out);
  return true;
}

std::string TagFixToJson(const TagFix& f) {
  return nlohmann::json{
      {"version", kTagMessageVersion}, {"t", f.t}, {"tag", f.tag}, {"x", f.xy.x()}, {"y", f.xy.y()}}
      .dump();
}

bool TagFixFromJson(const std::string& text, TagFix* f, std::string* error) {
  nlohmann::json j;
  if (!VersionedObject(text, "tag", kTagMessageVersion, &j, error) ||
      !FiniteNumbers(j, "tag", {"t", "x", "y"}, error))
    return false;
  if (!j.contains("tag") || !j["tag"].is_string() || j["tag"].get<std::string>().empty()) {
    *error = "tag: no \"tag\" name";
    return false;
  }
  f->t = j["t"].get<double>();
  f->tag = j["tag"].get<std::string>();
  f->xy = {j["x"].get<float>(), j["y"].get<float>()};
  return true;
}

std::string HandOffToJson(const HandOff& h) {
  nlohmann::json j;
  j["version"] = HandOff::kVersion;
  j["t"] = h.t;
  j["x"] = h.xy.x();
  j["y"] = h.xy.y();
  j["camera"] = h.camera;
  j["model"] = Bins(h.model);
  return j.dump();
}

bool HandOffFromJson(const std::string& text, HandOff* h, std::string* error) {
  nlohmann::json j;
  if (!VersionedObject(text, "hand-off", HandOff::kVersion, &j, error) ||
      !FiniteNumbers(j, "hand-off", {"t", "x", "y"}, error))
    return false;
  if (!j.contains("camera") || !j["camera"].is_string()) {
    *error = "hand-off: no \"camera\" string";
    return false;
  }
  HandOff out;
  if (!ModelFromJson(j, "hand-off", &out.model, error)) return false;
  out.t = j["t"].get<double>();
  out.xy = {j["x"].get<float>(), j["y"].get<float>()};
  out.camera = j["camera"].get<std::string>();
  *h = out;
  return true;
}

}  // namespace pptrack
