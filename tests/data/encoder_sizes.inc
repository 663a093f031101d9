// tests/test_fba_encoder.cpp kPinnedSizes: our encoder's bytes per real stream
// (fap_quant 1, bap_quant 1), as measured; the README's Conformance table.
    {"angry_0.fba", 2853},
    {"audio_en.lproj_enter-location.FBA", 228},
    {"audio_es.lproj_vote-unlock.FBA", 131},
    {"headmotion_long.fba", 22147},
    {"partial_0.fba", 3476},
    {"perfumist_basicMotion.FBA", 4406},
    {"thinking_0.fba", 2970},
    {"yes_0.fba", 1802},
