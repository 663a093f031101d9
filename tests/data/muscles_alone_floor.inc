// tests/test_fap_mapping.cpp kMusclesAloneFloor: {face, variant, (FAP, sign) rows within
// 10% and cosine 0.95 with muscles alone (deformers off), FAPs driven by muscle fields},
// today's figures (main 8275a35) as floors: raise them when the muscles improve.
    {"song", MuscleVariant::kPaper, 30, 19},
    {"song", MuscleVariant::kCorrected, 31, 21},
    {"mediapipe", MuscleVariant::kPaper, 13, 25},
    {"mediapipe", MuscleVariant::kCorrected, 15, 29},
    {"cgal-head", MuscleVariant::kPaper, 16, 15},
    {"cgal-head", MuscleVariant::kCorrected, 18, 15},
