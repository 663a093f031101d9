// Xface .fdp import: the XML FDP files of Xface / XfaceEd (shared/spec §4.3).
//
//   <xfdp><head><fapu ES0=".." IRISD0=".." ENS0=".." MNS0=".." MW0=".."/> ...</head>
//   <fdp name="2.1" index="23" affects="song_head-FACES"> <indices>..</indices> <influence/> </fdp> ...</xfdp>
//
// What is taken: the stated FAPU0 (FdpSidecar::stated_fapu, informative: we
// compute our own from the FPs) and every <fdp> binding (FP name -> mesh name
// in `affects`, minus a "-FACES" suffix -> vertex `index`). Region <indices> and <influence> (Xface's
// own deformation setup) and the head translation/rotation (a viewing
// transform of the Xface player) are not used. A point name that is not one of
// the 84 MPEG-4 FPs is an error. The mesh names are the VRML DEF names Xface
// uses ("song_head-FACES"); apply_fdp() matches them against Mesh::name, and
// the VRML reader names each mesh after its IndexedFaceSet DEF.
//
// Based on: the element/attribute layout of Xface FDPLoader (shared/spec §4.3);
// our own minimal XML tokenizer (tags, attributes with '"' or '\'' quotes,
// comments, <?..?> and <!..> declarations, the five predefined entities and
// numeric character references). No DTDs, no namespaces.
#pragma once

#include <string>
#include <string_view>

#include "player/io/fdp_json.h"
#include "fba/standard/status.h"

namespace fba::player {

// Parses Xface FDP XML. Messages are "source:line: what". Errors: kSyntax
// (malformed XML, no <xfdp> root, bad FP name, bad number), kOutOfRange
// (negative or huge index, non-positive FAPU). Bounded: input > 16 MiB and
// nesting deeper than 64 are rejected.
Status parse_xface_fdp(std::string_view text, const std::string& source_name, FdpSidecar* out);

// Reads a file. Errors: kIoError naming the path, then as above.
Status read_xface_fdp(const std::string& path, FdpSidecar* out);

}  // namespace fba::player
