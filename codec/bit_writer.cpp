// BitWriter is header-only for inlining; this file keeps the one-concept-per-pair layout.
#include "codec/bit_writer.h"
