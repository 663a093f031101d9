# fba_codec: streams. .fap/.bap text, the binary FBA bitstream.
add_library(fba_codec
  read_some.cpp
  text_reader.cpp
  param_text.cpp
  fap_text.cpp
  bap_text.cpp
  atomic_file.cpp
  fap_profiles.cpp
  bit_reader.cpp
  bit_writer.cpp
  arith_model.cpp
  arith_decoder.cpp
  arith_encoder.cpp
  fba_ranges.cpp
  fba_decoder.cpp
  fba_encoder.cpp
  fap_source.cpp
  stream_compare.cpp
)
add_library(fba::codec ALIAS fba_codec)
set_target_properties(fba_codec PROPERTIES EXPORT_NAME codec)
target_link_libraries(fba_codec PUBLIC fba_core PRIVATE fba_warnings)
