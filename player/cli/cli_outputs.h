// How the file-writing sub-commands commit their outputs, so that a batch can
// kill and rerun them: every output appears complete or not at all.
//
// Files are written through codec::AtomicFile (temp + rename). A folder of
// frames is a StagedDir: it is filled under a temporary name beside its target
// and renamed into place at the end; outputs whose paths lie inside the folder
// (`render -o out --sheet out/sheet.png`) are staged inside it and appear with
// it. Because of that, "an output exists" means "it is complete", which is all
// `--skip-existing` checks.
#pragma once

#include <string>
#include <vector>

#include "fba/standard/status.h"
#include "player/cli/cli_args.h"

namespace fba::player {

// The `--skip-existing` option every file-writing command accepts.
inline OptionSpec skip_existing_option() { return {"skip-existing", false}; }

// True when `--skip-existing` was given and every path of `outputs` exists (a
// file or a folder). Then prints "skipped IN: outputs exist" on stdout, and the
// command returns 0 without reading IN. Empty paths are ignored.
bool skip_existing(const ParsedArgs& args, const std::string& input, const std::vector<std::string>& outputs);

// A folder that appears complete or not at all.
//
// open(dir) creates "<dir>.tmp-<pid>" beside `dir` (the parent folders of
// `dir` are created when missing). commit() renames it to `dir`; when `dir`
// already exists the two are swapped atomically (renameat2 RENAME_EXCHANGE;
// two renames where the file system lacks it), the entries of the old folder
// that this run did not write and that are not frame files (frame_NNNNN.png)
// are moved into the new one, and the rest of the old folder is deleted.
// Destruction without commit() deletes the temporary folder.
//
// When `dir` is the working directory or contains it, renaming it would move
// the caller's shell: the folder is then used in place (written directly, not
// atomically; in_place() is true).
class StagedDir {
 public:
  StagedDir() = default;
  ~StagedDir();
  StagedDir(const StagedDir&) = delete;
  StagedDir& operator=(const StagedDir&) = delete;

  // Errors: kIoError (dir is a file, cannot create the folders).
  Status open(const std::string& dir);
  // Where to write the folder's contents now (the temporary folder).
  const std::string& path() const { return temp_; }
  // `file` itself when it lies outside the folder; else its place inside the
  // temporary folder (parent folders created). Errors: kIoError.
  Status stage(const std::string& file, std::string* staged) const;
  // Errors: kIoError naming the folder (the temporary folder is then deleted).
  Status commit();
  void abandon();
  bool in_place() const { return in_place_; }

 private:
  std::string final_;
  std::string temp_;
  bool in_place_ = false;
};

}  // namespace fba::player
