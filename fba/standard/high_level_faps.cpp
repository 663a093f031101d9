#include "fba/standard/high_level_faps.h"

#include <algorithm>
#include <initializer_list>

namespace fba {
namespace {

struct FapSetting {
  int fap;
  double value;  // FAPU counts
};

FapProfile make_profile(const char* name, std::initializer_list<FapSetting> settings) {
  FapProfile p;
  p.name = name;
  for (const FapSetting& s : settings) p.value[s.fap - 1] = s.value;
  return p;
}

// A mouth shape in articulatory terms, FAPU counts (MNS vertical/depth, MW
// horizontal). Positive = the natural sense of the word: jaw opens, upper lip
// rises, lower lip drops, corners spread / rise, lips protrude, tongue rises /
// thrusts. Expanded to the inner and outer lip FAPs together so the lip contours
// move as one (the lip midpoints move 80% of the middle).
struct MouthShape {
  const char* name;
  double jaw;          // FAP 3 open_jaw
  double upper_up;     // -> 4, 8, 9 (inner), 51, 55, 56 (outer): lower_t_* is + down
  double lower_down;   // -> 5, 10, 11, 52, 57, 58: raise_b_* is + up
  double stretch;      // -> 6, 7, 53, 54 (+ = wider; negative = rounding)
  double corner_up;    // -> 12, 13, 59, 60
  double protrude;     // -> 16 push_b_lip, 17 push_t_lip (+ forward)
  double tongue_tip_up;      // -> 44 raise_tongue_tip
  double tongue_tip_thrust;  // -> 45 thrust_tongue_tip
  double tongue_up;          // -> 46 raise_tongue
};

FapProfile expand(const MouthShape& m) {
  constexpr double kMid = 0.8;  // lip midpoints 2.6-2.9 / 8.5-8.8 relative to the middle
  FapProfile p;
  p.name = m.name;
  auto set = [&p](int fap, double v) { p.value[fap - 1] = v; };
  set(3, m.jaw);
  set(4, -m.upper_up);
  set(51, -m.upper_up);
  for (int f : {8, 9, 55, 56}) set(f, -kMid * m.upper_up);
  set(5, -m.lower_down);
  set(52, -m.lower_down);
  for (int f : {10, 11, 57, 58}) set(f, -kMid * m.lower_down);
  for (int f : {6, 7, 53, 54}) set(f, m.stretch);
  for (int f : {12, 13, 59, 60}) set(f, m.corner_up);
  set(16, m.protrude);
  set(17, m.protrude);
  set(44, m.tongue_tip_up);
  set(45, m.tongue_tip_thrust);
  set(46, m.tongue_up);
  return p;
}

// Visemes (spec §1.4 numbering), designed from the phonetics of each class:
//   PP  p b m    lips closed and pressed, jaw closed
//   FF  f v      lower lip raised and drawn back under the upper teeth
//   TH  th       jaw slightly open, tongue tip forward between the teeth
//   DD  t d      tongue tip up on the alveolar ridge, jaw slightly open
//   kk  k g      tongue body raised, jaw half open
//   CH  ch j sh  lips protruded and flared, teeth close
//   SS  s z      teeth close, lips spread
//   nn  n l      tongue tip up, jaw slightly open
//   RR  r        lips slightly rounded and protruded
//   aa  car      jaw wide open, lips relaxed
//   E   bed      jaw half open, lips spread
//   ih  tip      jaw slightly open, lips spread, corners up a little
//   oh  top      jaw open, lips rounded
//   ou  book     lips tightly rounded and protruded
// clang-format off
constexpr MouthShape kMouths[kNumVisemes] = {
    // name   jaw  upper lower stretch corner protr tip_up tip_fwd tongue_up
    {"none",    0,    0,    0,    0,     0,     0,    0,     0,     0},
    {"PP",      0,  -60,  -80,  -20,     0,    40,    0,     0,     0},
    {"FF",     60,   60, -120,   20,     0,  -120,    0,     0,     0},
    {"TH",    140,   40,   60,   20,     0,     0,  100,   350,     0},
    {"DD",    130,   40,   60,   30,     0,     0,  400,     0,     0},
    {"kk",    180,   40,   60,   20,     0,     0,    0,     0,   350},
    {"CH",     80,  120,  100, -140,     0,   260,  200,     0,     0},
    {"SS",     50,   60,   60,  120,    40,     0,  150,     0,     0},
    {"nn",    140,   40,   60,   30,     0,     0,  400,     0,     0},
    {"RR",    120,   60,   60, -100,     0,   160,  200,     0,     0},
    {"aa",    480,   80,  140,   40,     0,     0,    0,     0,     0},
    {"E",     260,   80,  100,  140,    40,     0,    0,     0,   150},
    {"ih",    160,   60,   80,  160,    60,     0,    0,     0,   200},
    {"oh",    380,   80,  120, -180,     0,   160,    0,     0,     0},
    {"ou",    150,   40,   40, -280,     0,   320,    0,     0,     0},
};
// clang-format on

// Expressions (spec §1.5 numbering). Values from Crystal TTVS
// data/fap/crystal-ttvs/7_basic_emotion.fap (Apache-2.0, Copyright the Crystal
// TTVS authors; frames: 0 anger, 1 disgust, 2 fear, 3 sadness, 4 surprise, 5 joy),
// rounded to integers, then brought in line with the standard's descriptions:
//   joy:      + lift_cheek 41/42 = 120 and jaw 3 = 60 ("mouth open, corners pulled
//             back toward the ears"; the cheek raise of a smile);
//   sadness:  as recorded, without the negative lift_cheek (41/42 are
//             unidirectional);
//   anger:    upper lids 19/20 -80 instead of +240 ("the eyes are wide open");
//             brows down (31/32) and together (37/38) as recorded;
//   fear:     middle brows 33/34 +120 instead of -130 ("eyebrows raised and pulled
//             together"), without the negative lift_cheek;
//   disgust:  lids 19-22 halved ("eyelids relaxed"); the asymmetric upper lip kept;
//   surprise: inner/outer brows 31/32, 35/36 = 160 instead of 10 ("the eyebrows
//             are raised"), lower lids 21/22 = 0 ("the lower relaxed").
HighLevelTable make_default_table() {
  HighLevelTable t;
  for (int i = 0; i < kNumVisemes; ++i) t.visemes[i] = expand(kMouths[i]);
  // clang-format off
  t.expressions[0] = make_profile("neutral", {});
  t.expressions[1] = make_profile("joy", {
      {3, 60}, {4, -203}, {5, -10}, {6, 100}, {7, 100}, {8, -203}, {9, -203}, {10, -10}, {11, -10},
      {12, 353}, {13, 353}, {19, 100}, {20, 100}, {21, 120}, {22, 120}, {41, 120}, {42, 120},
      {51, -203}, {52, -10}, {53, 100}, {54, 100}, {55, -203}, {56, -203}, {57, -10}, {58, -10},
      {59, 353}, {60, 353}});
  t.expressions[2] = make_profile("sadness", {
      {4, -30}, {5, 143}, {8, 10}, {9, 10}, {10, 10}, {11, 10}, {12, -223}, {13, -223},
      {19, 300}, {20, 300}, {21, 240}, {22, 240}, {31, 150}, {32, 150}, {33, -130}, {34, -130},
      {35, -37}, {36, -37}, {37, 50}, {38, 50}, {51, 10}, {52, 10}, {55, 50}, {56, 50},
      {57, 100}, {58, 100}, {59, -223}, {60, -223}});
  t.expressions[3] = make_profile("anger", {
      {4, -155}, {5, -45}, {6, 80}, {7, 80}, {8, -115}, {9, -115}, {10, -45}, {11, -45},
      {12, -115}, {13, -115}, {19, -80}, {20, -80}, {21, 300}, {22, 300}, {31, -180}, {32, -180},
      {33, -150}, {34, -150}, {35, -50}, {36, -50}, {37, 220}, {38, 220}, {51, -115}, {52, -45},
      {53, 80}, {54, 80}, {55, -115}, {56, -115}, {57, -45}, {58, -45}, {59, -115}, {60, -115}});
  t.expressions[4] = make_profile("fear", {
      {4, -100}, {5, -72}, {6, -72}, {7, -72}, {8, -100}, {9, -100}, {10, -100}, {11, -100},
      {12, -72}, {13, -72}, {19, -170}, {20, -170}, {21, -130}, {22, -130}, {31, 150}, {32, 150},
      {33, 120}, {34, 120}, {35, -37}, {36, -37}, {37, 50}, {38, 50}, {51, -72}, {52, -143},
      {53, -72}, {54, -72}, {55, -72}, {56, -72}, {57, -143}, {58, -143}, {59, -72}, {60, -72}});
  t.expressions[5] = make_profile("disgust", {
      {4, -40}, {5, -20}, {6, -70}, {8, -185}, {10, -73}, {12, 83}, {13, 83}, {19, 120}, {20, 120},
      {21, 190}, {22, 190}, {33, -160}, {34, -160}, {35, -50}, {36, -50}, {37, 120}, {38, 120},
      {39, -29}, {51, -40}, {52, -20}, {53, -70}, {55, -245}, {59, 83}, {60, 83}});
  t.expressions[6] = make_profile("surprise", {
      {3, 200}, {4, -143}, {5, -280}, {6, -80}, {7, -80}, {8, -143}, {9, -143}, {10, -320},
      {11, -320}, {19, -300}, {20, -300}, {31, 160}, {32, 160}, {33, 200}, {34, 200},
      {35, 160}, {36, 160}, {37, 50}, {38, 50}, {51, -143}, {52, -280}, {53, -80}, {54, -80},
      {55, -100}, {56, -100}, {57, -320}, {58, -320}});
  // clang-format on
  return t;
}

constexpr const char* kVisemeNames[kNumVisemes] = {"none", "PP", "FF", "TH", "DD", "kk", "CH", "SS",
                                                   "nn",   "RR", "aa", "E",  "ih", "oh", "ou"};
constexpr const char* kExpressionNames[kNumExpressions] = {"neutral", "joy",     "sadness", "anger",
                                                           "fear",    "disgust", "surprise"};

double clamp_level(int v) { return static_cast<double>(std::clamp(v, 0, kMaxBlend)) / kMaxBlend; }

}  // namespace

const HighLevelTable& default_high_level_table() {
  static const HighLevelTable kTable = make_default_table();
  return kTable;
}

const char* viseme_name(int select) {
  return select >= 0 && select < kNumVisemes ? kVisemeNames[select] : "?";
}

const char* expression_name(int select) {
  return select >= 0 && select < kNumExpressions ? kExpressionNames[select] : "?";
}

std::array<double, kNumVisemes> viseme_weights(const Viseme& v) {
  std::array<double, kNumVisemes> w{};
  const double w1 = clamp_level(v.viseme_blend);
  // Based on: spec §1.4 "blend 0 -> viseme2, 63 -> viseme1".
  if (v.viseme_select1 >= 0 && v.viseme_select1 < kNumVisemes) w[v.viseme_select1] += w1;
  if (v.viseme_select2 >= 0 && v.viseme_select2 < kNumVisemes) w[v.viseme_select2] += 1.0 - w1;
  return w;
}

std::array<double, kNumExpressions> expression_weights(const Expression& e) {
  std::array<double, kNumExpressions> w{};
  if (e.expression_select1 >= 0 && e.expression_select1 < kNumExpressions)
    w[e.expression_select1] += clamp_level(e.expression_intensity1);
  if (e.expression_select2 >= 0 && e.expression_select2 < kNumExpressions)
    w[e.expression_select2] += clamp_level(e.expression_intensity2);
  return w;
}

void add_high_level_faps(const HighLevelTable& table, FapValues* out) {
  const std::array<double, kNumVisemes> vw = viseme_weights(out->viseme);
  for (int k = 0; k < kNumVisemes; ++k) {
    if (vw[k] == 0.0) continue;
    const FapProfile& p = table.visemes[k];
    for (int i = 2; i < kNumFaps; ++i) out->value[i] += vw[k] * p.value[i];
  }
  const std::array<double, kNumExpressions> ew = expression_weights(out->expression);
  for (int k = 0; k < kNumExpressions; ++k) {
    if (ew[k] == 0.0) continue;
    const FapProfile& p = table.expressions[k];
    for (int i = 2; i < kNumFaps; ++i) out->value[i] += ew[k] * p.value[i];
  }
}

}  // namespace fba
