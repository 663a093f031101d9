// A web page that plays an exported glTF animation (fbaplayer export --html):
// one self-contained .html file with the model and three.js inside (base64
// data: URLs), so it opens from disk (file://, where browsers refuse module
// scripts and fetch() from other files) or from any web server, with no
// network: three.js (build/three.module.min.js, GLTFLoader, its
// BufferGeometryUtils, OrbitControls) is read from a local copy of the npm
// package `three` (tests/threejs/node_modules/three after `npm ci`) and
// embedded with its MIT licence notice.
//
// The page: the face under a hemisphere + key light on the player's
// background colour, framed from the front (drag to orbit, wheel to zoom);
// a play/pause button, a time slider, the time; the audio track (an <audio>
// element loading `audio_url`, relative to the page) plays in sync: while it
// plays the animation follows its currentTime. Keys: space plays/pauses.
// URL fragment (for tests and links): #t=SECONDS starts paused at that time;
// &ui=0 hides the controls; &view=16 numbers&proj=16 numbers set the camera
// (column-major OpenGL matrices, as player/render/camera.h). The page reports in
// <pre id="state"> (hidden) as JSON {ready, error, duration, time, playing,
// audio} and sets document.title to "ready" (or "error").
#pragma once

#include <string>

#include "fba/standard/status.h"

namespace fba::player {

struct HtmlViewerOptions {
  std::string model_path;  // the exported .glb / .gltf to embed
  std::string title;       // page title (the animation's name)
  std::string three_dir;   // the npm package `three` (its folder); empty: find_threejs()
  std::string audio_url;   // relative URL of the audio track, or empty
};

// The folder of the local three.js copy: $FBA_THREEJS_DIR when set, else the
// source tree's tests/threejs/node_modules/three (FBA_SOURCE_DIR at build
// time), else an installed share/fba/three (installed with the library when the
// npm package was there at configure time). Empty when none has
// build/three.module.min.js.
std::string find_threejs();

// Writes the page atomically. Errors: kIoError (a file missing or unreadable:
// the model, a three.js file, naming it; "npm ci --prefix tests/threejs" when
// three.js is not found), kIoError writing.
Status write_html_viewer(const HtmlViewerOptions& options, const std::string& html_path);

}  // namespace fba::player
