// tests/test_real_streams.cpp kAttenuation: per sample face and stream (or
// default expression/viseme), today's figures as the ratchet:
//   {face, stream, fraction of frames the fold limiter scaled back (upper bound),
//    least factor it applied (lower bound), frames folded by the plain-geometry
//    check (upper bound; for expressions: triangles)}.
// Regenerate: build/tests/test_real_streams prints these lines (sort -u); lower
// the bounds when the rig improves, never raise them without a reason in the commit.
// Measured on main 8275a35. Plain-geometry folds that count_flipped_skinned does
// not count: Song head 1-2 triangles (fear, yes_0, headmotion_long), Song's
// upper eyebrow 1 (angry_0), MediaPipe 1-2 (angry_0, headmotion_long, partial_0).
// Re-measured after the merge of issue 15 (muscle-driven lip corners): the
// corner fields engage the limiter more on real streams (MediaPipe, cgal-head)
// and cgal-head angry_0 folds up to 5 small triangles (plain geometry) in 10
// frames: a known regression, bounds raised on purpose (README "Known gaps").
// Re-measured after the eyelids became muscle-driven (upperface, issue 15:
// fba/muscles/eyelid_closure.h): lowered where the lids no longer engage the
// limiter; two bounds raised, both on frames that push a lid past the other:
// Song headmotion_long least 0.4096 -> 0.3277 (frames 19-20: FAP 19 = 1833,
// 170% of its range, 22 = 1534; the upper lid crosses the eye line by 2.5x its
// height and folds the socket-side lid strips, the limiter takes one more
// step), cgal-head headmotion_long plain folds 1 -> 9 frames (FAP 19 >= 1164,
// over 100% of the range: the left upper lid passes its inner corner and folds
// one tiny triangle there, v541-v500-v499, that the limiter does not test).
// Re-measured after frontalis became the drive of the brow raises (brows,
// issue 15: fba/muscles/brow_zone.h): lowered cgal-head fear (plain folds 1 -> 0)
// and MediaPipe interpolation_emot (limited 118 -> 105 frames); raised on
// purpose: cgal-head angry_0 limited 5 -> 9 of 102 frames (its frames lower the
// inner brows, FAP 31/32 down to -172, a deformer, while raising the middle and
// outer ones, 33-36 up to +134, now frontalis; which triangles the limiter
// saves there is not analysed yet) and cgal-head headmotion_long plain folds 9 -> 11
// frames (1 head triangle each, as before).
// Raised on corners2 (the risorius and the orbicularis oris through the
// modiolus, ½(2.4 + 8.3): MediaPipe 53/54 + and 6/7 - muscle-driven, combined
// rows 18 -> 12): MediaPipe interpolation_emot limited 104 -> 105 of 224 frames
// (the value before brows2 lowered it), fewer of them at the least factor
// 0.512 (6 -> 4 frames). The new frame is 101, the chin (FAP 18 = 841 with
// depressor anguli oris and mentalis): triangles 122/123 at vertex 18 fold and
// are held at 0.8; the corner muscles are not among its limited fields (the
// lip group's joint solve shares out its FAPs slightly differently).
// Re-measured after Song's inner and outer frontalis took the brow ramp (brows2:
// 31+/32+/35+/36+ muscle-driven): lowered Song yes_0 (limited 11 -> 0 of 58
// frames, plain folds 2 -> 0), Song angry_0 plain folds 4 -> 2, Song and
// MediaPipe interpolation_emot (147 -> 144, 105 -> 104 frames) and cgal-head
// viseme ou least factor 0.64 -> 0.80 (the bounds on main were measured
// before the last session-7 merges; main's build gives the same 0.80).
// Frontalis major/outer attached straight above their insertions (brows2):
// cgal-head angry_0 limited 9 -> 5 of 102 frames (session 7 raised it 5 -> 9
// when those rows became frontalis pulling back towards 11.2/11.3).
    {"cgal-head", "7_basic_emotion.fap", 0.1429, 0.6400, 0},  // limited 1 of 7 frames; plain folds: worst 0
    {"cgal-head", "AU_Interpolation_1112.fap", 0.0000, 1.0000, 0},  // limited 0 of 1 frames; plain folds: worst 0
    {"cgal-head", "anger.fap", 0.0000, 1.0000, 0},  // limited 0 of 108 frames; plain folds: worst 0
    {"cgal-head", "angry_0.fap", 0.0490, 0.8000, 0},  // limited 5 of 102 frames; plain folds: worst 0
    {"cgal-head", "audio_en.lproj_enter-location.fap", 0.0000, 1.0000, 0},  // limited 0 of 98 frames; plain folds: worst 0
    {"cgal-head", "audio_es.lproj_vote-unlock.fap", 0.0000, 1.0000, 0},  // limited 0 of 45 frames; plain folds: worst 0
    {"cgal-head", "basic_emotion.fap", 0.1538, 0.6400, 0},  // limited 2 of 13 frames; plain folds: worst 0
    {"cgal-head", "expression anger", 1.0000, 0.6400, 0},
    {"cgal-head", "expression disgust", 0.0000, 1.0000, 0},
    {"cgal-head", "expression fear", 0.0000, 1.0000, 0},
    {"cgal-head", "expression joy", 0.0000, 1.0000, 0},
    {"cgal-head", "expression sadness", 0.0000, 1.0000, 0},
    {"cgal-head", "expression surprise", 0.0000, 1.0000, 0},
    {"cgal-head", "fear.fap", 0.0561, 0.8000, 0},  // limited 6 of 107 frames; plain folds: worst 0
    {"cgal-head", "headmotion_long.fap", 0.0617, 0.4096, 11},  // limited 139 of 2253 frames; plain folds: worst 1 head:1 (frame 473)
    {"cgal-head", "interpolation_emot.fap", 0.6696, 0.4096, 0},  // limited 150 of 224 frames; plain folds: worst 0
    {"cgal-head", "joy.fap", 0.0000, 1.0000, 0},  // limited 0 of 108 frames; plain folds: worst 0
    {"cgal-head", "partial_0.fap", 0.0081, 0.8000, 0},  // limited 1 of 123 frames; plain folds: worst 0
    {"cgal-head", "test.fap", 0.0000, 1.0000, 0},  // limited 0 of 43 frames; plain folds: worst 0
    {"cgal-head", "thinking_0.fap", 0.0000, 1.0000, 0},  // limited 0 of 116 frames; plain folds: worst 0
    {"cgal-head", "viseme CH", 0.0000, 1.0000, 0},
    {"cgal-head", "viseme DD", 0.0000, 1.0000, 0},
    {"cgal-head", "viseme E", 0.0000, 1.0000, 0},
    {"cgal-head", "viseme FF", 0.0000, 1.0000, 0},
    {"cgal-head", "viseme PP", 0.0000, 1.0000, 0},
    {"cgal-head", "viseme RR", 0.0000, 1.0000, 0},
    {"cgal-head", "viseme SS", 0.0000, 1.0000, 0},
    {"cgal-head", "viseme TH", 0.0000, 1.0000, 0},
    {"cgal-head", "viseme aa", 0.0000, 1.0000, 0},
    {"cgal-head", "viseme ih", 0.0000, 1.0000, 0},
    {"cgal-head", "viseme kk", 0.0000, 1.0000, 0},
    {"cgal-head", "viseme nn", 0.0000, 1.0000, 0},
    {"cgal-head", "viseme oh", 0.0000, 1.0000, 0},
    {"cgal-head", "viseme ou", 1.0000, 0.8000, 0},
    {"cgal-head", "yes_0.fap", 0.0000, 1.0000, 0},  // limited 0 of 58 frames; plain folds: worst 0
    {"mediapipe", "7_basic_emotion.fap", 0.0000, 1.0000, 0},  // limited 0 of 7 frames; plain folds: worst 0
    {"mediapipe", "AU_Interpolation_1112.fap", 0.0000, 1.0000, 0},  // limited 0 of 1 frames; plain folds: worst 0
    {"mediapipe", "anger.fap", 0.0000, 1.0000, 0},  // limited 0 of 108 frames; plain folds: worst 0
    {"mediapipe", "angry_0.fap", 0.0000, 1.0000, 0},  // limited 0 of 102 frames; plain folds: worst 0
    {"mediapipe", "audio_en.lproj_enter-location.fap", 0.0000, 1.0000, 0},  // limited 0 of 98 frames; plain folds: worst 0
    {"mediapipe", "audio_es.lproj_vote-unlock.fap", 0.0000, 1.0000, 0},  // limited 0 of 45 frames; plain folds: worst 0
    {"mediapipe", "basic_emotion.fap", 0.0000, 1.0000, 0},  // limited 0 of 13 frames; plain folds: worst 0
    {"mediapipe", "expression anger", 0.0000, 1.0000, 0},
    {"mediapipe", "expression disgust", 0.0000, 1.0000, 0},
    {"mediapipe", "expression fear", 0.0000, 1.0000, 0},
    {"mediapipe", "expression joy", 0.0000, 1.0000, 0},
    {"mediapipe", "expression sadness", 0.0000, 1.0000, 0},
    {"mediapipe", "expression surprise", 0.0000, 1.0000, 0},
    {"mediapipe", "fear.fap", 0.0000, 1.0000, 0},  // limited 0 of 107 frames; plain folds: worst 0
    {"mediapipe", "headmotion_long.fap", 0.0000, 1.0000, 0},  // limited 0 of 2253 frames; plain folds: worst 0
    {"mediapipe", "interpolation_emot.fap", 0.4688, 0.5120, 0},  // limited 105 of 224 frames; plain folds: worst 0
    {"mediapipe", "joy.fap", 0.0000, 1.0000, 0},  // limited 0 of 108 frames; plain folds: worst 0
    {"mediapipe", "partial_0.fap", 0.0000, 1.0000, 0},  // limited 0 of 123 frames; plain folds: worst 0
    {"mediapipe", "test.fap", 0.0000, 1.0000, 0},  // limited 0 of 43 frames; plain folds: worst 0
    {"mediapipe", "thinking_0.fap", 0.0000, 1.0000, 0},  // limited 0 of 116 frames; plain folds: worst 0
    {"mediapipe", "viseme CH", 0.0000, 1.0000, 0},
    {"mediapipe", "viseme DD", 0.0000, 1.0000, 0},
    {"mediapipe", "viseme E", 0.0000, 1.0000, 0},
    {"mediapipe", "viseme FF", 0.0000, 1.0000, 0},
    {"mediapipe", "viseme PP", 0.0000, 1.0000, 0},
    {"mediapipe", "viseme RR", 0.0000, 1.0000, 0},
    {"mediapipe", "viseme SS", 0.0000, 1.0000, 0},
    {"mediapipe", "viseme TH", 0.0000, 1.0000, 0},
    {"mediapipe", "viseme aa", 0.0000, 1.0000, 0},
    {"mediapipe", "viseme ih", 0.0000, 1.0000, 0},
    {"mediapipe", "viseme kk", 0.0000, 1.0000, 0},
    {"mediapipe", "viseme nn", 0.0000, 1.0000, 0},
    {"mediapipe", "viseme oh", 0.0000, 1.0000, 0},
    {"mediapipe", "viseme ou", 1.0000, 0.8000, 0},
    {"mediapipe", "yes_0.fap", 0.0000, 1.0000, 0},  // limited 0 of 58 frames; plain folds: worst 0
    {"song", "7_basic_emotion.fap", 0.1429, 0.6400, 0},  // limited 1 of 7 frames; plain folds: worst 0
    {"song", "AU_Interpolation_1112.fap", 0.0000, 1.0000, 0},  // limited 0 of 1 frames; plain folds: worst 0
    {"song", "anger.fap", 0.0000, 1.0000, 0},  // limited 0 of 108 frames; plain folds: worst 0
    {"song", "angry_0.fap", 0.0000, 1.0000, 2},  // limited 0 of 102 frames; plain folds: worst 1 song_eyeblow_upper:1 (frame 70)
    {"song", "audio_en.lproj_enter-location.fap", 0.0000, 1.0000, 0},  // limited 0 of 98 frames; plain folds: worst 0
    {"song", "audio_es.lproj_vote-unlock.fap", 0.0000, 1.0000, 0},  // limited 0 of 45 frames; plain folds: worst 0
    {"song", "basic_emotion.fap", 0.1538, 0.6400, 0},  // limited 2 of 13 frames; plain folds: worst 0
    {"song", "expression anger", 1.0000, 0.6400, 0},
    {"song", "expression disgust", 0.0000, 1.0000, 0},
    {"song", "expression fear", 0.0000, 1.0000, 0},
    {"song", "expression joy", 0.0000, 1.0000, 0},
    {"song", "expression sadness", 0.0000, 1.0000, 0},
    {"song", "expression surprise", 0.0000, 1.0000, 0},
    {"song", "fear.fap", 0.5234, 0.6400, 12},  // limited 56 of 107 frames; plain folds: worst 2 song_head:2 (frame 15)
    {"song", "headmotion_long.fap", 0.0617, 0.3277, 0},  // limited 139 of 2253 frames; plain folds: worst 0
    {"song", "interpolation_emot.fap", 0.6429, 0.3277, 0},  // limited 144 of 224 frames; plain folds: worst 0
    {"song", "joy.fap", 0.0000, 1.0000, 0},  // limited 0 of 108 frames; plain folds: worst 0
    {"song", "partial_0.fap", 0.0000, 1.0000, 0},  // limited 0 of 123 frames; plain folds: worst 0
    {"song", "test.fap", 0.0000, 1.0000, 0},  // limited 0 of 43 frames; plain folds: worst 0
    {"song", "thinking_0.fap", 0.0000, 1.0000, 0},  // limited 0 of 116 frames; plain folds: worst 0
    {"song", "viseme CH", 0.0000, 1.0000, 0},
    {"song", "viseme DD", 0.0000, 1.0000, 0},
    {"song", "viseme E", 0.0000, 1.0000, 0},
    {"song", "viseme FF", 0.0000, 1.0000, 0},
    {"song", "viseme PP", 0.0000, 1.0000, 0},
    {"song", "viseme RR", 0.0000, 1.0000, 0},
    {"song", "viseme SS", 0.0000, 1.0000, 0},
    {"song", "viseme TH", 0.0000, 1.0000, 0},
    {"song", "viseme aa", 0.0000, 1.0000, 0},
    {"song", "viseme ih", 0.0000, 1.0000, 0},
    {"song", "viseme kk", 0.0000, 1.0000, 0},
    {"song", "viseme nn", 0.0000, 1.0000, 0},
    {"song", "viseme oh", 0.0000, 1.0000, 0},
    {"song", "viseme ou", 0.0000, 1.0000, 0},
    {"song", "yes_0.fap", 0.0000, 1.0000, 0},  // limited 0 of 58 frames; plain folds: worst 0
