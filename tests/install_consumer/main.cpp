// Uses the installed headers and libraries: prints FAP 3's name and reads a .fap from memory.
#include <cstdio>
#include <string>

#include "codec/fap_text.h"
#include "fba/standard/fap_table.h"

int main() {
  std::string mask;
  for (int i = 1; i <= 68; ++i) mask += (i > 1 ? " " : "") + std::string(i == 3 ? "1" : "0");
  const std::string text = "2.1 consumer 25 1\n" + mask + "\n0 512\n";
  fba::codec::FapTextReader reader;
  if (!reader.open_memory(text, "memory.fap").ok()) return 1;
  fba::FapFrame frame;
  if (!reader.next_frame(&frame)) return 1;
  std::printf("%s=%d\n", fba::fap_info(3).name, frame.get(3));
  return frame.get(3) == 512 ? 0 : 1;
}
