// The side-by-side viewer (animopt view): a page that plays two glTF files in sync,
// the original on the left and the optimized one on the right, with one time
// scrubber, play/pause, a skeleton overlay and a ghost of the original pose drawn
// over the optimized one.
//
// The page opens from file:// with no network and no server: three.js r147 (the last
// release with classic, non-module scripts) is copied beside it, both files are
// embedded in models.js as base64 GLB (external buffers and images included), and
// Draco meshes decode on the page's thread with Draco's asm.js decoder (Chromium
// blocks fetch, workers from files and module imports on file:// pages). The page
// template is src/pipeline/viewer/; it exposes window.animoptViewer for tests.
#pragma once

#include <string>
#include <vector>

#include "animopt/export.h"
#include "animopt/gltf/gltf_io.h"
#include "animopt/status.h"

namespace animopt {

// Where the npm package `three` is looked for when no folder is given: the
// environment variable ANIMOPT_THREE_DIR when set and not empty; else, from the
// running executable's folder (/proc/self/exe), ../share/animopt/three where it holds
// threeFiles() (where `cmake --install` and the .deb put it, so a prefix or an
// unpacked .deb works wherever it is); else share/animopt/three beside the
// executable where that holds them (a build tree: configure links it to
// tools/viewer/node_modules/three, which scripts/setup installs); else the first.
// No path of the source or build tree is compiled in.
ANIMOPT_API std::string defaultThreeDir();

// The three.js files the page needs, relative to the package folder.
ANIMOPT_API const std::vector<std::string>& threeFiles();

// Checks that three_dir holds every file of threeFiles(). kUsage names the folder and
// the first missing file.
ANIMOPT_API Status checkThreeDir(const std::string& three_dir);

struct ViewOptions {
  std::string three_dir = defaultThreeDir();  // the npm package `three`, 0.147.0
};

// The page's files for two loaded documents, in the order to write them (index.html
// last): three.min.js, GLTFLoader.js, OrbitControls.js, three-LICENSE.txt, the Draco
// decoder (draco_decoder.js, draco-README.md) only when either file has Draco
// meshes, viewer.js, models.js and index.html. Each document is written as one GLB
// in memory (saveMemory, no edits); the images of a .gltf that live in files beside
// it are embedded too, and a missing one becomes a grey pixel with a warning in
// out_warnings (and on the page). Deterministic: the same inputs give the same bytes
// (file names appear, folders do not). Failures: kUsage (three.js not found),
// kInvalidInput (an image unreadable), or saveMemory's status.
ANIMOPT_API Result<std::vector<gltf::OutputFile>> viewPage(const gltf::Document& original,
                                                           const gltf::Document& optimized,
                                                           const ViewOptions& options = {},
                                                           std::vector<std::string>* out_warnings = nullptr);

// The folder the page goes to when none is given: beside the optimized file, its
// name with the extension replaced by ".view" ("out/walker.glb" -> "out/walker.view").
ANIMOPT_API std::string defaultViewDir(const std::string& optimized_path);

// kOutputFailure when dir exists and is not a folder (checked before anything is
// loaded or written).
ANIMOPT_API Status checkViewDir(const std::string& dir);

// Writes files into dir, creating it (and its parents) when absent, each file
// atomically, index.html last, so a page whose index.html is there is complete.
// Refuses (kOutputFailure) when dir exists and is not a folder, and (kUsage) when a
// file would replace one of `protect` (the inputs; also through links).
ANIMOPT_API Status writeViewPage(const std::string& dir, const std::vector<gltf::OutputFile>& files,
                                 const std::vector<std::string>& protect = {});

}  // namespace animopt
