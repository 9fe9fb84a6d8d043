#include "heed/scoring/mot_io.h"

#include <array>
#include <charconv>
#include <cmath>
#include <fstream>
#include <istream>
#include <map>
#include <ostream>
#include <set>
#include <stdexcept>
#include <string_view>
#include <utility>

namespace heed::scoring {
namespace {

constexpr int kNumFields = 10;
constexpr const char* kLayout = "frame,id,left,top,width,height,conf,x,y,z";
constexpr std::array<const char*, kNumFields> kFieldNames = {
    "frame", "id", "left", "top", "width", "height", "conf", "x", "y", "z"};

std::string_view Trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r'))
    s.remove_suffix(1);
  return s;
}

template <typename T>
bool ParseNumber(std::string_view s, T* value) {
  if (!s.empty() && s.front() == '+') {
    s.remove_prefix(1);  // from_chars rejects a leading '+'
    if (!s.empty() && s.front() == '-') return false;
  }
  if (s.empty()) return false;
  const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), *value);
  return ec == std::errc() && ptr == s.data() + s.size();
}

std::string FormatDouble(double v) {
  std::array<char, 64> buf;
  const auto [ptr, ec] = std::to_chars(buf.data(), buf.data() + buf.size(), v);
  return std::string(buf.data(), ptr);
}

// Shared by the parser and the writer; empty if the record is acceptable.
std::string RecordProblem(const MotRecord& r) {
  if (r.frame < 1) return "frame = " + std::to_string(r.frame) + ", expected >= 1";
  const std::array<double, 8> values = {r.box_px.left_px,   r.box_px.top_px, r.box_px.width_px,
                                        r.box_px.height_px, r.confidence,    r.p_WoH_W_mm.x(),
                                        r.p_WoH_W_mm.y(),   r.p_WoH_W_mm.z()};
  for (size_t k = 0; k < values.size(); ++k) {
    if (!std::isfinite(values[k])) return std::string(kFieldNames[k + 2]) + " is not finite";
  }
  if (r.box_px.width_px < 0.0) return "width = " + FormatDouble(r.box_px.width_px) + " < 0";
  if (r.box_px.height_px < 0.0) return "height = " + FormatDouble(r.box_px.height_px) + " < 0";
  return {};
}

}  // namespace

std::vector<MotRecord> ParseMot(std::istream& in, const std::string& source_name) {
  std::vector<MotRecord> records;
  std::map<std::pair<int, int>, int> line_of;  // (frame, id) -> line
  std::string line;
  int line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    const std::string where = source_name + ":" + std::to_string(line_no) + ": ";
    const std::string_view text = Trim(line);
    if (text.empty()) continue;
    std::vector<std::string_view> fields;
    size_t begin = 0;
    while (true) {
      const size_t comma = text.find(',', begin);
      fields.push_back(Trim(text.substr(begin, comma - begin)));
      if (comma == std::string_view::npos) break;
      begin = comma + 1;
    }
    if (fields.size() != kNumFields) {
      throw std::runtime_error(where + "expected " + std::to_string(kNumFields) +
                               " comma-separated fields (" + kLayout + "), got " +
                               std::to_string(fields.size()));
    }
    MotRecord r;
    std::array<int*, 2> ints = {&r.frame, &r.id};
    for (size_t k = 0; k < ints.size(); ++k) {
      if (!ParseNumber(fields[k], ints[k])) {
        throw std::runtime_error(where + kFieldNames[k] + " '" + std::string(fields[k]) +
                                 "' is not an integer");
      }
    }
    std::array<double*, 8> doubles = {&r.box_px.left_px,   &r.box_px.top_px, &r.box_px.width_px,
                                      &r.box_px.height_px, &r.confidence,    &r.p_WoH_W_mm.x(),
                                      &r.p_WoH_W_mm.y(),   &r.p_WoH_W_mm.z()};
    for (size_t k = 0; k < doubles.size(); ++k) {
      if (!ParseNumber(fields[k + 2], doubles[k])) {
        throw std::runtime_error(where + kFieldNames[k + 2] + " '" + std::string(fields[k + 2]) +
                                 "' is not a number");
      }
    }
    if (const std::string problem = RecordProblem(r); !problem.empty()) {
      throw std::runtime_error(where + problem);
    }
    const auto [it, inserted] = line_of.emplace(std::make_pair(r.frame, r.id), line_no);
    if (!inserted) {
      throw std::runtime_error(where + "frame " + std::to_string(r.frame) + " has id " +
                               std::to_string(r.id) + " again (first on line " +
                               std::to_string(it->second) + ")");
    }
    records.push_back(r);
  }
  if (in.bad()) throw std::runtime_error(source_name + ": read error");
  return records;
}

std::vector<MotRecord> ReadMotFile(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path.string() + ": cannot open for reading");
  return ParseMot(in, path.string());
}

void WriteMot(std::ostream& out, const std::vector<MotRecord>& records) {
  WriteMot(out, records, 0);
}

void WriteMot(std::ostream& out, const std::vector<MotRecord>& records, size_t first_index) {
  for (size_t i = 0; i < records.size(); ++i) {
    const MotRecord& r = records[i];
    if (const std::string problem = RecordProblem(r); !problem.empty()) {
      throw std::invalid_argument("WriteMot: record " + std::to_string(first_index + i) + ": " +
                                  problem);
    }
    out << r.frame << ',' << r.id << ',' << FormatDouble(r.box_px.left_px) << ','
        << FormatDouble(r.box_px.top_px) << ',' << FormatDouble(r.box_px.width_px) << ','
        << FormatDouble(r.box_px.height_px) << ',' << FormatDouble(r.confidence) << ','
        << FormatDouble(r.p_WoH_W_mm.x()) << ',' << FormatDouble(r.p_WoH_W_mm.y()) << ','
        << FormatDouble(r.p_WoH_W_mm.z()) << '\n';
  }
}

void WriteMotFile(const std::filesystem::path& path, const std::vector<MotRecord>& records) {
  std::ofstream out(path, std::ios::binary);
  if (!out) throw std::runtime_error(path.string() + ": cannot open for writing");
  WriteMot(out, records);
  out.flush();
  if (!out) throw std::runtime_error(path.string() + ": write failed");
}

HeadSequence ToSequence(const std::vector<MotRecord>& records, int num_frames) {
  if (num_frames < 0) {
    throw std::invalid_argument("ToSequence: num_frames = " + std::to_string(num_frames) +
                                ", expected >= 0");
  }
  HeadSequence seq;
  seq.frames.resize(num_frames);
  std::set<std::pair<int, int>> seen;
  for (size_t i = 0; i < records.size(); ++i) {
    const MotRecord& r = records[i];
    if (r.frame < 1 || r.frame > num_frames) {
      throw std::invalid_argument("ToSequence: record " + std::to_string(i) + " has frame " +
                                  std::to_string(r.frame) + ", expected 1.." +
                                  std::to_string(num_frames));
    }
    if (!seen.emplace(r.frame, r.id).second) {
      throw std::invalid_argument("ToSequence: frame " + std::to_string(r.frame) + " has id " +
                                  std::to_string(r.id) + " more than once");
    }
    seq.frames[r.frame - 1].push_back(HeadObservation{r.id, r.box_px, r.p_WoH_W_mm, r.confidence});
  }
  return seq;
}

std::vector<MotRecord> ToMotRecords(int frame_number, const std::vector<HeadObservation>& heads) {
  std::vector<MotRecord> records;
  records.reserve(heads.size());
  for (const HeadObservation& h : heads)
    records.push_back(MotRecord{frame_number, h.id, h.box_px, h.confidence, h.p_WoH_W_mm});
  return records;
}

std::vector<MotRecord> ToMotRecords(const HeadSequence& sequence) {
  std::vector<MotRecord> records;
  for (size_t t = 0; t < sequence.frames.size(); ++t) {
    const std::vector<MotRecord> frame = ToMotRecords(static_cast<int>(t + 1), sequence.frames[t]);
    records.insert(records.end(), frame.begin(), frame.end());
  }
  return records;
}

}  // namespace heed::scoring
