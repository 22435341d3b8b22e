// The input gate (input_file.h), the YAML checks (yaml_checks.h), the text scanners
// (text_scan.h) and the image header checks (image_header.h), one by one.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <random>

#include "handeye/io/error.h"
#include "handeye/io/file_util.h"
#include "handeye/io/image_header.h"
#include "handeye/io/input_file.h"
#include "handeye/io/pose_yaml.h"
#include "handeye/io/text_scan.h"
#include "handeye/io/yaml_checks.h"
#include "handeye/test/datasets.h"

namespace handeye::io {
namespace {

namespace fs = std::filesystem;

std::string Write(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
  return path;
}

std::string ErrorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const IoError& e) {
    return e.what();
  }
  return "";
}

bool Contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

TEST(InputGate, RefusesWhatIsNotARegularFileAndNamesIt) {
  const std::string dir = test::ScratchDir("gate_special");
  fs::create_directories(dir + "/folder");
  ASSERT_EQ(mkfifo((dir + "/fifo").c_str(), 0644), 0);
  fs::create_symlink("/dev/zero", dir + "/zero");
  fs::create_symlink("loop", dir + "/loop");
  const auto start = std::chrono::steady_clock::now();
  EXPECT_TRUE(Contains(ErrorOf([&] { ReadInputFile(dir + "/folder", InputKind::kPoseYaml); }), "folder: is a directory, expected a file"));
  EXPECT_TRUE(Contains(ErrorOf([&] { ReadInputFile(dir + "/fifo", InputKind::kPoseYaml, "3"); }),
                       "fifo (sample 3): is a named pipe (FIFO), not a regular file"));
  EXPECT_TRUE(Contains(ErrorOf([&] { ReadInputFile(dir + "/zero", InputKind::kManifest); }), "zero: is a character device"));
  EXPECT_TRUE(Contains(ErrorOf([&] { ReadInputFile(dir + "/loop", InputKind::kOther); }), "symlink loop"));
  EXPECT_TRUE(Contains(ErrorOf([&] { ReadInputFile(dir + "/missing", InputKind::kOther); }), "missing: file does not exist"));
  EXPECT_TRUE(Contains(ErrorOf([&] { ReadInputFile("", InputKind::kOther); }), "no file name given"));
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(2));  // nothing waits for a writer
}

TEST(InputGate, EachKindHasItsSizeLimit) {
  const std::string dir = test::ScratchDir("gate_size");
  const std::string big = Write(dir + "/big.yaml", std::string(MaxInputBytes(InputKind::kPoseYaml) + 1, '#'));
  EXPECT_TRUE(Contains(ErrorOf([&] { ReadInputFile(big, InputKind::kPoseYaml, "2"); }),
                       "big.yaml (sample 2): is 1048577 bytes, more than the 1 MiB a pose file can be"));
  EXPECT_EQ(ReadInputFile(big, InputKind::kPointFile).size(), MaxInputBytes(InputKind::kPoseYaml) + 1);
  const std::string exact = Write(dir + "/exact.yaml", std::string(MaxInputBytes(InputKind::kPoseYaml), '#'));
  EXPECT_EQ(ReadInputFile(exact, InputKind::kPoseYaml).size(), MaxInputBytes(InputKind::kPoseYaml));
  EXPECT_TRUE(Contains(ErrorOf([&] { ReadInputFile(Write(dir + "/s.txt", std::string(70000, '1')), InputKind::kSmallText); }),
                       "more than the 64 KiB"));
  for (InputKind k : {InputKind::kPoseYaml, InputKind::kManifest, InputKind::kCameraFile, InputKind::kTruth, InputKind::kSmallText,
                      InputKind::kPoseTable, InputKind::kPointFile, InputKind::kResultJson, InputKind::kImage, InputKind::kOther})
    EXPECT_GE(MaxInputBytes(k), 64u * 1024) << InputKindName(k);
}

TEST(InputGate, LogsEveryFileReadAndFolderListed) {
  const std::string dir = test::ScratchDir("gate_log");
  const std::string a = Write(dir + "/a.txt", "a");
  ClearInputLog();
  ReadInputFile(a, InputKind::kOther);
  ReadFileToString(a);  // the same file once
  RecordInputFolder(dir);
  const std::vector<LoggedInput> log = InputLog();
  ASSERT_EQ(log.size(), 2u);
  EXPECT_EQ(log[0].path, a);
  EXPECT_FALSE(log[0].folder);
  struct stat st {};
  ASSERT_EQ(::stat(a.c_str(), &st), 0);
  EXPECT_EQ(log[0].inode, static_cast<std::uint64_t>(st.st_ino));
  EXPECT_TRUE(log[1].folder);
  ClearInputLog();
  EXPECT_TRUE(InputLog().empty());
}

TEST(YamlChecks, DuplicateKeysAreNamedWithBothLines) {
  EXPECT_TRUE(Contains(ErrorOf([] { CheckYamlText("a: 1\nb: 2\na: 3\n", "f.yaml"); }),
                       "f.yaml: duplicate key 'a' at line 3 in the top level (first at line 1)"));
  EXPECT_TRUE(Contains(ErrorOf([] { CheckYamlText("target:\n  type: x\n  type: y\n", "f.yaml", "4"); }),
                       "f.yaml (sample 4): duplicate key 'type' at line 3 in 'target' (first at line 2)"));
  EXPECT_TRUE(Contains(ErrorOf([] { CheckYamlText("l:\n  - {id: 1, id: 2}\n", "f.yaml"); }), "duplicate key 'id' at line 2 in 'l' item 1"));
  EXPECT_TRUE(Contains(ErrorOf([] { CheckYamlText("'a': 1\na: 2\n", "f.yaml"); }), "duplicate key 'a'"));  // quoting does not matter
  EXPECT_TRUE(Contains(ErrorOf([] { CheckYamlText("~: 1\nnull: 2\n", "f.yaml"); }), "duplicate key '~ (null)'"));
  EXPECT_TRUE(Contains(ErrorOf([] { CheckYamlText("a: 1\n---\nb: 2\n", "f.yaml"); }), "a second YAML document starts at line 2"));
  EXPECT_TRUE(Contains(ErrorOf([] { CheckYamlText("a: [1\n", "f.yaml"); }), "malformed YAML at line"));
  // Same key in different maps, list items, values equal to keys: all fine.
  EXPECT_EQ(ErrorOf([] { CheckYamlText("a: {x: 1}\nb: {x: 1}\nl: [x, x]\nx: x\n", "f.yaml"); }), "");
  EXPECT_EQ(ErrorOf([] { CheckYamlText("", "f.yaml"); }), "");
  EXPECT_EQ(ErrorOf([] { CheckYamlText("# only a comment\n", "f.yaml"); }), "");
  EXPECT_EQ(ErrorOf([] { CheckYamlText("---\na: 1\n...\n", "f.yaml"); }), "");
}

TEST(YamlChecks, AliasesAreNotExpanded) {
  // Nine levels of ten aliases: 10^9 nodes if expanded; the check follows the text once.
  std::string text = "a0: &a0 [x, x, x, x, x, x, x, x, x, x]\n";
  for (int i = 1; i < 10; ++i) {
    text += "a" + std::to_string(i) + ": &a" + std::to_string(i) + " [";
    for (int k = 0; k < 10; ++k) text += std::string(k ? ", " : "") + "*a" + std::to_string(i - 1);
    text += "]\n";
  }
  const auto start = std::chrono::steady_clock::now();
  EXPECT_EQ(ErrorOf([&] { CheckYamlText(text, "laughs.yaml"); }), "");
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(2));
}

TEST(YamlChecks, PoseFilesWithTwoDataKeysAreRefused) {
  const std::string dir = test::ScratchDir("yaml_dup_pose");
  const std::string f = Write(dir + "/pose_fPe_1.yaml", "rows: 6\ncols: 1\ndata: [0.4, 0.1, 0.5, 0, 0, 0]\ndata: [9, 9, 9, 0, 0, 0]\n");
  EXPECT_TRUE(Contains(ErrorOf([&] { ReadVispPoseYaml(f, "1"); }), "duplicate key 'data' at line 4"));
}

TEST(TextScan, BoardSizes) {
  long c = 0, r = 0;
  EXPECT_TRUE(ScanBoardSize("9x6", &c, &r));
  EXPECT_EQ(c, 9);
  EXPECT_EQ(r, 6);
  EXPECT_TRUE(ScanBoardSize(" 28 X 17 ", &c, &r));
  EXPECT_EQ(c, 28);
  for (const char* bad : {"", "x", "9x", "x6", "9by6", "9x6x3", "-9x6", "9.5x6", "9x6 mm", "1234567890123456789x2"})
    EXPECT_FALSE(ScanBoardSize(bad, &c, &r)) << bad;
  EXPECT_FALSE(ScanBoardSize(std::string(1 << 20, '9') + "x6", &c, &r));  // 1 MiB: refused, no overflow
}

TEST(TextScan, Lengths) {
  double v = 0;
  std::string unit;
  EXPECT_TRUE(ScanLength("26.2mm", {"m", "mm"}, false, &v, &unit));
  EXPECT_DOUBLE_EQ(v, 26.2);
  EXPECT_EQ(unit, "mm");
  EXPECT_TRUE(ScanLength(" 0.0262 ", {"m", "mm"}, true, &v, &unit));
  EXPECT_EQ(unit, "");
  EXPECT_TRUE(ScanLength("2e-2 m", {"m"}, false, &v, &unit));
  EXPECT_DOUBLE_EQ(v, 0.02);
  EXPECT_TRUE(ScanLength(".5cm", {"cm"}, false, &v, &unit));
  EXPECT_TRUE(ScanLength("-3 m", {"m"}, false, &v, &unit));  // the caller decides about the sign
  for (const char* bad : {"", "mm", "1 km", "1mmm", "nan m", "inf m", "1e999 m", "0x10 m", "1..2 m", "1 m m", "1e m"})
    EXPECT_FALSE(ScanLength(bad, {"m", "mm"}, false, &v, &unit)) << bad;
  EXPECT_FALSE(ScanLength(std::string(1 << 20, '1') + "mm", {"mm"}, false, &v, &unit));
  EXPECT_FALSE(ScanLength(std::string(1 << 20, ' '), {"mm"}, true, &v, &unit));
}

TEST(TextScan, SampleFileNames) {
  std::string id, prefix, frame;
  EXPECT_TRUE(MatchNumbered("pose_fPe_12.yaml", "pose_fPe_", ".yaml", &id));
  EXPECT_EQ(id, "12");
  for (const char* bad : {"pose_fPe_.yaml", "pose_fPe_-7.yaml", "pose_fPe_ 7.yaml", "pose_fPe_7.yml", "pose_fPe_\xd9\xa7.yaml",
                          "pose_fPe_7.yaml.bak", "pose_fpe_7.yaml"})
    EXPECT_FALSE(MatchNumbered(bad, "pose_fPe_", ".yaml", &id)) << bad;
  EXPECT_TRUE(MatchNumbered("IMAGE-3.PNG", "image-", ".png", &id, true));
  EXPECT_TRUE(MatchNumberedWithExtension("Image-07.JPeG", "image-", {"png", "jpeg"}, &id));
  EXPECT_EQ(id, "07");
  EXPECT_TRUE(MatchAfterPrefix("franka_pose_rPe_3.yaml", "pose_rPe_", ".yaml", &prefix, &id));
  EXPECT_EQ(prefix, "franka_");
  EXPECT_TRUE(MatchAfterPrefix("a_pose_fPe_1_pose_fPe_2.yaml", "pose_fPe_", ".yaml", &prefix, &id));
  EXPECT_EQ(prefix, "a_pose_fPe_1_");  // the longest prefix, as a greedy (.*) takes
  EXPECT_EQ(id, "2");
  const NamePattern p("d{id}_{frame}.png");
  EXPECT_TRUE(p.Match("d12_3.png", &id, &frame));
  EXPECT_EQ(id, "12");
  EXPECT_EQ(frame, "3");
  EXPECT_FALSE(p.Match("d12_.png", &id, &frame));
  const NamePattern adjacent("{id}{frame}.png");
  EXPECT_TRUE(adjacent.Match("1234.png", &id, &frame));
  EXPECT_EQ(id, "123");  // greedy, as the regex it replaces
  EXPECT_EQ(frame, "4");
  const auto start = std::chrono::steady_clock::now();
  EXPECT_FALSE(adjacent.Match(std::string(250, '1') + ".pn", &id, &frame));
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(1));
}

// The reference: every split of the name among the parts, tried in the order of a greedy regex
// (each placeholder its longest run of digits first). Exponential; for short names only.
bool ReferenceMatch(const std::vector<std::pair<std::string, int>>& parts, std::size_t k, const std::string& rest,
                    std::string* id, std::string* frame) {
  if (k == parts.size()) return rest.empty();
  const auto& [literal, slot] = parts[k];
  if (slot == 0) return rest.compare(0, literal.size(), literal) == 0 && ReferenceMatch(parts, k + 1, rest.substr(literal.size()), id, frame);
  std::size_t n = 0;
  while (n < rest.size() && rest[n] >= '0' && rest[n] <= '9') ++n;
  for (; n >= 1; --n) {
    if (ReferenceMatch(parts, k + 1, rest.substr(n), id, frame)) {
      *(slot == 1 ? id : frame) = rest.substr(0, n);
      return true;
    }
  }
  return false;
}

// Random patterns of up to 6 parts (literals from "_", "1", "a1"; {id}; {frame}) against random
// names of digits, '_' and 'a': NamePattern matches exactly when the reference does, with the
// same digits in each placeholder.
TEST(TextScan, NamePatternAgreesWithTheGreedyReference) {
  std::mt19937 rng(7);
  const std::vector<std::string> literals = {"_", "1", "a1"};
  int matched = 0;
  for (int trial = 0; trial < 20000; ++trial) {
    std::vector<std::pair<std::string, int>> parts;
    std::string pattern;
    const int count = 1 + static_cast<int>(rng() % 6);
    for (int k = 0; k < count; ++k) {
      const int kind = static_cast<int>(rng() % 4);
      if (kind == 0 || kind == 1) {
        parts.push_back({"", kind + 1});
        pattern += kind == 0 ? "{id}" : "{frame}";
      } else {
        const std::string& lit = literals[rng() % literals.size()];
        if (!parts.empty() && parts.back().second == 0) parts.back().first += lit;
        else parts.push_back({lit, 0});
        pattern += lit;
      }
    }
    std::string name;
    const int len = static_cast<int>(rng() % 12);
    for (int c = 0; c < len; ++c) name += "0123456789_a"[rng() % 12];
    std::string id, frame, ref_id, ref_frame;
    const bool got = NamePattern(pattern).Match(name, &id, &frame);
    const bool want = ReferenceMatch(parts, 0, name, &ref_id, &ref_frame);
    ASSERT_EQ(got, want) << pattern << " on " << name;
    if (want) {
      ++matched;
      EXPECT_EQ(id, ref_id) << pattern << " on " << name;
      EXPECT_EQ(frame, ref_frame) << pattern << " on " << name;
    }
  }
  EXPECT_GT(matched, 500);  // the trials exercise matches, not only refusals
}

// A minimal valid 1x1 grey PNG (IHDR, IDAT, IEND with their CRCs).
std::string TinyPng() {
  static const unsigned char png[] = {
      0x89, 0x50, 0x4E, 0x47, 0x0D, 0x0A, 0x1A, 0x0A, 0x00, 0x00, 0x00, 0x0D, 0x49, 0x48, 0x44, 0x52, 0x00, 0x00, 0x00, 0x01,
      0x00, 0x00, 0x00, 0x01, 0x08, 0x00, 0x00, 0x00, 0x00, 0x3A, 0x7E, 0x9B, 0x55, 0x00, 0x00, 0x00, 0x0A, 0x49, 0x44, 0x41,
      0x54, 0x78, 0x9C, 0x63, 0x60, 0x00, 0x00, 0x00, 0x02, 0x00, 0x01, 0x48, 0xAF, 0xA4, 0x71, 0x00, 0x00, 0x00, 0x00, 0x49,
      0x45, 0x4E, 0x44, 0xAE, 0x42, 0x60, 0x82};
  return std::string(reinterpret_cast<const char*>(png), sizeof(png));
}

TEST(ImageHeader, PngSizeAndStructure) {
  const std::string png = TinyPng();
  const auto h = ReadImageHeader(png);
  ASSERT_TRUE(h);
  EXPECT_EQ(h->format, "png");
  EXPECT_EQ(h->width, 1);
  EXPECT_EQ(h->height, 1);
  std::string why;
  EXPECT_TRUE(CheckPngStructure(png, &why)) << why;
  EXPECT_FALSE(CheckPngStructure(png.substr(0, 40), &why));
  EXPECT_TRUE(Contains(why, "truncated")) << why;
  std::string flipped = png;
  flipped[45] = static_cast<char>(flipped[45] ^ 0x01);  // a byte of the IDAT data
  EXPECT_FALSE(CheckPngStructure(flipped, &why));
  EXPECT_TRUE(Contains(why, "CRC of the IDAT chunk")) << why;
  std::string huge = png;
  huge[16] = 0x7F;  // width 2^31 - ...: the header says so, nothing is decoded
  EXPECT_GT(ReadImageHeader(huge)->width, 1000000000LL);
}

TEST(ImageHeader, OtherFormatsAndGarbage) {
  const auto pnm = ReadImageHeader("P5\n# comment\n100000 200000\n255\n");
  ASSERT_TRUE(pnm);
  EXPECT_EQ(pnm->width, 100000);
  EXPECT_EQ(pnm->height, 200000);
  std::string bmp(26, '\0');
  bmp[0] = 'B';
  bmp[1] = 'M';
  bmp[18] = 0x10;  // 16
  bmp[22] = static_cast<char>(0xF0);  // -16 (top-down)
  bmp[23] = bmp[24] = bmp[25] = static_cast<char>(0xFF);
  const auto b = ReadImageHeader(bmp);
  ASSERT_TRUE(b);
  EXPECT_EQ(b->width, 16);
  EXPECT_EQ(b->height, 16);
  EXPECT_FALSE(ReadImageHeader("not an image"));
  EXPECT_FALSE(ReadImageHeader(""));
  EXPECT_FALSE(ReadImageHeader(std::string("\xFF\xD8\xFF", 3)));
  std::string why;
  EXPECT_FALSE(CheckPngStructure("GIF89a", &why));
}

}  // namespace
}  // namespace handeye::io
