#include "heed/scoring/json.h"

#include <nlohmann/json.hpp>

namespace heed::scoring {
namespace {

template <typename T>
nlohmann::json Optional(const std::optional<T>& v) {
  return v.has_value() ? nlohmann::json(*v) : nlohmann::json(nullptr);
}

}  // namespace

void to_json(nlohmann::json& j, const Box2d& v) {
  j = {{"left_px", v.left_px},
       {"top_px", v.top_px},
       {"width_px", v.width_px},
       {"height_px", v.height_px}};
}

void to_json(nlohmann::json& j, const Match& v) {
  j = {{"gt_id", v.gt_id}, {"tracker_id", v.tracker_id}, {"similarity", v.similarity}};
}

void to_json(nlohmann::json& j, const ClearPerGt& v) {
  j = {{"gt_id", v.gt_id},
       {"frames", v.frames},
       {"matched", v.matched},
       {"tracked_ratio", v.tracked_ratio},
       {"status", ToString(v.status)},
       {"idsw", v.idsw},
       {"frag", v.frag}};
}

void to_json(nlohmann::json& j, const ClearResult& v) {
  j = {{"tp", v.tp},         {"fn", v.fn},
       {"fp", v.fp},         {"idsw", v.idsw},
       {"mt", v.mt},         {"pt", v.pt},
       {"ml", v.ml},         {"frag", v.frag},
       {"frames", v.frames}, {"mota", v.mota},
       {"motp", v.motp},     {"moda", v.moda},
       {"recall", v.recall}, {"precision", v.precision},
       {"mtr", v.mtr},       {"ptr", v.ptr},
       {"mlr", v.mlr},       {"smota", v.smota},
       {"f1", v.f1},         {"fp_per_frame", v.fp_per_frame},
       {"motal", v.motal},   {"motp_sum", v.motp_sum},
       {"per_gt", v.per_gt}};
}

void to_json(nlohmann::json& j, const IdentityPerGt& v) {
  j = {{"gt_id", v.gt_id},
       {"frames", v.frames},
       {"tracker_id", Optional(v.tracker_id)},
       {"idtp", v.idtp}};
}

void to_json(nlohmann::json& j, const IdentityResult& v) {
  j = {{"idtp", v.idtp}, {"idfn", v.idfn}, {"idfp", v.idfp},    {"idf1", v.idf1},
       {"idp", v.idp},   {"idr", v.idr},   {"per_gt", v.per_gt}};
}

void to_json(nlohmann::json& j, const HotaResult& v) {
  j = {{"hota", v.hota_mean},
       {"det_a", v.det_a_mean},
       {"ass_a", v.ass_a_mean},
       {"det_re", v.det_re_mean},
       {"det_pr", v.det_pr_mean},
       {"ass_re", v.ass_re_mean},
       {"ass_pr", v.ass_pr_mean},
       {"loc_a", v.loc_a_mean},
       {"hota0", v.hota0},
       {"loc_a0", v.loc_a0},
       {"per_alpha",
        {{"alpha", v.alphas},
         {"tp", v.tp},
         {"fn", v.fn},
         {"fp", v.fp},
         {"hota", v.hota},
         {"det_a", v.det_a},
         {"ass_a", v.ass_a},
         {"det_re", v.det_re},
         {"det_pr", v.det_pr},
         {"ass_re", v.ass_re},
         {"ass_pr", v.ass_pr},
         {"loc_a", v.loc_a}}}};
}

void to_json(nlohmann::json& j, const TrackingMetrics& v) {
  j = {{"clear", v.clear}, {"identity", v.identity}, {"hota", v.hota}};
}

void to_json(nlohmann::json& j, const IntentInterval& v) {
  j = {{"gt_id", v.gt_id},           {"first_frame", v.first_frame},
       {"last_frame", v.last_frame}, {"start_s", v.start_s},
       {"end_s", v.end_s},           {"latency_s", Optional(v.latency_s)}};
}

void to_json(nlohmann::json& j, const InterestPerPerson& v) {
  j = {{"gt_id", v.gt_id},
       {"intent_frames", v.intent_frames},
       {"intent_s", v.intent_s},
       {"attended_frames", v.attended_frames},
       {"attended_s", v.attended_s},
       {"attended_with_intent_frames", v.attended_with_intent_frames},
       {"attended_without_intent_s", v.attended_without_intent_s},
       {"intervals", v.intervals},
       {"intervals_attended", v.intervals_attended},
       {"mean_latency_s", Optional(v.mean_latency_s)}};
}

void to_json(nlohmann::json& j, const InterestMetrics& v) {
  j = {{"frames", v.frames},
       {"tp", v.tp},
       {"fp", v.fp},
       {"fn", v.fn},
       {"tn", v.tn},
       {"precision", v.precision},
       {"recall", v.recall},
       {"f1", v.f1},
       {"intervals", v.intervals},
       {"intervals_attended", v.intervals_attended},
       {"intervals_never_attended", v.intervals_never_attended},
       {"mean_latency_s", Optional(v.mean_latency_s)},
       {"median_latency_s", Optional(v.median_latency_s)},
       {"max_latency_s", Optional(v.max_latency_s)},
       {"attention_without_intent_s", v.attention_without_intent_s},
       {"attention_unmatched_s", v.attention_unmatched_s},
       {"attention_switches", v.attention_switches},
       {"per_person", v.per_person}};
}

void to_json(nlohmann::json& j, const CentringPerPerson& v) {
  j = {{"gt_id", v.gt_id},
       {"attended_frames", v.attended_frames},
       {"centred_frames", v.centred_frames},
       {"centred_fraction", v.centred_fraction}};
}

void to_json(nlohmann::json& j, const CentringMetrics& v) {
  j = {{"attended_frames", v.attended_frames},
       {"centred_frames", v.centred_frames},
       {"no_face_frames", v.no_face_frames},
       {"centred_fraction", v.centred_fraction},
       {"mean_abs_du_fraction", v.mean_abs_du_fraction},
       {"mean_abs_dv_fraction", v.mean_abs_dv_fraction},
       {"first_intent_s", Optional(v.first_intent_s)},
       {"acquired_s", Optional(v.acquired_s)},
       {"time_to_acquire_s", Optional(v.time_to_acquire_s)},
       {"acquired_gt_id", Optional(v.acquired_gt_id)},
       {"followed_frames", v.followed_frames},
       {"followed_centred_frames", v.followed_centred_frames},
       {"followed_no_face_frames", v.followed_no_face_frames},
       {"followed_centred_fraction", v.followed_centred_fraction},
       {"group_frames", v.group_frames},
       {"group_framed_frames", v.group_framed_frames},
       {"group_framed_fraction", Optional(v.group_framed_fraction)},
       {"per_person", v.per_person}};
}

void to_json(nlohmann::json& j, const Expectation& v) {
  j = {{"name", v.name},
       {"metric", v.metric},
       {"scope", v.scope},
       {"comparison", v.comparison},
       {"threshold", v.threshold},
       {"value", Optional(v.value)},
       {"pass", v.pass},
       {"outcome", v.Outcome()},
       {"known_failure", v.known_failure},
       {"report_only", v.report_only}};
}

}  // namespace heed::scoring
