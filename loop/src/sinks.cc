#include "heed/loop/sinks.h"

#include <filesystem>
#include <stdexcept>
#include <vector>

#include "heed/io/json.h"
#include "heed/scoring/mot_io.h"
#include "heed/scoring/policy.h"

namespace heed::loop {

namespace fs = std::filesystem;

namespace {

std::ofstream OpenForWriting(const std::string& path) {
  const fs::path parent = fs::path(path).parent_path();
  if (!parent.empty()) fs::create_directories(parent);
  std::ofstream out(path);
  if (!out) throw std::runtime_error(path + ": cannot write");
  return out;
}

}  // namespace

OutputsSink::OutputsSink(const std::string& path, const TrackerParams& params,
                         bool flush_each_frame)
    : path_(path),
      flush_each_frame_(flush_each_frame),
      out_(OpenForWriting(path)),
      engagement_(params) {
  out_ << io::OutputsHeaderLine(params) << "\n";
}

void OutputsSink::OnFrame(const FrameEvent& event) {
  nlohmann::json line = io::ToJson(event.output);
  nlohmann::json engagement = nlohmann::json::array();
  for (const PersonEngagement& e : engagement_.Update(event.output)) {
    engagement.push_back({{"id", e.id}, {"level", ToString(e.level)}});
    if (e.busy) engagement.back()["busy"] = true;  // only when set: outputs without it unchanged
  }
  line["engagement"] = std::move(engagement);
  out_ << line.dump() << "\n";
  if (flush_each_frame_) out_ << std::flush;
}

void OutputsSink::OnEnd(const Result&) {
  out_.flush();
  if (!out_) throw std::runtime_error(path_ + ": cannot write");
}

RecorderSink::RecorderSink(const std::string& dir, const io::SessionInfo& info)
    : writer_(std::make_unique<io::SessionWriter>(dir, info)) {
  append_ = [w = writer_.get()](const StereoFrame& frame, const nlohmann::json* truth) {
    w->Append(frame, truth);
  };
}

RecorderSink::RecorderSink(Append append) : append_(std::move(append)) {}

void RecorderSink::OnFrame(const FrameEvent& event) {
  if (!error_.empty()) return;  // stopped recording; the run goes on
  try {
    if (event.truth != nullptr) {
      const nlohmann::json line = io::ToJson(*event.truth);
      append_(event.frame, &line);
    } else {
      append_(event.frame, nullptr);
    }
  } catch (const std::exception& e) {
    // A full disk, a folder gone: the session keeps the frames before (io/session.h), and the
    // run's other outputs and metrics are still written.
    error_ = e.what();
    error_ += " (recording stopped after " + std::to_string(frames_) + " frames)";
    return;
  }
  ++frames_;
}

TracksSink::TracksSink(const std::string& path, const TrackerParams& params)
    : path_(path), params_(params), out_(OpenForWriting(path)) {}

void TracksSink::OnFrame(const FrameEvent& event) {
  ++summary_.frames;
  const scoring::ScoringPolicy policy = scoring::PolicyFor(params_.gamma_face_s);
  std::vector<scoring::MotRecord> records;  // head boxes, MOTChallenge frames from 1
  for (const HeadReport& h : event.output.heads) {
    ids_.insert(h.id);
    if (!scoring::CountsAsPerson(policy, h.since_face_s, h.SincePerson())) continue;
    const cv::Rect& r = h.face_rect_px;
    records.push_back({static_cast<int>(summary_.frames),
                       h.id,
                       {double(r.x), double(r.y), double(r.width), double(r.height)}});
  }
  scoring::WriteMot(out_, records);
  if (!event.output.heads.empty()) ++summary_.frames_with_heads;
  if (event.output.interested_id) ++summary_.frames_interested;
}

TrackSummary TracksSink::Summary() const {
  TrackSummary s = summary_;
  s.distinct_ids = static_cast<int>(ids_.size());
  return s;
}

}  // namespace heed::loop
