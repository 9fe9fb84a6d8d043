// The report's samples spilled to a file: per sample its time, a word of flags (which optional
// fields are present), the two id list lengths, then the present ids and angles.
#include <cstring>
#include <stdexcept>

#include "heed/scoring/report.h"

namespace heed::scoring {

namespace {

enum SpillFlag : std::uint16_t {
  kSpillInterested = 1 << 0,
  kSpillInterestUnmatched = 1 << 1,
  kSpillAttended = 1 << 2,
  kSpillAttendingUnmatched = 1 << 3,
  kSpillAngle0 = 1 << 4,  // then pan, tilt, bearing pan, bearing tilt, commanded pan, tilt
};

constexpr int kSpillAngles = 6;

std::optional<double> ReportSample::*const kSpillAngleFields[kSpillAngles] = {
    &ReportSample::pan_deg,           &ReportSample::tilt_deg,
    &ReportSample::bearing_pan_deg,   &ReportSample::bearing_tilt_deg,
    &ReportSample::commanded_pan_deg, &ReportSample::commanded_tilt_deg};

template <typename T>
void SpillPut(std::vector<char>* b, const T& v) {
  const char* p = reinterpret_cast<const char*>(&v);
  b->insert(b->end(), p, p + sizeof v);
}

std::uint16_t SpillCountOf(const std::vector<int>& ids) {
  if (ids.size() > 0xffff) throw std::invalid_argument("report sample: more than 65535 ids");
  return static_cast<std::uint16_t>(ids.size());
}

}  // namespace

SampleSpill::SampleSpill(std::string path) : file_(std::move(path), "the report's samples") {}

void SampleSpill::Add(const ReportSample& s) {
  static_assert(sizeof(int) == 4, "the spill writes ids as 4 bytes");
  std::uint16_t flags = 0;
  if (s.interested_gt_id) flags |= kSpillInterested;
  if (s.interest_unmatched) flags |= kSpillInterestUnmatched;
  if (s.attended_gt_id) flags |= kSpillAttended;
  if (s.attending_unmatched) flags |= kSpillAttendingUnmatched;
  for (int a = 0; a < kSpillAngles; ++a) {
    if (s.*kSpillAngleFields[a]) flags |= static_cast<std::uint16_t>(kSpillAngle0 << a);
  }
  buffer_.clear();
  SpillPut(&buffer_, s.time_s);
  SpillPut(&buffer_, flags);
  SpillPut(&buffer_, SpillCountOf(s.intent_gt_ids));
  SpillPut(&buffer_, SpillCountOf(s.tracked_gt_ids));
  if (s.interested_gt_id) SpillPut(&buffer_, *s.interested_gt_id);
  if (s.attended_gt_id) SpillPut(&buffer_, *s.attended_gt_id);
  for (int id : s.intent_gt_ids) SpillPut(&buffer_, id);
  for (int id : s.tracked_gt_ids) SpillPut(&buffer_, id);
  for (int a = 0; a < kSpillAngles; ++a) {
    if (s.*kSpillAngleFields[a]) SpillPut(&buffer_, *(s.*kSpillAngleFields[a]));
  }
  file_.Write(buffer_.data(), buffer_.size());
  ++n_;
}

void SampleSpill::ForEach(const std::function<void(const ReportSample&)>& f) const {
  if (n_ == 0) return;
  file_.Rewind();
  ReportSample s;
  for (std::size_t i = 0; i < n_; ++i) {
    std::uint16_t flags = 0, n_intent = 0, n_tracked = 0;
    file_.Read(&s.time_s, sizeof s.time_s);
    file_.Read(&flags, sizeof flags);
    file_.Read(&n_intent, sizeof n_intent);
    file_.Read(&n_tracked, sizeof n_tracked);
    const auto id = [&](bool present) -> std::optional<int> {
      if (!present) return std::nullopt;
      int v = 0;
      file_.Read(&v, sizeof v);
      return v;
    };
    s.interested_gt_id = id(flags & kSpillInterested);
    s.interest_unmatched = (flags & kSpillInterestUnmatched) != 0;
    s.attended_gt_id = id(flags & kSpillAttended);
    s.attending_unmatched = (flags & kSpillAttendingUnmatched) != 0;
    s.intent_gt_ids.resize(n_intent);
    s.tracked_gt_ids.resize(n_tracked);
    file_.Read(s.intent_gt_ids.data(), n_intent * sizeof(int));
    file_.Read(s.tracked_gt_ids.data(), n_tracked * sizeof(int));
    for (int a = 0; a < kSpillAngles; ++a) {
      std::optional<double>& v = s.*kSpillAngleFields[a];
      v.reset();
      if ((flags & (kSpillAngle0 << a)) == 0) continue;
      double x = 0.0;
      file_.Read(&x, sizeof x);
      v = x;
    }
    f(s);
  }
}

}  // namespace heed::scoring
