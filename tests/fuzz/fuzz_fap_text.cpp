// libFuzzer harness: the .fap and .bap text readers on arbitrary bytes.
// They must never crash, hang or read out of bounds; errors are fine.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "codec/bap_text.h"
#include "codec/fap_text.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  {
    fba::codec::FapTextReader reader;
    if (reader.open_memory(text, "fuzz.fap").ok()) {
      fba::FapFrame frame;
      while (reader.next_frame(&frame)) {
      }
    }
  }
  {
    fba::codec::BapTextReader reader;
    if (reader.open_memory(text, "fuzz.bap").ok()) {
      fba::BapFrame frame;
      while (reader.next_frame(&frame)) {
      }
    }
  }
  return 0;
}
