// Where a command writes, and the rule every output follows (docs/CLI.md, "Output safety").
//
// Every command that writes registers --out and --force through OutputFlags and writes only
// through OutputFolder (a folder of results) or OutputFile (one file). There is no other way to
// write an output; tests/cli/output_safety_test.cpp runs every command that has --out
// (CommandsWithOut) against the rule, so a new command is checked as soon as it exists.
//
// The rule, checked before anything is written and again just before the output is put in place:
//  1. --out names a usable path: not empty, no part longer than a file name can be.
//  2. With symlinks resolved on both sides (and compared by device and inode too, so that a
//     symlink, a hard link, a bind mount, `..` or a trailing slash cannot hide it), --out is not,
//     does not contain, and does not lie inside any input of the run: the folders and files the
//     command names (RunInputs) and every file and folder the libraries read (io::InputLog). The
//     one exception: a file may be added to a result folder being read that is itself a handeye
//     output (RunInputs::AddResultFolder; evaluate writes evaluation.json there).
//  3. --out is not the file-system root, the home folder, the working folder or a folder above
//     one of them; an existing folder that is shared (sticky bit, such as /tmp), a mount point or
//     another user's is never replaced.
//  4. An existing folder is replaced only when it is empty, or when it is a handeye output: it
//     carries the marker file `.handeye-output`, which lists every file handeye wrote into it
//     with its size and checksum, and it holds nothing else (no file added or changed since).
//     An existing file is replaced only when handeye wrote it (its text carries
//     kOutputSignature). Anything else needs --force. A file where a folder is to go, a folder
//     where a file is to go, a file with other hard links, and a device or FIFO are never
//     replaced, --force or not.
// A violation is an InputError (exit 2) naming --out, what it would have touched and why; nothing
// is written. Folders are staged beside the target, flushed to disk once (io::DeferredSync) and
// swapped in by one rename at Commit(); files are written atomically (io::WriteFileAtomic).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "handeye/io/file_util.h"

namespace CLI {
class App;
class Option;
}

namespace handeye::cli {

// Every output file handeye writes carries this word (a comment in YAML and XML, the key
// of that name in JSON), and every output folder the marker file of that name.
constexpr const char* kOutputSignature = "handeye-output";
constexpr const char* kOutputMarkerFile = ".handeye-output";

struct OutputFlags {
  std::string out;
  bool force = false;
  std::string command;             // "calibrate": for the marker and messages
  CLI::Option* option = nullptr;   // --out, once registered
  // --out (required unless `required` is false) and --force.
  void Register(CLI::App* sub, const std::string& command_name, const std::string& help, bool required = true);
  // Whether --out was on the command line (for a command whose --out is optional); `--out ""`
  // counts, and the guard then refuses the empty name.
  bool given() const;
};

// The inputs a command names on its command line, in addition to the input log.
class RunInputs {
 public:
  void AddFolder(const std::string& path, const std::string& what);  // what: "--dataset"
  void AddFile(const std::string& path, const std::string& what);
  // A folder of results being read, into which an output file may be added when it is a handeye
  // output folder.
  void AddResultFolder(const std::string& path, const std::string& what);

  struct Entry {
    std::string path, what;
    bool folder = false, result = false;
  };
  const std::vector<Entry>& entries() const { return entries_; }

 private:
  std::vector<Entry> entries_;
};

// Checks the rule for a folder output early (before the work of a long run), for the inputs known
// so far. OutputFolder checks again with everything read by then.
void CheckFolderOutput(const OutputFlags& flags, const RunInputs& inputs);
void CheckFileOutput(const OutputFlags& flags, const RunInputs& inputs);

// Writes a whole output folder at once: files go into a hidden sibling folder (path()), and
// Commit() checks the rule again, writes the marker and swaps the folder into place. If the
// command fails before Commit(), the staged folder is removed and --out is untouched.
class OutputFolder {
 public:
  OutputFolder(const OutputFlags& flags, const RunInputs& inputs);
  ~OutputFolder();
  OutputFolder(const OutputFolder&) = delete;
  OutputFolder& operator=(const OutputFolder&) = delete;
  const std::string& path() const { return staged_; }
  const std::string& target() const { return final_; }  // --out with symlinks resolved
  void Commit();

 private:
  OutputFlags flags_;
  RunInputs inputs_;
  std::string final_;
  std::string staged_;
  std::unique_ptr<io::DeferredSync> deferred_;  // the staged files are flushed once, in Commit()
  bool committed_ = false;
};

// One output file. Write() checks the rule again and writes atomically; the content must carry
// kOutputSignature. A file added to a handeye output folder is added to its marker.
class OutputFile {
 public:
  OutputFile(const OutputFlags& flags, const RunInputs& inputs);
  const std::string& target() const { return final_; }
  void Write(const std::string& content);

 private:
  OutputFlags flags_;
  RunInputs inputs_;
  std::string final_;
};

}  // namespace handeye::cli
