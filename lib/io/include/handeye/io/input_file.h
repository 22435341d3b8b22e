// The one gate through which handeye reads an input file, and the log of what a run has read.
//
// ReadInputFile(path, kind) refuses, with an IoError naming the file:
//   - anything that is not a regular file once symlinks are resolved: a folder, a FIFO (reading
//     it would wait forever for a writer), a device such as /dev/zero (it never ends), a socket;
//     a symlink loop, a missing file, a file it may not read;
//   - a file larger than the limit of its kind (MaxInputBytes: a pose file is a few hundred
//     bytes, so 55 MB of "pose file" is an error, not 24 s and 2.7 GB of parsing).
// It opens without blocking, checks the opened file (not only the name), reads at most the limit,
// and adds the file to the input log.
//
// The input log lists every file read through the gate and every folder a reader listed
// (RecordInputFolder), since the last ClearInputLog(). The CLI's output guard (tools/cli/src/
// output.h) refuses an --out that is, contains or lies inside any of them, so a reader that goes
// through this gate has its files protected from being overwritten without the command doing
// anything.
//
// How to use it in a new reader:
//   const std::string text = io::ReadInputFile(path, io::InputKind::kPoseTable, sample_id);
//   io::RecordInputFolder(dir);   // a folder the reader lists (a dataset, a folder of pose files)
// YAML readers inside lib/io call internal::LoadYamlFile or internal::ParseYamlText
// (src/io_util.h): they read through this gate and also reject duplicate keys and extra documents
// (yaml_checks.h), so nothing in a YAML file is silently ignored. Images are read by
// detection::LoadImage, which reads its bytes through this gate too.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace handeye::io {

// What a file is, for its size limit and its message.
enum class InputKind {
  kPoseYaml,     // pose_fPe_<i>.yaml, pose_cPo_<i>.yaml, eMc.yaml (vpPoseVector): 1 MiB
  kManifest,     // dataset.yaml: 1 MiB
  kCameraFile,   // camera.xml, OpenCV camera YAML: 4 MiB
  kTruth,        // truth.yaml (may list many fixed points): 64 MiB
  kSmallText,    // chessboard-data.txt, squaresize.txt, tcp.yaml: 64 KiB
  kPoseTable,    // RobotPosesVec.txt, robot/tcp.txt, a TCP pose list: one row per sample: 64 MiB
  kPointFile,    // points_<i>.txt, pointUndistort/<k>_undistort.txt: 64 MiB
  kResultJson,   // result.json (per-sample residuals): 256 MiB
  kImage,        // colour or depth image: 512 MiB (decoded size: detection/image.h)
  kOther,        // anything else: 256 MiB
};

// Largest file of a kind, bytes, and the kind's name in messages ("pose file").
std::uint64_t MaxInputBytes(InputKind kind);
const char* InputKindName(InputKind kind);

// Reads the regular file `path` completely through the checks above. `sample_id` may be empty.
std::string ReadInputFile(const std::string& path, InputKind kind, const std::string& sample_id = "");

// Throws the IoError ReadInputFile would throw for `path`, without reading it (a file that a
// library other than ours opens, e.g. by name). Records it in the input log.
void CheckInputFile(const std::string& path, InputKind kind, const std::string& sample_id = "");

// A folder whose entries a reader listed (a dataset folder): recorded in the input log.
void RecordInputFolder(const std::string& dir);

struct LoggedInput {
  std::string path;      // as the reader was given it
  bool folder = false;   // RecordInputFolder
  std::uint64_t device = 0, inode = 0;  // of the file or folder when it was read
};
// Every input read or listed since the last ClearInputLog(), in the order first seen.
std::vector<LoggedInput> InputLog();
void ClearInputLog();

}  // namespace handeye::io
