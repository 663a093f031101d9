// read_some(): reads what a file, pipe or socket has now, without waiting for
// a whole chunk.
//
// std::fread() waits until the whole request is there (or end of input), so a
// reader fed live (a pipe, standard input, a socket) would sit on frames that
// have long arrived. read_some() makes one read(2) on the FILE's descriptor:
// it blocks until at least one byte is there, then returns what is available
// (up to `size`). Regular files behave as with fread (full chunks, short only
// at the end). The FILE's stdio buffer is bypassed, so a FILE read with
// read_some() must not also be read with stdio calls.
#pragma once

#include <cstddef>
#include <cstdio>

namespace fba::codec {

// Returns the number of bytes read, 0 at the end of input or on error
// (*failed is then set to true for an error, false for the end).
std::size_t read_some(std::FILE* file, void* buffer, std::size_t size, bool* failed);

}  // namespace fba::codec
