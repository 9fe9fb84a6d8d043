#pragma once
// Every number of the seed's section 2 in one struct (Cogniron D3.3.1), plus the switches of the
// heed profile. Values the seed leaves open carry documented defaults and say so. Units are in
// the names. A default-constructed TrackerParams is the `heed` profile;
// TrackerParams::ForProfile(TrackerProfile::kSeed) is the seed's process as written (every
// documented reading as in tracker/README.md). params_fields.h lists every field by name.

#include <string>

namespace heed {

/// The named parameter sets (tracker/README.md, "Profiles").
enum class TrackerProfile {
  kSeed,  ///< the seed's process as written (with the documented readings)
  kHeed,  ///< the seed plus heed's improvements, each its own switch below (the default)
};

struct TrackerParams {
  /// The profile these values started from (informational; ForProfile sets it).
  TrackerProfile profile = TrackerProfile::kHeed;

  // --- 2.1.1 motion ---
  int motion_threshold_grey = 20;  ///< delta_m: |I(t) - I(t-1)| > this marks motion

  // --- 2.1.2 skin colour (HSV, H in degrees [0,360), S and V in [0,255]) ---
  double skin_hue_low_deg = 8.0;    ///< h_l; Circ(h_l, h_u) wraps when h_u < h_l
  double skin_hue_high_deg = 48.0;  ///< h_u (exclusive)
  double skin_sat_low = 65.0;       ///< s_l
  double skin_sat_high = 205.0;     ///< s_u
  double skin_val_low = 89.0;       ///< v_l
  double skin_val_high = 256.0;     ///< v_u (256: never cuts)

  // --- 2.1.3 stereo ---
  int stereo_window_px = 11;    ///< side of the matched square window
  int stereo_disparities = 48;  ///< disparities searched (a multiple of 16 for StereoBM)
  /// Not in the seed: StereoBM's texture and uniqueness filters, which stand in for SVS's
  /// "thresh" and "unique" confidence filters.
  int stereo_texture_threshold = 10;
  int stereo_uniqueness_ratio = 5;
  /// Horopter control: the offset keeps the tracked head's disparity this many pixels inside
  /// the search range (not in the seed).
  int horopter_margin_px = 8;
  /// Not in the seed: the main matcher's offset (px) while no head state exists. 0 covers
  /// z > f B / 48 (about 1.1 m with the MEGA-DCS model).
  int horopter_default_offset_px = 0;
  /// Not in the seed: the window (px, odd) of the half-resolution matcher that serves the
  /// exploration of depths outside the main horopter (see explore.h, "Horopter").
  int coarse_stereo_window_px = 7;
  /// Not in the seed: pad the images on the left before matching so that StereoBM's blind left
  /// border (offset + disparities + window/2 columns) does not hide the image's left part.
  bool stereo_pad_left = true;

  // --- 2.1.4 face detection ---
  /// Haar cascade file; the alt cascade gave no false positives on a poster wall where
  /// _default gave two (docs/notes.md).
  std::string face_cascade_path = "/usr/share/opencv4/haarcascades/haarcascade_frontalface_alt.xml";
  /// A search region whose expected face is smaller than this is upscaled before detection.
  int face_min_size_px = 24;
  /// Not in the seed: a detection only counts when its box is at least this fraction of the
  /// expected face width at the predicted depth (rejects tiny faces in posters behind).
  double face_min_relative_size = 0.5;
  /// Not in the seed: a detection counts only when its box is at most this multiple of the
  /// expected face width.
  double face_max_relative_size = 2.0;
  /// Not in the seed: the largest upscaling factor applied to a small search region.
  double face_max_upscale = 4.0;
  /// heed: a face try whose frontal detection fails also looks for a face from the side
  /// (profile_cascade_path, on the region and its mirror image). A profile face is face evidence
  /// of the head state (Delta_face: the ordering, the search, and what counts as a person), not
  /// interest: f-hat, and with it interest, counts frontal faces only (the seed's intent).
  bool profile_faces = true;
  std::string profile_cascade_path = "/usr/share/opencv4/haarcascades/haarcascade_profileface.xml";
  /// heed (profile_faces): a head's profile try (both passes) runs at most once per this time,
  /// and only while no face (frontal or profile) was seen on it within this time; one face
  /// counts for gamma_face_s, so a head needs no profile try every face_try_interval_s. 0: a
  /// profile try whenever a frontal try fails.
  double profile_face_interval_s = 1.0;
  /// heed (profile_faces): the profile cascade's search region is upscaled until the expected
  /// face is this wide (its window is 20 px, and a turned face at 3 m is about 27 px wide).
  int profile_face_min_size_px = 40;
  /// heed: no face is looked for, by either cascade, where the expected face (faceRect's width
  /// at the head's depth) is narrower than face_min_expected_px. The cascades' windows are 20 px:
  /// a face under half of that is found only in a region enlarged more than twice, where the
  /// enlargement, not the scene, makes the detail the cascade answers to (the profile cascade
  /// fires on a wall's texture at 8.6 m, where a face is 9 px wide). 10 px is a face 140 mm wide
  /// at 8.1 m (f = 577 px); the nearest faces found on people in the suite were 12 px wide.
  bool face_resolution_limit = true;
  double face_min_expected_px = 10.0;
  /// heed: frontal faces are found by BlazeFace (MediaPipe's short-range face detector, an ONNX
  /// model run by OpenCV's DNN module) instead of the Haar cascade, on the same search region,
  /// with the same size check and choice. The region is cut into squares about
  /// blazeface_crop_faces expected faces wide (at most four), each scaled to the model's 128x128
  /// input. Profile faces (profile_faces) stay with the profile cascade.
  bool blazeface_faces = false;
  /// The ONNX model. Empty: the model shipped in tracker/models/blazeface; when that file is
  /// absent the Haar cascade is used (said once on stderr). A path given here that cannot be
  /// loaded is an error naming it.
  std::string blazeface_model_path = "";
  /// A detection counts when its sigmoid score is at least this. MediaPipe's short-range
  /// detector uses 0.5; rendered faces score 0.57-1.0, the portrait 0.7-0.95 and the cartoon
  /// poster (`cartoon_face`, built not to pass the cascade) up to 0.63, which 0.5 takes for a face.
  double blazeface_min_score = 0.7;
  /// The side of one square the model sees, in expected face widths.
  double blazeface_crop_faces = 2.5;
  /// A BlazeFace detection is a frontal face while |turn| (the nose tip's offset from the eyes'
  /// middle over half their distance, about tan(yaw)) is at most this.
  /// (0.6, about 31 degrees: the rendered faces within 30 degrees of the camera read 0.01-0.79,
  /// mean 0.19; those at 30-45 degrees 0.58-0.93.)
  double blazeface_max_turn = 0.6;
  /// BlazeFace's box width over the Haar cascade's on the same face (0.94 on the rendered faces
  /// of tests/sim_scenario/blazeface_rendered_test, 0.84 on the portrait): its boxes are scaled by
  /// 1 / this about their centre so the face's width means what the cascade's did (the size check,
  /// face_width_ratio, the face box of the output).
  double blazeface_box_ratio = 0.94;
  /// BlazeFace's box centre lies this many of its (scaled) widths below the cascade's on the same
  /// face (its box runs from the brows to the chin, the cascade's from the forehead): its boxes
  /// are moved up by it.
  /// (0.12 on the rendered faces and 0.14 on the portrait.)
  double blazeface_box_shift = 0.12;

  // --- 2.2.1 head state ---
  double alpha_v = 0.05;  ///< forgetting rate of V-hat
  double alpha_m = 0.03;  ///< forgetting rate of m-hat
  double alpha_f = 0.3;   ///< forgetting rate of f-hat

  // --- 2.2.2 updating ---
  double head_width_mm = 140.0;      ///< W
  double head_height_mm = 168.0;     ///< H
  double search_border_mm = 66.0;    ///< b_0; doubled while the pan/tilt moves
  double invisible_timeout_s = 1.0;  ///< delta_inv
  /// delta_faceTry: not given in the seed; 0.2 s (every 6th frame at 30 Hz).
  double face_try_interval_s = 0.2;
  double skin_depth_band_mm = 300.0;  ///< d: J = C_m and filter(D, T'_z - d, T'_z + d)
  /// d_further: K = filter(D, T''_z - d_closer, T''_z + d_further)
  double depth_further_mm = 70.0;
  double depth_closer_mm = 200.0;  ///< d_closer
  int motion_pixels_min = 20;      ///< delta_m of 2.2.2: count(M_m, faceRect) > this means motion
  /// Not in the seed: calc3DPos fails with fewer valid depth pixels than this.
  int min_depth_pixels = 12;
  /// The seed computes T'' = calc3DPos(D, F_rect) over all of F_rect. true (default): only the
  /// pixels of J (skin at depth T'_z +- d) inside F_rect count, because the background visible
  /// in F_rect's corners would otherwise pull T''_z behind the head (a head box at 1.5 m before a
  /// wall at 3.5 m gives T''_z ~ 1.9 m, and K = [T''_z - 200, T''_z + 70] misses the head).
  /// A rectangle without such pixels makes the update fail (the head counts as invisible).
  /// false: the literal unmasked mean.
  bool t2_skin_depth_mask = true;

  // --- 2.2.3 exploration ---
  double explore_band_mm = 250.0;         ///< delta_r
  double explore_match_threshold = 0.15;  ///< delta_f, on the score documented in explore.h
  double explore_min_depth_mm = 400.0;
  double explore_max_depth_mm = 10000.0;
  double explore_step_mm = 250.0;
  /// Not in the seed: depths scanned per frame (1 cycles 400..10000 mm in 39 frames).
  int explore_depths_per_step = 1;
  /// Not in the seed: the template's side margins are this fraction of the head width wide and
  /// its top margin this fraction of the head height high (explore.h).
  double explore_side_margin_fraction = 0.5;
  double explore_top_margin_fraction = 0.25;

  // --- 2.2.4 controlling ---
  double gamma_face_s = 20.0;
  double gamma_motion_s = 7.0;
  double beta_face_s = 5.0;
  double beta_motion_s = 3.0;
  double beta_z_mm = 300.0;         ///< not given in the seed
  double beta_v_mm_s = 100.0;       ///< not given in the seed
  double merge_distance_mm = 50.0;  ///< delta_q
  /// Of two head states closer than delta_q, the seed keeps the first in the controlling order
  /// (ordering.h), which knows faces but not the head-and-shoulders shape: a walker's state
  /// counted by its walk gave way to an older state from the walker's body that had slid up onto
  /// the head (`fast_walker` seed 2, in the view 8 frames, counted on two). With this on, a state
  /// counted as a person (a face, or with body_silhouette the shape, within gamma_face_s) takes
  /// the place of one that is not; the order is otherwise the seed's.
  bool merge_keeps_person = true;
  /// The seed's "too high or too low": heads outside this height band above the floor are
  /// removed (not given in the seed).
  double min_head_height_mm = 900.0;
  double max_head_height_mm = 2100.0;
  int max_heads = 5;
  double eta_lat_mm_s = 50.0;
  double eta_front_mm_s = 20.0;
  double theta_face = 0.5;  ///< on f-hat; the seed prints "<", read as ">" (tracker/README.md)
  /// The seed prints "V-hat_z < eta_front". true (default): read as |V-hat_z| < eta_front (a head
  /// approaching fast is not "still"); false: the literal signed test.
  bool interest_front_abs = true;
  double interest_hysteresis = 2.0;  ///< eta's multiplied and theta divided to keep the status
  double mu_motion = 0.5;
  double mu_face = 0.1;
  double centre_band_fraction = 0.10;  ///< the pan/tilt moves when project(T) leaves this band

  // --- heed profile: each improvement is its own switch (tracker/README.md, "Profiles"); the
  // seed profile turns every one off ---
  /// F_rect, when no face is found, is the candidate rectangle of the best head shape (the
  /// exploration template's score: denser than the strips beside and above it) instead of the
  /// one covering most pixels of J (seed maxRect), which settles on the neck or a skin-coloured
  /// shirt.
  bool head_shape_score = true;
  /// shape_below_crown (with head_shape_score): the head-shaped F_rect may not hang lower than
  /// crown_drop_heights of faceRect's height below the head's top found in depth (HeadTopMm)
  /// when a rectangle that high scores as a head (> explore_match_threshold). Looked for only
  /// when the best rectangle lies below the predicted faceRect (a slide begins so; the depth
  /// above the head is matched for it then only). A head in profile shows less skin than the
  /// neck and a skin-coloured shirt below it, which the shape score then prefers; its top in
  /// depth does not move down with them.
  bool shape_below_crown = true;
  double crown_drop_heights = 0.65;
  /// shape_step_gate: an update placed without a face (the shape's F_rect, or the silhouette's)
  /// that lands more than shape_gate_mm across the ray from where V-hat predicts it, one frame
  /// after the last update of a head older than shape_gate_min_age_s, is not taken (the head
  /// is invisible on that frame). A head cannot jump half its height in a frame; a search
  /// rectangle that caught a neighbouring skin region (the neck and shirt below a head in
  /// profile, skin-coloured furniture beside a walker leaving the view) can.
  bool shape_step_gate = true;
  double shape_gate_mm = 100.0;
  double shape_gate_min_age_s = 0.3;
  /// The prediction T' = T + Delta' V is robust: a face detection that moves the head state is a
  /// relocation, not motion (V is kept); |V| is bounded by max_head_speed_mm_s and Delta' by
  /// max_prediction_s, so one frame cannot push the search rectangle off the head.
  bool robust_prediction = true;
  double max_head_speed_mm_s = 1500.0;
  double max_prediction_s = 0.25;
  /// Interest rests on accumulated evidence: f-hat starts at 0 instead of the first try's
  /// outcome, and a head state younger than interest_min_age_s is never interested.
  bool interest_evidence = true;
  double interest_min_age_s = 0.5;
  /// V-hat and m-hat forget at rates per second: alpha = 1 - exp(-Delta / tau) with the time
  /// constants below, so the same scene behaves alike at 15 and 30 Hz. false: the seed's
  /// per-frame alpha_v and alpha_m. (f-hat is updated per face try, every face_try_interval_s,
  /// so alpha_f is already a rate in time.)
  bool forgetting_per_second = true;
  double tau_v_s = 0.3;   ///< V-hat's time constant
  double tau_m_s = 2.19;  ///< m-hat's: the seed's alpha_m = 0.03 at 15 Hz
  /// Interest is gained (not kept: the holder's relaxed test is unchanged) only on a face seen
  /// now: the last face try found one. f-hat remembers faces for several tries after the face
  /// turned away, and a head whose V-hat settles in that time (the turn itself moves T) was
  /// granted interest on faces no longer there.
  bool interest_face_current = true;
  /// A face that appears on a head seen without one gains interest only once its run of faces
  /// has lasted interest_face_hold_s (one missed try does not end a run): a brief glance at the
  /// robot is not an invitation. A head seen with a face since it was found needs only
  /// interest_min_age_s.
  bool interest_face_hold = true;
  double interest_face_hold_s = 0.8;
  /// A person who stops is told by a short-window robust velocity of T (RecentPositions: the
  /// median position of the later half of a window minus that of its earlier half): when it
  /// meets the strict interest bounds on V-hat (eta_lat, |eta_front|) over the last
  /// stop_window_s, after a walk (the window's median lies beyond the relaxed bounds from the
  /// oldest positions kept, up to two windows back; a head swaying in place has not walked),
  /// while V-hat fails the strict bounds, V-hat re-settles to it. V-hat alone needs
  /// tau_v_s ln(v / eta_front) after a stop (1.0 s from 600 mm/s with 0.3 s, 1.2 s from
  /// 1.2 m/s); the detector 0.77 s whatever the speed before (a 0.6 s window granted interest
  /// before the person's intent on the suite's walk-ups).
  bool stop_detector = true;
  double stop_window_s = 1.0;
  /// The interest rule's lateral speed (across and up/down) is the smaller of |V-hat|'s and
  /// that of the least-squares slope of T over the last interest_fit_window_s
  /// (RecentPositions::FitLine, over the positions stop_detector keeps). At 30 % light the head
  /// shape's F_rect of a person standing still jumps between two heights about 50 mm apart from
  /// frame to frame (`dim_ambient` seed 2; a face try places T between them), and V-hat, which
  /// forgets at tau_v_s (0.3 s), swung to 100-130 mm/s across eta_lat (50 mm/s): interest
  /// dropped 12 times on a person facing the robot. The slope over 1 s of that noise stays under
  /// 65 mm/s, within the relaxed bound. A head moving across is judged moving by both: the slope
  /// of a walk that starts at v passes eta_lat after about sqrt(W^2 eta_lat / 3 v) (0.13 s at
  /// 1 m/s, 0.24 s at 300 mm/s), and sooner by the step test: a newest position off the line by
  /// more than interest_fit_spread times the RMS scatter of the window's other positions about
  /// it (across) is a step out of the noise, and that update's V-hat alone decides (without the
  /// test a walker who starts across at 300 mm/s kept interest 0.43 s, against 0.17 s by V-hat
  /// alone, and `walk_out_stop`'s walk out one frame longer on three seeds of five). Within the
  /// noise the walk is told only as the slope grows (0.43 s at 300 mm/s through +-25 mm). The
  /// front bound is interest_fit_front's; a head with less than 0.9 of the window measured (found
  /// less than a window ago, re-seated by face_size_depth) is judged by V-hat alone.
  bool interest_fit_velocity = true;
  double interest_fit_window_s = 1.0;
  double interest_fit_spread = 3.0;
  /// The front bound reads the smaller of |V-hat_z| and |T's depth slope| over
  /// interest_fit_window_s (the fit of interest_fit_velocity), and V-hat alone where the newest
  /// depth lies off the line by more than interest_fit_spread times the window's depth scatter
  /// (a walk towards or away from the robot that starts). Without it, people standing and
  /// facing the robot lost interest for one frame now and then: V-hat_z (tau_v_s 0.3 s) swung
  /// just past the relaxed front bound (40-52 mm/s against 40) on a frame where a face was
  /// found, and interest came back on the next frame (49 such one-to-three-frame gaps over the
  /// suite's 105 runs; tracker/README.md "Interest through depth noise, measured").
  bool interest_fit_front = true;
  /// A walker who stops gains interest only once their face has been held
  /// interest_face_hold_s since the walk ended (the middle of the window in which
  /// stop_detector told the stop; one stop per walk): facing the robot while walking up is where
  /// the person walks, not yet attention, as a face that appears on a head seen without one must
  /// be held (interest_face_hold). Without it the stop detector granted interest 0.8 s after the
  /// stop, at the same moment the suite's walk-ups turn to the robot and 0.4-0.5 s before their
  /// labelled intent.
  bool interest_stop_hold = true;
  /// V-hat's first sample is the step between two updates of a head state whose F_rect came
  /// from the same source, not the steps from the exploration's position (a template match's
  /// depth pixels) to the first update's (a face detection) and from there to the next (the
  /// head shape): the estimators place a standing head tens of millimetres apart, which at
  /// 15 Hz is a velocity of several hundred mm/s that V-hat took tau_v_s ln(v / eta_front),
  /// about 0.45 s, to forget (`dark_skin`: V-hat_z 87 mm/s at the first update of the face's
  /// head state). From that sample on, every step is one, as before.
  bool vhat_after_first_update = true;
  /// V-hat's sample is the velocity since the last T placed by the same source of F_rect (a
  /// face detection, or the shape score / maxRect), not since the previous frame: a face
  /// places T about 10 mm above where the shape does, so every face try made V jump by about
  /// 150 mm/s at 15 Hz and back on the next frame, and V-hat of a person standing still
  /// crossed eta_lat after every try (interest lost and regained, the stop told late). The
  /// velocity that predicts (V) is as before. A source last used more than
  /// same_source_max_span_s ago gives no sample (V-hat is kept). Off by default: on the suite it
  /// cost `dim_ambient` interest F1 (0.80 and 0.88 on seeds 2 and 5 against 0.97 without it; not
  /// yet understood) for no gain the other switches do not give.
  bool velocity_same_source = false;
  double same_source_max_span_s = 0.5;
  /// With head_shape_score, F_rect on a frame without a face detection is the rectangle of the
  /// best head shape, which sits where the head's J is densest: below the face in full light
  /// (the neck passes the fixed mask), above it where a skin model learnt from the face takes in
  /// hair of the skin's colour (in dim light chromaticity is noise: 0.09 wide on tone 9 at 45 %
  /// light, brown hair 0.045 from the skin) and, by depth, T(t+1) with it. A face detection
  /// places F_rect on the face, so T jumped between the two every face try (13 px on
  /// `limits/dark_skin_afro_dim`). The shape rectangle's offset from the face found on the same
  /// frame (in units of faceRect(T')'s size) is learnt at each face detection (forgetting
  /// average, shape_face_offset_alpha), and for shape_face_offset_hold_s after the last one the
  /// shape's rectangle is moved by it. Faceless heads (turned away, bodies) are as before.
  bool shape_face_offset = true;
  double shape_face_offset_alpha = 0.3;
  double shape_face_offset_hold_s = 1.0;
  /// The offset moves a shape rectangle only while it lies within this (in faceRect(T')'s width
  /// and height) of where it lay in faceRect(T') on the face frames: a rectangle found on
  /// another part of J (the neck, the chest) is not moved, else T walked down the body frame
  /// by frame (`dim_ambient` seed 5: 75 mm in one frame, interest lost for 4 s).
  double shape_face_offset_tolerance = 0.15;
  /// The raise of HeadCentre (report_head_centre) for a head whose shape rectangle the offset
  /// moves, in place of head_centre_raise_mm: T placed as the face places it lies nearer the
  /// head's centre than T placed by the shape (the neck). The median over the suite's runs
  /// (five seeds) of the reported box's centre below the ground truth's on such heads: 10.5 mm
  /// above it with 27.
  double shape_face_raise_mm = 16.5;
  /// The border doubled while the pan/tilt moves (2 b_0) widens S_rect, where the head is
  /// looked for, not searchRect(T''), over which T(t+1) is averaged: there it took in 66 mm
  /// more of the neck and shoulders at the head's depth, and T sat about 60 mm lower while the
  /// unit moved than while it was still (scenes/drink_cup_front.yaml at 1.4 m), so every move
  /// aimed the camera too low, the next still frame too high, and the tilt hunted (about 3.7
  /// degrees, 0.5 s a period) until it happened to stop. The still border keeps T where it is.
  bool moving_border_search_only = true;
  /// The pan/tilt rule (move when the head leaves the centre band, to centre it) is applied to
  /// where the tracked head will be in centre_lead_s, T + centre_lead_s V-hat (|V-hat| bounded
  /// by max_head_speed_mm_s), not where it is: a walker's head otherwise left the band before
  /// each move and stayed out of it while the unit caught up (`default.yaml`'s walk-up: the
  /// face 10-14 % of the width off centre for 10 of its 190 followed frames). A head standing
  /// still (V-hat within eta_lat) is unchanged.
  bool centre_lead = true;
  double centre_lead_s = 0.3;
  /// The lead of centre_lead adapts to the loop's own delay: while the unit turns after a head
  /// that crosses the view at centre_lead_adapt_min_rad_s or faster, the head's offset from the
  /// image centre along its motion (d, radians; > 0 the unit lags, < 0 it runs ahead) changes
  /// the lead by centre_lead_gain d / omega (omega the head's angular speed), within
  /// [0, centre_lead_s]. The fixed 0.3 s put the aim 0.2 rad ahead of a 1.4 m/s walker at 2 m:
  /// the unit, which runs to each commanded angle as fast as it can, overtook the head once it
  /// had caught up (`walk_out_stop` seed 1: the face 32-58 px on the leading side for 11 frames).
  /// The lead starts at centre_lead_s for every head followed and again whenever it stands still.
  bool centre_lead_adapt = true;
  double centre_lead_gain = 0.5;
  double centre_lead_adapt_min_rad_s = 0.2;
  /// The head the pan/tilt follows under the fallback criterion (no head interested) stays
  /// followed while it meets that criterion, rather than whichever head is first in the
  /// controlling order this frame. The order compares |V| within beta_v_mm_s, and a head measured
  /// while the unit turns towards it shows |V| of 100-400 mm/s (a head out of view keeps its
  /// last V), so in a group the order flipped as the unit turned and the unit swung from one
  /// person to another every few frames (`group_face_turn`: two people 20 degrees apart
  /// alternated 5-10 times in the first 2 s; the followed face centred in 0.48 of the followed
  /// frames, 0.80 with this). Off by default: settled on one side of that group, the unit keeps
  /// out of view a person whose state then expires and whose new state shows no face for 4 s,
  /// or keeps in view one turned 38 degrees that is found late, and the scene's 3D IDF1 falls
  /// 0.88 -> 0.66 (under its bound on every seed); `two_interested` gains (HOTA 0.80 -> 0.88).
  bool follow_hold = false;
  /// With nobody interested and a head meeting the fallback criterion, the pan/tilt frames the
  /// group rather than one of its people: when two or more head states that count as people (a
  /// face within gamma_face_s, not removed) lie within the view's width and height less
  /// group_view_margin_fraction of it on either side once it is aimed at the middle of their
  /// bearings, the unit is aimed there (moving only when that middle leaves the centre band) and
  /// nobody is reported followed (tracked_id none, reason "group"). In a group the first head in
  /// the order changed as the unit turned, and the unit swung between people 20 degrees apart,
  /// turning the others out of the view; aimed at the middle it keeps them all in it. When they
  /// do not fit, one head is followed as before.
  bool group_view = true;
  double group_view_margin_fraction = 0.1;
  /// A head whose person moves their hands below it is busy, not attending the robot: while
  /// the unit is still, on two successive frames at least busy_motion_fraction of the region
  /// below faceRect(T) (three head widths wide, 1.5 head heights high, clipped to the image)
  /// shows motion (M_m) at the head's depth (within busy_depth_band_mm of T_z); the head then
  /// neither gains nor keeps the interest status for busy_hold_s. A drink is told by the arm
  /// that raises the glass (0.5-0.7 s into it in the suite, when the arm enters the view),
  /// where the face is still detected until the glass covers it (about 1 s) and the holder
  /// kept the status until the glass pulled T forward (0.87 s). The idle sway moves under
  /// 0.5 % of the region, a rising arm 5-15 %; one frame (a clip change) is not enough.
  bool busy_motion = true;
  double busy_motion_fraction = 0.04;
  double busy_hold_s = 0.5;
  double busy_depth_band_mm = 500.0;
  /// A busy head stays busy while something is held before its face: T(t+1) lies more than
  /// busy_cover_mm nearer than usual relative to T'' (`drinking`: about 21 mm behind the face's
  /// skin normally, 0-7 mm in front with the glass at the mouth, where the cascade may still
  /// find the face and the hands are still).
  double busy_cover_mm = 12.0;
  /// The usual gap that busy_cover_mm is measured from belongs to the posture it was learnt
  /// in: it is learnt only while the head stands still (V-hat within the relaxed interest
  /// bounds), and once T'' lies more than cover_posture_mm from where it was last learnt, it is
  /// learnt anew (after busy_hold_s, as the head is no longer kept busy). Without it a person
  /// who sat down facing the robot stayed busy for good: the sitting was told as hands at work
  /// below the head, and seated, T lies nearer T'' than the standing gap, which was never
  /// learnt again because it is learnt only while not busy.
  bool cover_gap_per_posture = true;
  double cover_posture_mm = 100.0;
  /// A person whose interest busy_motion took (the holder turned busy) gains it back, when the
  /// face returns as the busy ends (the run of faces began no later than busy_hold_s after the
  /// last busy moment), without interest_face_hold's hold: the face was covered by the glass, not
  /// turned away, and the person attended the robot before. With the hold the drinker was
  /// attended again only 0.8 s after the face came back (`drink_cup_front`: 0.47 s into the
  /// labelled intent after the drink).
  bool busy_resume = true;
  /// Something that moves before the body below the head (a hand raising a glass) makes the
  /// head busy on one frame: while the unit is still, motion M_m nearer than T by at least
  /// busy_front_mm and at most busy_depth_band_mm, in the region below faceRect(T) three head
  /// widths wide and busy_front_heights head heights high (clipped to the image), covers at least
  /// busy_front_fraction of busy_motion's region (3 x 1.5 head boxes, before clipping). The idle
  /// sway and a jump of the pose move the body at its own depth, so busy_motion asks two frames
  /// of them; a hand held before the body is nearer (`drinking`: the glass and hand 300-400 mm
  /// before the face as they enter the view from below, 0.53 s into the drink at 2 m, 0.67 s at
  /// 1.4 m, the frame before busy_motion's two). The region reaches lower than busy_motion's, to
  /// the image's bottom rows where the hand enters the view at 2 m.
  bool busy_front_motion = true;
  double busy_front_fraction = 0.01;
  double busy_front_mm = 150.0;
  double busy_front_heights = 2.5;

  /// The detected face's width measures depth: a face whose width, divided by
  /// face_width_ratio, differs from the expected head box width at the state's depth by more
  /// than the factor face_depth_tolerance re-seats the state on the face's ray at the depth
  /// that size gives (a stereo mismatch otherwise leaves a head state at a wrong depth, which
  /// the horopter offset following it keeps self-consistent).
  bool face_size_depth = true;
  /// The Haar cascade's face box width over faceRect's width (head_width_mm) at the true depth:
  /// 1.13, the median over the face detections of scenes/default.yaml and two_interested.yaml
  /// (1.02-1.23).
  double face_width_ratio = 1.13;
  /// 1.5: only gross depth errors are corrected (drinking.yaml's wrong state is off by a
  /// factor of about 1.9). face_width_ratio is measured on the simulator's faces; another face
  /// source can differ from it by about 1.4 (make-sequence's photo face: the cascade's box is
  /// 0.8 of the head's width, not 1.03), and a tighter tolerance moved such heads to a wrong
  /// depth and lost them.
  double face_depth_tolerance = 1.5;
  /// After a re-seat by face_size_depth, the head's J is taken within
  /// reseat_band_fraction x the depth (at least skin_depth_band_mm) of the new depth until the
  /// state is measured again: the face's width gives the depth within about 20 % (the cascade's
  /// box varies 1.02-1.23 of faceRect), and with d = 300 mm a head re-seated at 1.62 m for a
  /// face at 1.95 m (drinking, leave_return at start-up) finds no skin in the band, is never
  /// measured and is removed 1 s later.
  bool reseat_wide_band = true;
  double reseat_band_fraction = 0.25;
  /// A head state whose depth (predicted for this frame) lies outside the main map's disparities
  /// (the horopter offset follows another head) cannot be measured by stereo: D there holds a
  /// wrong match at a depth in the range. A face found on it re-seats it at the depth the face's
  /// width gives, however near that is to the state's depth (face_depth_tolerance does not
  /// apply), instead of letting the stereo move it to the alias. On `drink_cup_front` seed 5 a
  /// mismatch made a state at 0.67 m in the first frame, first in the order (the nearest), and
  /// the offset it got put the person's head at 1.36 m out of the range: the person's state,
  /// with its face, moved to 0.98 m (a factor of 1.4, within the tolerance) and stayed there.
  bool reseat_beyond_map = true;

  /// What is reported as the head (HeadReport.p_LoH_L_mm, p_PoH_P_mm, face_rect_px, and so
  /// what the scenario scoring compares with the ground-truth head): the head's centre and its
  /// whole box (crown to chin), not T and faceRect(T). T is the mean of the visible skin and
  /// depth pixels, so it lies on the face's surface, in front of the head's centre and below it
  /// (the neck in searchRect); faceRect(T) (head_width_mm x head_height_mm, 140 x 168) is the
  /// face, not the head. The centre is T moved head_centre_depth_mm back along its ray and
  /// head_centre_raise_mm up (-y of the camera); the box is head_box_width_mm x
  /// head_box_height_mm there. The tracker's own state (T, faceRect, search, pan/tilt command)
  /// is unchanged. false: T and faceRect(T), the seed's.
  bool report_head_centre = true;
  double head_box_width_mm = 154.0;   ///< head breadth of the simulated adult (sim/humans)
  double head_box_height_mm = 228.0;  ///< chin to crown of the simulated adult
  /// With report_head_centre: a head whose state moves horizontally at walker_min_speed_mm_s or
  /// more, and whose last face try found no frontal face (a faceless head, or one seen in
  /// profile), is taken to face the way it moves (people look where they walk), so the camera
  /// sees it from an angle theta between that direction
  /// and the ray to the head: its box is as wide as the head's horizontal ellipse seen from
  /// there, 2 sqrt((b cos theta)^2 + (a sin theta)^2) with b half of head_box_width_mm (the
  /// breadth) and a half of head_box_length_mm (nose to back). Across the view it is the head's
  /// length wide, walking to or from the robot its breadth. false: always the breadth.
  bool walk_head_box = true;
  double head_box_length_mm = 195.0;  ///< nose to back of the simulated adult (sim/humans)
  /// silhouette_box_from_top (with body_silhouette and report_head_centre): a faceless head that
  /// counts by its shape is reported with its box hanging from the top found in depth
  /// (HeadTopMm), whether that centre lies above or below HeadCentre(T). T of such a head may lie
  /// on the neck (below the centre) or on the hair of the head itself, and HeadCentre's raise
  /// (head_centre_raise_mm, measured on faces) then lifts the box above the crown. false: the
  /// higher of the two centres.
  bool silhouette_box_from_top = true;
  /// lost_face_box_from_top (with report_head_centre): a head that showed a face within
  /// gamma_face_s, and on which a face try since found none (turned away from the robot), is
  /// reported with its box hanging from the top found in depth (HeadTopMm) when that centre lies
  /// within half of head_box_height_mm of HeadCentre(T): T, the mean of its skin, then lies on
  /// the neck and the ear, below the face it was measured on. false: at HeadCentre(T).
  bool lost_face_box_from_top = true;
  /// silhouette_box_at_edge (with silhouette_box_from_top): such a head whose reported box runs
  /// past the image's left or right edge is placed by its inner side found in depth (HeadSideU):
  /// T, the mean of the head's visible part, lies nearer the image's middle than the head's
  /// centre. false: at HeadCentre(T) across.
  bool silhouette_box_at_edge = true;
  /// T below the head's centre: 27 mm, the median over scenes/default.yaml and
  /// two_interested.yaml (seed 1) of faceRect(T)'s centre below the ground-truth head box's.
  double head_centre_raise_mm = 27.0;
  /// T in front of the head's centre: the visible surface lies 41-57 mm in front of it.
  double head_centre_depth_mm = 50.0;
  /// A head state not measured for more than report_invisible_max_s is no longer reported
  /// (TrackerOutput.heads), unless it holds the interest status or is the one the pan/tilt
  /// follows. It stays in the state as before (predicted, measured again when its head is
  /// there, removed after invisible_timeout_s), and is reported again, under its id, once it is
  /// measured. A head state that fails to be measured two frames running has almost always lost
  /// its person (walked out of the view, or the unit turned away): reported where it was last
  /// measured, it was a head where nobody is, for up to invisible_timeout_s.
  bool hide_unmeasured_heads = true;
  double report_invisible_max_s = 0.15;
  /// hide_unmeasured_followed (with hide_unmeasured_heads): the head state the pan/tilt follows
  /// is not reported either once unmeasured for report_invisible_max_s, unless it holds the
  /// interest status (the unit still follows it). A person who walks out of the view while
  /// followed leaves their state where it was last measured; as the unit turns after them, the
  /// state's box crosses the image where nobody is.
  bool hide_unmeasured_followed = true;
  /// A head state that has shown neither a face nor motion over background_after_s of still
  /// frames (the pan/tilt still, the state measured) is background (a textured, skin-coloured
  /// surface such as a wooden shelf, whose noisy depth at the exploration's depth forms
  /// head-shaped blobs): it is removed, and where it was created and where it was last measured
  /// are remembered in the base frame P for background_memory_s. The exploration creates no head
  /// state within one head width across and background_depth_band_mm (at least a tenth of the
  /// depth) in depth of such a place unless motion is seen there at that depth on that frame or
  /// a face is found there (one such try per skin_model_seed_interval_s); motion seen there at
  /// that depth on a still frame forgets the place. A person shows a face
  /// (frontal or profile) or moves: a walker moves, someone standing turned away sways.
  bool background_heads = true;
  double background_after_s = 1.5;
  double background_memory_s = 60.0;
  double background_depth_band_mm = 500.0;
  /// Where one pixel of disparity spans more than explore_band_mm (r^2 / (f B) x
  /// surface_disparity_px > delta_r), a match of the exploration at depth r must also pass the
  /// template score (explore.h) on the skin mask within J's depths [r - delta_r, r + delta_r]
  /// widened by surface_disparity_px of disparity on either side: a head stands before a background
  /// at another depth, while a skin-coloured surface (the fixed bounds pass a beige wall or a
  /// wooden shelf under warm light) fills the strips beside and above the match as fully, the gaps
  /// of its noisy far depth left aside. Nearer, nothing changes. A match with motion at its depth,
  /// or a face found there, is a head however it scores (someone walking in far away).
  /// Off in both profiles: on the suite it cost `default` interest F1 (0.98 -> 0.96) and
  /// `walk_out_stop` MOTA (0.95 -> 0.93) for fewer far states (tracker/README.md).
  bool background_surface_test = false;
  double surface_disparity_px = 1.0;
  /// While no head state counts as a person (a face within gamma_face_s), the exploration
  /// scans search_explore_depths_per_step depths a step instead of explore_depths_per_step:
  /// one depth a step is a 2.6 s cycle at 15 Hz, so a person already in the view was found
  /// only when the cycle reached their depth (0.3-0.4 s at 2 m, 1.4 s at 7 m). Off by default:
  /// on the suite it cost `leave_return` interest F1 (0.93 on the median, under the scene's bound;
  /// 0.92-0.93 on seeds 2, 4 and 5 against 0.97-0.98): the first step creates a head state at a
  /// wrong depth that face_size_depth re-seats at another wrong one (tracker/README.md,
  /// "Identity through a track's life, measured").
  bool explore_fast_unseen = false;
  /// The exploration also scans, besides the cycle's depths, the depth holding the most moving
  /// skin (C_m AND M_m, seed 2.1) that no head state explains: pixels outside every head state's
  /// searchRect and, at its depth or behind it, outside the column below its faceRect (five
  /// faceRect widths: its body, arms and hands), counted in the bins of the cycle's depths. With
  /// explore_motion_min_pixels or more there, that depth is scanned this frame, so a person
  /// walking in is found when they enter, not when the cycle (2.6 s) reaches their depth. D there
  /// is our matcher's half-resolution map at offset 0 (every depth from about 0.55 m, matched on
  /// those pixels' tiles only), not the main map: a walker beyond the horopter's 48 disparities
  /// aliases into it (`skin_clothing` seed 2: a state at 1.0 m for a person at 2.7 m). Only while
  /// the pan/tilt is still (M_m valid); one extra depth a step at most.
  bool explore_motion_depth = true;
  int explore_motion_min_pixels = 60;
  /// When the unit (turned by the controlling process, following a head, or by anything else)
  /// reads still with its view moved by more than explore_turn_fraction of the field of view
  /// (across or up/down) from the view where the last such cycle began, the exploration scans
  /// the whole depth cycle in a few steps there (search_explore_depths_per_step depths a step: 5
  /// frames), the extra depths on top of the regular step, whose cycle goes on as before: someone
  /// the turn brought into the view, or back into it (a person at the view's edge whose head
  /// state was lost there), was found only when the one-depth cycle (2.6 s) reached their depth
  /// (`two_people_one_interested`'s faceless bystander, 1.1-1.4 s after the unit's turn back).
  bool explore_after_turn = true;
  double explore_turn_fraction = 0.1;

  /// V's lower bound follows the image's exposure: v_l x min(1, E / skin_exposure_ref), at least
  /// skin_val_min, with E the 95th percentile of max(B, G, R) over the frame (ExposureLevel):
  /// in 30 % light skin is about 40 grey levels, under the seed's fixed v_l = 89.
  bool skin_exposure_relative = true;
  double skin_exposure_ref = 200.0;
  double skin_val_min = 30.0;

  /// A skin model per person (channels.h, FaceSkinModel): when a face is detected on a head
  /// whose face pixels the fixed bounds mostly reject (very light or very dark skin), the head
  /// learns the face's colour (chromaticity mean and spread, brightness range) and its J uses
  /// the union of the fixed mask and that model. The exploration, where the fixed bounds form no
  /// head, tries the face detector on head-shaped blobs of a loose candidate mask (hue in
  /// [0, skin_candidate_hue_max_deg), S >= skin_candidate_sat_min, V >= skin_candidate_val_min)
  /// at depth, at most once per skin_model_seed_interval_s, and a face found there creates the
  /// head with its model. skin_model_sigma bounds the chromaticity's Mahalanobis distance.
  bool skin_face_model = true;
  double skin_model_sigma = 3.0;
  double skin_model_seed_interval_s = 0.2;
  double skin_candidate_hue_max_deg = 70.0;
  double skin_candidate_sat_min = 8.0;
  double skin_candidate_val_min = 15.0;
  /// Head states of the fixed bounds no longer keep skin_face_model's face search away: it runs
  /// at every explored depth (not only where the fixed bounds form no head), and at the depth of
  /// each head state without a face within gamma_face_s (a dark-skinned person's hand or body,
  /// whose highlights pass the bounds: the face is near that depth), trying the candidate blobs
  /// not already a head, at most once per skin_model_seed_interval_s as before. A face found
  /// there makes a head only when its width fits the blob's depth (face_width_ratio, within
  /// face_depth_tolerance). Otherwise the head state on the hand keeps the search from the
  /// face's depth, and the face's own head forms only when the exploration's cycle (2.6 s at one
  /// depth a step) comes back to it with no fixed-bounds match there.
  bool skin_seed_at_every_depth = true;
  /// skin_face_model's face search on a candidate blob also tries the profile cascade (both
  /// passes, as profile_faces does on a head state) when the frontal one finds nothing: a
  /// person whose skin the fixed bounds reject and who stands turned from the robot (beyond
  /// about 30 degrees, where the frontal cascade misses the face) otherwise never got a head
  /// state (`group_face_turn`'s third person, skin tone 7 turned 38 degrees: none in 8 s in view;
  /// head states that exist find such a face by profile_faces on about one try in four).
  bool seed_profile_faces = true;
  /// skin_seed_at_every_depth's face search at the depth of a head state without a face runs
  /// for that head state at most once per skin_model_seed_interval_s, not at every frame: where
  /// the search finds no blob to try (every blob is a head state already), it is not repeated
  /// at the same depth on the next frame. (A blob tried for a face already waits that long:
  /// one try per skin_model_seed_interval_s.)
  bool skin_seed_head_rate = true;
  /// A candidate blob the face search tried without a face (skin_face_model) is remembered (base
  /// frame P; not on a background place) and tried again at its place, every seed_revisit_gap_s
  /// for seed_revisit_s after its first try, when the exploration's own try is not due that step
  /// (before the tries at the depths of faceless head states); the search region of such a try
  /// reaches one head height above the blob, and a face found there makes the head where the
  /// face is. Meanwhile the other face tries at that depth take the depth's next blob, if it has
  /// one, before that place. A person turned from the robot, whose face the fixed mask rejects,
  /// forms a blob on the neck or chest only (`group_face_turn`'s third person, turned 38 degrees,
  /// skin tone 7), and the exploration's cycle (39 depths at one a step) came back to the depth
  /// where the head itself is a blob only every 2.6 s, each face try there taken by another blob or
  /// not due: its head was made at 7.2 s on every seed with the group in view. At most
  /// seed_revisit_max places; a head state there ends the revisits.
  bool seed_revisit_blobs = true;
  /// A head state made from a face on a candidate blob (skin_face_model) has seen that face
  /// (Delta_face = 0 at creation), rather than waiting for its first update to find it again: a
  /// turned face the cascades find on one try in four left the new state faceless, last in the
  /// controlling order, and with the table full (five states, two of them faceless states on
  /// bodies) the next new state pushed it out (`group_face_turn` seed 2: made at 1.93 s from a
  /// profile face, removed at 2.07 s). Off by default: a false face found once on a body blob
  /// then counts as a person at once (`dark_skin` seed 3: a head state 0.45 m below the face,
  /// counted for 173 frames, MOTA 0.86 -> 0.03), where without it the next update finds no face
  /// there and it never counts; on `group_face_turn` it gained seed 2 (3D IDF1 0.86 -> 0.96).
  bool seed_face_counts = false;
  /// When more than max_heads states remain after the merge and the height band, the seed keeps
  /// the first max_heads in the controlling order, which ranks a faceless state by its depth
  /// (nearer first) and |V|: a state made from a face on a candidate blob is faceless until an
  /// update finds that face again (a turned face: about one try in four), and it gave way to
  /// faceless states on bodies and to new ones (`group_face_turn` seed 2: the third person's head,
  /// made at 1.93 s from a profile face, 400 mm behind the others' bodies and with |V| 1500 mm/s
  /// after its first update, pushed out at 2.07 s; its head found again at 7.2 s). With this on,
  /// the states that give way are first those that have shown neither a face (within
  /// gamma_face_s) nor motion (within gamma_motion_s) and were not made from a face (within
  /// gamma_face_s), then those with motion only, then those made from a face; within each, the
  /// last in the controlling order first (the farthest faceless ones: the far wall's). The order
  /// of the states kept, and so what is followed, is the controlling order as before.
  bool table_keeps_face_made = true;
  /// seed_revisit_blobs takes the place tried longest ago among those due; on `group_face_turn`
  /// most of the places are the far wall's patches (6.6-7.1 m, where the exploration's face
  /// search tries blobs of the loose candidate mask), and the third person's chest waited behind
  /// them (seed 3: its head made at 3.47 s, 2.73 s with this; seed 4: its chest's place passed
  /// over at 4.2 s for a far one). With this on, a due place nearer than the other by more than
  /// beta_z_mm goes first (the controlling order's depth rule, RevisitBefore in ordering.h);
  /// within beta_z_mm the one tried longest ago, as before.
  bool seed_revisit_nearest = true;
  /// A place revisited by seed_revisit_blobs is tried only where a blob of the loose candidate
  /// mask at its depth still matches the head template within a head width of it; a chest's
  /// blob is noisy, and on `group_face_turn` seed 4 the third person's two places were picked at
  /// 4.2 and 6.2 s with no such blob there, so no face was looked for. With this on, the face is
  /// then looked for at the place itself (faceRect and searchRect of the place, one head height
  /// higher as any revisit). Off in both profiles: it finds seed 4's third person at 2.73 s
  /// (7.2 s without), but on `from_outside_view` seeds 2 and 3 it makes a head state at 1.0 m
  /// that never shows a face (MOTA 0.955 -> 0.938 on seed 3), also when the place must still
  /// hold 12 pixels of the loose mask at its depth.
  bool seed_revisit_at_place = false;
  /// A place revisited by seed_revisit_blobs looks for the face up to one head height above the
  /// blob's search region; a person's chest, which the loose candidate mask holds when the face
  /// turned from the robot is no blob at that depth, lies about three head heights (500 mm)
  /// below the face's centre, so the face was out of reach (`group_face_turn` seed 3: the
  /// third person's chest revisited at 2.7 and 4.9 s, its face's top about 280 mm above the
  /// region). With this on, the region reaches seed_revisit_up_heads head heights above.
  bool seed_revisit_chest = true;
  double seed_revisit_up_heads = 3.0;
  double seed_revisit_s = 3.0;
  double seed_revisit_gap_s = 0.8;
  int seed_revisit_max = 8;
  /// A head state without a face can still be shown to be a person's head by its shape in
  /// depth (head and shoulders): on a measured update, the region below faceRect(T) (two head
  /// widths wide, from one to 2.5 head heights below T) lies mostly (silhouette_body_min) within
  /// the band of T's depth (silhouette_band_mm, at least 1.5 disparity steps) (a body under the
  /// head), while the strips beside the head (1.25 to 2.25 head widths from T on either side, from
  /// 0.75 head heights above T to T's height; one outside the image tells nothing) and the strip
  /// above it (1.5 to 2.5 head heights above T, 1.5 head widths wide) hold depth that mostly (at
  /// most silhouette_free_max near T, at least half of the pixels with a depth) lies elsewhere: a
  /// head stands free before what is behind it. A skin-coloured patch on a wall has the wall at
  /// its depth beside and above it; a state on a chest has the neck and the head above it; a
  /// state below or on a head that shows a face is that person's neck. Held over
  /// silhouette_confirm_s of successive measured updates, the state is a person's head
  /// (HeadReport::since_person_s: the time since it last passed, or since its last face if
  /// later); failing on still frames for as long, it no longer is. Such a state is not
  /// background (background_heads), leaves a re-identification record when lost, is measured by
  /// its shape in depth where its skin fails (the head's box below the head's top) and while at
  /// least half of B_rect lies in the image, and is reported from the head's top. A person who
  /// shows the robot the back of their head (`two_people_one_interested`) is a person.
  bool body_silhouette = true;
  double silhouette_band_mm = 300.0;
  double silhouette_body_min = 0.5;
  double silhouette_free_max = 0.3;
  double silhouette_confirm_s = 0.4;
  /// With body_silhouette: a faceless head state whose shape is settled (a run of passes has
  /// lasted silhouette_confirm_s, or it failed on still frames as long) is tested on one frame
  /// every silhouette_interval_s only (every sixth at 30 Hz; the same frames for every head),
  /// not at every measured update; each result stands for the measured updates since the
  /// head's last test (their time counts towards silhouette_confirm_s when it passes, that of
  /// the still ones towards losing the count when it fails). Any other head is tested at every
  /// update, so a head is counted when it would be, and loses the count at most
  /// silhouette_interval_s sooner or later. The test matches D in a region of two head widths
  /// by 1.5 head heights below each head (and, when that passes, the strips beside and above):
  /// with three faceless heads in view, about a third of the step's instructions
  /// (tracker/README.md "Speed").
  bool silhouette_interval = true;
  double silhouette_interval_s = 0.2;
  /// With body_silhouette: a faceless state that walks (motion in faceRect(T) on a still frame,
  /// a horizontal speed |(V_x, V_z)| of at least walker_min_speed_mm_s, frame L, and V not
  /// against the smoothed V-hat) is a person's head once it passed the head-and-shoulders test on
  /// walker_confirm_s of successive walking updates, not silhouette_confirm_s: a head-sized blob
  /// moving steadily at head height over a body is not the room's furniture. While it walks, a
  /// side strip with depth on less than half of its pixels tells nothing, like one outside the
  /// image (the other must be in and free): the room behind a walker lies beyond the horopter
  /// that follows their depth (no disparity in range) or in the matcher's blind left border,
  /// where the walker enters the view; so does the strip above, with too little depth or outside
  /// the image (a walker near the robot), while a side strip tells and is free. A state told by
  /// its walk (counted first by walking passes, walking on every pass since) loses the count
  /// soon: at once when it fails on a still frame without walking on (it slid back onto the
  /// room) or is not measured (the walker left the view; it would be reported
  /// report_invisible_max_s more), else after walker_lose_s of still frames failing.
  bool walker_silhouette = true;
  double walker_min_speed_mm_s = 300.0;
  /// One walking update at 15 Hz, two at 30 Hz: the head state is measured first on the frame
  /// after it forms, and a walker crossing the view is in it for 0.5-1.5 s.
  double walker_confirm_s = 0.067;
  /// Two updates at 15 Hz: one failing frame (a strip briefly on the walker's own arm or the
  /// room's edge) does not end the count of a head told by its walk.
  double walker_lose_s = 0.13;

  /// Re-identification (reid.h): a lost head state that counted as a person (a face within
  /// gamma_face_s) is kept as a dormant record for reid_memory_s (its id, last position and
  /// bounded velocity in the base frame, height above the floor, last face, skin model and the
  /// colour of its chest); a new head state, until its first face or reid_decide_s after its
  /// creation, takes the id of the record it matches: born after the record's last measurement
  /// (never two people in view at once), within reach (reid_radius_mm plus max_head_speed_mm_s
  /// times the time since), within reid_height_tolerance_mm of its height, and with a chest
  /// colour similarity (Bhattacharyya) of at least reid_min_similarity; without a colour on
  /// either side, only within reid_radius_mm of where it was lost and within reid_blind_s. It
  /// also takes the record's last face (Delta_face) and its skin model. The seed gives every new
  /// head state a new id, so a person who leaves and comes back is someone else.
  bool reidentify_heads = true;
  double reid_memory_s = 10.0;
  double reid_decide_s = 1.0;
  double reid_min_similarity = 0.8;
  double reid_radius_mm = 400.0;
  double reid_blind_s = 1.5;
  double reid_height_tolerance_mm = 150.0;

  /// Search (search.h): when no head state is in the view (nobody found yet, or the head
  /// followed left the view), the pan/tilt follows the path of the last head seen (WalkerPath:
  /// its positions in the base frame over search_velocity_window_s, their horizontal velocity,
  /// carried on for search_lookahead_s; a head measured within search_follow_radius_mm of that
  /// path while looking is that person, seen again, and the path is re-measured from it; a
  /// sighting at most search_memory_s old), then scans a grid of views within
  /// +-search_pan_max_deg and [search_tilt_min_deg, search_tilt_max_deg] (and the unit's
  /// limits), views search_step_fraction of the field of view apart, dwelling search_dwell_s and
  /// at least one exploration cycle at each; nobody seen at all: the current view is watched
  /// search_idle_s first. While searching the exploration scans search_explore_depths_per_step
  /// depths per step once the search has turned the unit (not while it watches the first view,
  /// but see search_startup_cycle).
  /// A head state found by the search is centred until one is tracked (search_look_face_s). The
  /// seed has no search: the pan/tilt moves only to follow a head state (off in the seed
  /// profile).
  bool head_search = true;
  double search_pan_max_deg = 60.0;
  double search_tilt_min_deg = -20.0;
  double search_tilt_max_deg = 5.0;
  double search_step_fraction = 0.8;
  double search_idle_s = 1.5;
  /// At start-up, nobody seen yet: the first view is explored as fast as the views the search
  /// turns to (search_explore_depths_per_step) and is left, instead of after search_idle_s, as
  /// soon as one exploration cycle there has shown nobody: no motion, and no head state that may
  /// still be a person (younger than search_grace_s with fewer than two face tries, or showing a
  /// face or motion). Someone out of the view at start-up (a child's head below it) is looked
  /// for about a second sooner.
  bool search_startup_cycle = true;
  double search_dwell_s = 0.4;
  /// The home view (where the last head went, else where the search started) is watched again
  /// after every search_home_every views of the scan, for search_home_dwell_s; where the last
  /// head went is watched search_look_dwell_s first. No view is left while at least
  /// search_motion_pixels of the still image show motion (someone may be walking in), for at
  /// most search_hold_max_s after arriving there.
  int search_home_every = 2;
  double search_home_dwell_s = 1.0;
  double search_look_dwell_s = 1.5;
  int search_motion_pixels = 50;
  double search_hold_max_s = 4.0;
  double search_lookahead_s = 1.0;
  double search_velocity_window_s = 0.5;
  double search_follow_radius_mm = 400.0;
  double search_memory_s = 3.0;
  /// Only a head that showed a face within this long before it was last seen is looked for
  /// where it went (someone who turned away well before walking off is leaving); a head the
  /// search finds is centred when it was found by that look or shows a face within this long.
  double search_look_face_s = 1.5;
  /// What holds the search (a person in the view): a head state in the view with a face or
  /// motion within search_evidence_s, or younger than search_grace_s.
  double search_evidence_s = 5.0;
  double search_grace_s = 0.5;
  int search_explore_depths_per_step = 8;
  double search_arrive_deg = 1.0;        ///< a view is reached within this, the unit still
  double search_travel_timeout_s = 3.0;  ///< or after this long (a unit that cannot get there)

  /// The parameters of a profile (the seed's values, or heed's defaults).
  static TrackerParams ForProfile(TrackerProfile profile);

  /// Throws std::invalid_argument naming the first bad field and its value.
  void Validate() const;
};

}  // namespace heed
