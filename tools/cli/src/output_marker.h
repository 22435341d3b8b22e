// The marker file of a handeye output folder (output.h, rule 4), internal to the CLI.
//
//   handeye-output 1
//   # Written by handeye calibrate (handeye 0.7.0). handeye replaces this folder whole ...
//   <size> <checksum> <path>       one line per file handeye wrote, relative to the folder
//
// The checksum is FNV-1a (64 bit, hex) of the file's bytes: it tells a file changed since
// handeye wrote it, not a forgery.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>

namespace handeye::cli::marker {

struct FileEntry {
  std::uint64_t size = 0;
  std::uint64_t checksum = 0;
};
using Listing = std::map<std::string, FileEntry>;  // path relative to the folder -> entry

// FNV-1a of a file's bytes and its size; nullopt when it cannot be read.
std::optional<FileEntry> Fingerprint(const std::string& path);

// Every regular file below `dir` (the marker excepted), fingerprinted.
Listing ListFolder(const std::string& dir);

// The listing of `dir`'s marker; nullopt when there is none or it is not a marker.
std::optional<Listing> ReadMarker(const std::string& dir);
void WriteMarker(const std::string& dir, const Listing& listing, const std::string& command);

// Why `dir` (an existing folder) may not be replaced without --force; empty when it is empty, or
// a handeye output holding only the files of its marker, unchanged.
std::string WhyNotReplaceable(const std::string& dir);

// Whether the file's first MiB carries kOutputSignature (a file handeye wrote).
bool IsHandeyeFile(const std::string& path);

// Adds (or updates) `file` in the marker of the handeye output folder that holds it, if any
// (looked for in the file's folder and up to three folders above it).
void AddToEnclosingMarker(const std::string& file, const std::string& command);
// The handeye output folder that holds `path` (its folder or up to three above), or "".
std::string EnclosingOutputFolder(const std::string& path);

}  // namespace handeye::cli::marker
