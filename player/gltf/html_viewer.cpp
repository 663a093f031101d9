// The --html viewer page (see the header). The page is a template below; the
// model and the three.js modules go in as base64 data: URLs (an import map
// names them), because browsers load neither module scripts nor fetch() from
// file:// pages, and a page a user double-clicks must still play.
//
// Based on: the HTML living standard (import maps, module scripts, the media
// element's currentTime), RFC 2397 (data: URLs), RFC 4648 §4 (base64); three.js
// r170's GLTFLoader.parseAsync and AnimationMixer.setTime (its documentation).
#include "player/gltf/html_viewer.h"

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "codec/atomic_file.h"

namespace fba::player {
namespace {

namespace fs = std::filesystem;

bool read_file(const fs::path& path, std::string* out) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return false;
  std::ostringstream s;
  s << in.rdbuf();
  *out = s.str();
  return static_cast<bool>(in) || in.eof();
}

std::string base64(const std::string& data) {
  static const char kTable[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((data.size() + 2) / 3 * 4);
  std::size_t i = 0;
  for (; i + 2 < data.size(); i += 3) {
    const unsigned v = (static_cast<unsigned char>(data[i]) << 16) | (static_cast<unsigned char>(data[i + 1]) << 8) |
                       static_cast<unsigned char>(data[i + 2]);
    out += kTable[(v >> 18) & 63], out += kTable[(v >> 12) & 63], out += kTable[(v >> 6) & 63], out += kTable[v & 63];
  }
  if (i < data.size()) {
    unsigned v = static_cast<unsigned char>(data[i]) << 16;
    if (i + 1 < data.size()) v |= static_cast<unsigned char>(data[i + 1]) << 8;
    out += kTable[(v >> 18) & 63], out += kTable[(v >> 12) & 63];
    out += i + 1 < data.size() ? kTable[(v >> 6) & 63] : '=';
    out += '=';
  }
  return out;
}

std::string html_escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

void replace(std::string* s, const std::string& key, const std::string& value) {
  const std::size_t at = s->find(key);
  if (at != std::string::npos) s->replace(at, key.size(), value);
}

constexpr const char* kPage = R"PAGE(<!DOCTYPE html>
<!-- Plays @TITLE@ (exported by fbaplayer) with three.js, offline.
@LICENSE@ -->
<html lang="en"><head><meta charset="utf-8"><meta name="viewport" content="width=device-width, initial-scale=1">
<title>@TITLE@</title>
<style>
html, body { margin: 0; height: 100%; overflow: hidden; background: #282c34; color: #e6e6e6; font: 14px sans-serif; }
canvas { display: block; }
#bar { position: fixed; left: 0; right: 0; bottom: 0; display: flex; gap: 12px; align-items: center;
       padding: 8px 12px; background: rgba(0, 0, 0, 0.45); }
#bar button { min-width: 5em; }
#time { flex: 1; }
#state { display: none; }
</style>
<script type="importmap">{"imports": {
 "three": "data:text/javascript;base64,@THREE@",
 "three/addons/utils/BufferGeometryUtils.js": "data:text/javascript;base64,@BGU@",
 "three/addons/loaders/GLTFLoader.js": "data:text/javascript;base64,@GLTF@",
 "three/addons/controls/OrbitControls.js": "data:text/javascript;base64,@ORBIT@"}}</script>
</head><body>
<div id="bar"><button id="play" type="button">Play</button>
<input id="time" type="range" min="0" max="1" step="0.001" value="0" aria-label="time">
<span id="clock">0.00 s</span></div>
@AUDIO@
<pre id="state"></pre>
<script>  // a module that fails to load reports here
addEventListener('error', (e) => {
  document.getElementById('state').textContent = JSON.stringify({ready: false, error: String(e.message || e)});
  document.title = 'error';
}, true);
</script>
<script id="model" type="application/octet-stream">@MODEL@</script>
<script type="module">
import * as THREE from 'three';
import {GLTFLoader} from 'three/addons/loaders/GLTFLoader.js';
import {OrbitControls} from 'three/addons/controls/OrbitControls.js';
const state = {ready: false, error: '', duration: 0, time: 0, playing: false, audio: false};
const stateEl = document.getElementById('state');
const report = () => { stateEl.textContent = JSON.stringify(state); };
const frag = new URLSearchParams(location.hash.slice(1));
const nums = (k) => frag.get(k).split(',').map(Number);
try {
  const text = atob(document.getElementById('model').textContent.trim());
  const bytes = new Uint8Array(text.length);
  for (let i = 0; i < text.length; i++) bytes[i] = text.charCodeAt(i);
  const gltf = await new GLTFLoader().parseAsync(bytes.buffer, '');
  const renderer = new THREE.WebGLRenderer({antialias: true, preserveDrawingBuffer: true});
  renderer.setPixelRatio(window.devicePixelRatio);
  renderer.setSize(innerWidth, innerHeight);
  document.body.prepend(renderer.domElement);
  const scene = new THREE.Scene();
  scene.background = new THREE.Color('#282c34');
  scene.add(gltf.scene);
  scene.add(new THREE.HemisphereLight(0xffffff, 0x404040, 1.5));
  const key = new THREE.DirectionalLight(0xffffff, 2.0);
  key.position.set(-1, 1, 2);
  scene.add(key);
  gltf.scene.traverse((o) => { if (o.isMesh) o.frustumCulled = false; });
  // Frames are drawn only while playing or after a change; idle, the page does nothing.
  let camera, controls = null, dirty = true, looping = false, frame = null;
  const kick = () => {
    dirty = true;
    if (!looping && frame) { looping = true; requestAnimationFrame(frame); }
  };
  if (frag.get('view')) {  // the player's camera (tests)
    camera = new THREE.PerspectiveCamera();
    camera.matrixAutoUpdate = false;
    camera.matrixWorldInverse.fromArray(nums('view'));
    camera.matrixWorld.copy(camera.matrixWorldInverse).invert();
    camera.projectionMatrix.fromArray(nums('proj'));
    camera.projectionMatrixInverse.copy(camera.projectionMatrix).invert();
  } else {  // a front view framed on the face; drag to orbit
    const box = new THREE.Box3().setFromObject(gltf.scene);
    const c = box.getCenter(new THREE.Vector3()), size = box.getSize(new THREE.Vector3()).length();
    camera = new THREE.PerspectiveCamera(20, innerWidth / innerHeight, size / 100, size * 20);
    camera.position.set(c.x, c.y, c.z + 2.6 * size);
    controls = new OrbitControls(camera, renderer.domElement);
    controls.target.copy(c);
    controls.update();
    controls.addEventListener('change', kick);
  }
  addEventListener('resize', () => {
    renderer.setSize(innerWidth, innerHeight);
    if (controls) { camera.aspect = innerWidth / innerHeight; camera.updateProjectionMatrix(); }
    kick();
  });
  const mixer = new THREE.AnimationMixer(gltf.scene);
  if (gltf.animations.length) {
    mixer.clipAction(gltf.animations[0]).play();
    state.duration = gltf.animations[0].duration;
  }
  const audio = document.getElementById('audio');
  state.audio = !!audio;
  const slider = document.getElementById('time'), button = document.getElementById('play');
  const clock = document.getElementById('clock');
  slider.max = String(state.duration);
  let playing = false, t = 0, last = performance.now();
  const setTime = (x) => {
    t = Math.min(Math.max(x, 0), state.duration);
    mixer.setTime(t);
    slider.value = String(t);
    clock.textContent = t.toFixed(2) + ' / ' + state.duration.toFixed(2) + ' s';
    state.time = t;
    kick();
  };
  const play = () => {
    if (t >= state.duration) setTime(0);
    playing = state.playing = true;
    button.textContent = 'Pause';
    last = performance.now();
    kick();
    if (audio) { audio.currentTime = t; audio.play().catch(() => {}); }  // autoplay may be refused: the clock drives
  };
  const pause = () => {
    playing = state.playing = false;
    button.textContent = 'Play';
    if (audio) audio.pause();
  };
  button.addEventListener('click', () => (playing ? pause() : play()));
  slider.addEventListener('input', () => { setTime(Number(slider.value)); if (audio) audio.currentTime = t; });
  addEventListener('keydown', (e) => { if (e.code === 'Space') { e.preventDefault(); button.click(); } });
  if (frag.get('ui') === '0') document.getElementById('bar').style.display = 'none';
  frame = (now) => {
    if (playing) {
      if (audio && !audio.paused && !audio.ended && audio.currentTime <= state.duration) setTime(audio.currentTime);
      else setTime(t + (now - last) / 1000);
      if (t >= state.duration) pause();
    }
    last = now;
    if (dirty) {
      renderer.render(scene, camera);
      dirty = false;
    }
    report();
    if (playing) requestAnimationFrame(frame);
    else looping = false;
  };
  if (frag.has('t')) { setTime(Number(frag.get('t'))); pause(); } else { setTime(0); play(); }
  renderer.render(scene, camera);
  dirty = false;
  state.ready = true;
  report();
  document.title = 'ready';
  if (playing) { looping = true; requestAnimationFrame(frame); }
} catch (e) {
  state.error = String(e && e.stack || e);
  report();
  document.title = 'error';
}
</script></body></html>
)PAGE";

}  // namespace

std::string find_threejs() {
  std::vector<std::string> candidates;
  if (const char* env = std::getenv("FBA_THREEJS_DIR")) candidates.emplace_back(env);
#ifdef FBA_THREEJS_SOURCE_DIR
  candidates.emplace_back(FBA_THREEJS_SOURCE_DIR);
#endif
#ifdef FBA_THREEJS_INSTALL_DIR
  candidates.emplace_back(FBA_THREEJS_INSTALL_DIR);
#endif
  for (const std::string& c : candidates) {
    std::error_code ec;
    if (fs::is_regular_file(fs::path(c) / "build/three.module.min.js", ec)) return c;
  }
  return {};
}

Status write_html_viewer(const HtmlViewerOptions& options, const std::string& html_path) {
  const std::string dir = options.three_dir.empty() ? find_threejs() : options.three_dir;
  if (dir.empty())
    return Status::error(Errc::kIoError, html_path +
                                             ": three.js not found (run npm ci --prefix tests/threejs, or set "
                                             "FBA_THREEJS_DIR to the npm package three)");
  std::string model, three, bgu, gltf, orbit, licence;
  const fs::path root(dir);
  const std::pair<fs::path, std::string*> files[] = {
      {options.model_path, &model},
      {root / "build/three.module.min.js", &three},
      {root / "examples/jsm/utils/BufferGeometryUtils.js", &bgu},
      {root / "examples/jsm/loaders/GLTFLoader.js", &gltf},
      {root / "examples/jsm/controls/OrbitControls.js", &orbit},
      {root / "LICENSE", &licence}};
  for (const auto& [path, out] : files)
    if (!read_file(path, out)) return Status::error(Errc::kIoError, path.string() + ": cannot read");
  // GLTFLoader imports its helper by a relative path, which means nothing
  // inside a data: URL: name it by the import map's key instead.
  const std::string relative = "'../utils/BufferGeometryUtils.js'";
  if (gltf.find(relative) == std::string::npos)
    return Status::error(Errc::kIoError, (root / "examples/jsm/loaders/GLTFLoader.js").string() +
                                             ": not the expected three.js GLTFLoader (no " + relative + " import)");
  replace(&gltf, relative, "'three/addons/utils/BufferGeometryUtils.js'");
  // The licence text goes in an HTML comment: no "--" inside.
  for (std::size_t p; (p = licence.find("--")) != std::string::npos;) licence.replace(p, 2, "- -");

  std::string page = kPage;
  replace(&page, "@LICENSE@", "three.js (npm package three, MIT licence) is embedded below:\n" + licence);
  const std::string title = html_escape(options.title.empty() ? "animation" : options.title);
  replace(&page, "@TITLE@", title);
  replace(&page, "@TITLE@", title);
  replace(&page, "@THREE@", base64(three));
  replace(&page, "@BGU@", base64(bgu));
  replace(&page, "@GLTF@", base64(gltf));
  replace(&page, "@ORBIT@", base64(orbit));
  replace(&page, "@AUDIO@",
          options.audio_url.empty() ? std::string()
                                    : "<audio id=\"audio\" preload=\"auto\" src=\"" + html_escape(options.audio_url) +
                                          "\"></audio>");
  replace(&page, "@MODEL@", base64(model));
  codec::AtomicFile file;
  if (Status s = file.open(html_path); !s) return s;
  file.write(page);
  return file.commit();
}

}  // namespace fba::player
