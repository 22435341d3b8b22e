#include "handeye/io/camera_files.h"

#include <opencv2/core.hpp>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstring>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "handeye/io/error.h"
#include "handeye/io/file_util.h"
#include "handeye/io/input_file.h"
#include "io_util.h"

namespace handeye::io {
namespace {

// ---- A minimal XML reader, enough for vpXmlParserCamera files (elements, text, comments,
// declarations, entities; attributes are skipped). ViSP's bundled pugixml is not public, and
// vpXmlParserCamera::parse only returns SEQUENCE_ERROR and prints, so we parse ourselves to say
// what is wrong and where.
struct XmlNode {
  std::string name;
  std::string text;
  int line = 0;
  std::vector<std::unique_ptr<XmlNode>> children;

  const XmlNode* Child(const std::string& n) const {
    for (const auto& c : children)
      if (c->name == n) return c.get();
    return nullptr;
  }
  std::string Text() const {
    const auto b = text.find_first_not_of(" \t\r\n");
    if (b == std::string::npos) return "";
    const auto e = text.find_last_not_of(" \t\r\n");
    return text.substr(b, e - b + 1);
  }
};

class XmlReader {
 public:
  XmlReader(const std::string& text, const std::string& file) : s_(text), file_(file) {}

  std::unique_ptr<XmlNode> ParseDocument() {
    std::unique_ptr<XmlNode> root;
    while (true) {
      SkipMisc();
      if (pos_ >= s_.size()) break;
      if (root) Fail("content after the root element");
      if (s_[pos_] != '<') Fail("text outside the root element");
      root = ParseElement();
    }
    if (!root) Fail("no root element (empty file?)");
    return root;
  }

 private:
  [[noreturn]] void Fail(const std::string& what) const {
    throw IoError(file_, "", "malformed XML at line " + std::to_string(Line()) + ": " + what);
  }
  int Line() const {
    return 1 + static_cast<int>(std::count(s_.begin(), s_.begin() + static_cast<long>(std::min(pos_, s_.size())), '\n'));
  }
  bool StartsWith(const char* p) const { return s_.compare(pos_, std::strlen(p), p) == 0; }
  void SkipUntil(const char* end, const char* what) {
    const auto e = s_.find(end, pos_);
    if (e == std::string::npos) Fail(std::string("unterminated ") + what);
    pos_ = e + std::strlen(end);
  }
  // Whitespace, comments, <?...?> and <!DOCTYPE ...>.
  void SkipMisc() {
    while (pos_ < s_.size()) {
      if (std::isspace(static_cast<unsigned char>(s_[pos_]))) {
        ++pos_;
      } else if (StartsWith("<!--")) {
        SkipUntil("-->", "comment");
      } else if (StartsWith("<?")) {
        SkipUntil("?>", "declaration");
      } else if (StartsWith("<!")) {
        SkipUntil(">", "declaration");
      } else {
        break;
      }
    }
  }
  std::string ParseName() {
    const std::size_t b = pos_;
    while (pos_ < s_.size() && (std::isalnum(static_cast<unsigned char>(s_[pos_])) ||
                                s_[pos_] == '_' || s_[pos_] == '-' || s_[pos_] == '.' ||
                                s_[pos_] == ':')) {
      ++pos_;
    }
    if (pos_ == b) Fail("expected an element name");
    return s_.substr(b, pos_ - b);
  }
  void AppendText(std::string* out, std::size_t b, std::size_t e) {
    for (std::size_t i = b; i < e; ++i) {
      if (s_[i] != '&') {
        out->push_back(s_[i]);
        continue;
      }
      const auto semi = s_.find(';', i);
      if (semi == std::string::npos || semi > e) Fail("unterminated entity");
      const std::string ent = s_.substr(i + 1, semi - i - 1);
      if (ent == "amp") out->push_back('&');
      else if (ent == "lt") out->push_back('<');
      else if (ent == "gt") out->push_back('>');
      else if (ent == "quot") out->push_back('"');
      else if (ent == "apos") out->push_back('\'');
      else Fail("unknown entity &" + ent + ";");
      i = semi;
    }
  }
  std::unique_ptr<XmlNode> ParseElement() {
    // One call per level of nesting: bounded, so that a file of 100 000 nested elements is an
    // error rather than a stack overflow (a camera.xml is 4 levels deep).
    if (++depth_ > kMaxDepth) Fail("elements nested more than " + std::to_string(kMaxDepth) + " deep");
    struct Leave {
      int* d;
      ~Leave() { --*d; }
    } leave{&depth_};
    auto node = std::make_unique<XmlNode>();
    node->line = Line();
    ++pos_;  // '<'
    node->name = ParseName();
    // Skip attributes (camera.xml has none), honouring quotes.
    char quote = 0;
    while (pos_ < s_.size()) {
      const char c = s_[pos_];
      if (quote) {
        if (c == quote) quote = 0;
      } else if (c == '"' || c == '\'') {
        quote = c;
      } else if (c == '>' || c == '/') {
        break;
      }
      ++pos_;
    }
    if (pos_ >= s_.size()) Fail("unterminated tag <" + node->name + ">");
    if (s_[pos_] == '/') {
      if (pos_ + 1 >= s_.size() || s_[pos_ + 1] != '>') Fail("bad tag <" + node->name + ">");
      pos_ += 2;
      return node;
    }
    ++pos_;  // '>'
    while (true) {
      const auto lt = s_.find('<', pos_);
      if (lt == std::string::npos) Fail("element <" + node->name + "> is never closed");
      AppendText(&node->text, pos_, lt);
      pos_ = lt;
      if (StartsWith("<!--")) {
        SkipUntil("-->", "comment");
      } else if (StartsWith("<![CDATA[")) {
        const auto e = s_.find("]]>", pos_);
        if (e == std::string::npos) Fail("unterminated CDATA");
        node->text += s_.substr(pos_ + 9, e - pos_ - 9);
        pos_ = e + 3;
      } else if (StartsWith("</")) {
        pos_ += 2;
        const std::string name = ParseName();
        if (name != node->name) {
          Fail("</" + name + "> closes <" + node->name + "> opened at line " +
               std::to_string(node->line));
        }
        while (pos_ < s_.size() && std::isspace(static_cast<unsigned char>(s_[pos_]))) ++pos_;
        if (pos_ >= s_.size() || s_[pos_] != '>') Fail("bad closing tag </" + name);
        ++pos_;
        return node;
      } else if (StartsWith("<?")) {
        SkipUntil("?>", "processing instruction");
      } else {
        node->children.push_back(ParseElement());
      }
    }
  }

  static constexpr int kMaxDepth = 64;
  const std::string& s_;
  const std::string& file_;
  std::size_t pos_ = 0;
  int depth_ = 0;
};

double XmlNumber(const XmlNode& parent, const char* key, const std::string& file,
                 const std::string& where, bool required, double fallback = 0.0) {
  const XmlNode* n = parent.Child(key);
  if (!n) {
    if (!required) return fallback;
    throw IoError(file, "", where + " (line " + std::to_string(parent.line) + ") has no <" + key +
                                ">");
  }
  double v = 0;
  if (!internal::ParseDouble(n->Text(), &v)) {
    throw IoError(file, "", "<" + std::string(key) + "> at line " + std::to_string(n->line) +
                                " is not a number: '" + n->Text() + "'");
  }
  if (!std::isfinite(v)) {
    throw IoError(file, "", "<" + std::string(key) + "> at line " + std::to_string(n->line) +
                                " is not finite");
  }
  return v;
}

void CheckIntrinsics(const CameraIntrinsics& c, const std::string& file) {
  std::ostringstream os;
  if (!(c.fx_px > 0) || !(c.fy_px > 0)) {
    os << "focal lengths must be positive, found fx=" << c.fx_px << " fy=" << c.fy_px;
  } else if (c.width_px < 0 || c.height_px < 0) {
    os << "image size must not be negative, found " << c.width_px << "x" << c.height_px;
  } else if (!std::isfinite(c.cx_px) || !std::isfinite(c.cy_px)) {
    os << "principal point is not finite";
  } else {
    for (double d : c.distortion) {
      if (!std::isfinite(d)) {
        os << "distortion coefficient is not finite";
        break;
      }
    }
  }
  if (!os.str().empty()) throw IoError(file, "", os.str());
}

// ViSP's kdu: x_u = x_d * (1 + kdu * r_d^2). Least-squares inverse of x_d = x_u * (1 + kud r_u^2)
// over radii up to the image corner farthest from the principal point.
double FitKdu(const CameraIntrinsics& c) {
  const double kud = c.distortion[0];
  const double w = c.width_px > 0 ? c.width_px : 2.0 * c.cx_px;
  const double h = c.height_px > 0 ? c.height_px : 2.0 * c.cy_px;
  const double dx = std::max(std::abs(c.cx_px), std::abs(w - c.cx_px)) / c.fx_px;
  const double dy = std::max(std::abs(c.cy_px), std::abs(h - c.cy_px)) / c.fy_px;
  const double r_max = std::hypot(dx, dy);
  if (!(r_max > 0)) return -kud;
  double num = 0, den = 0;
  const int n = 200;
  for (int i = 1; i <= n; ++i) {
    const double r_u = r_max * i / n;
    const double r_d = r_u * (1.0 + kud * r_u * r_u);
    const double r_d3 = r_d * r_d * r_d;
    num += (r_u - r_d) * r_d3;
    den += r_d3 * r_d3;
  }
  return den > 0 ? num / den : -kud;
}


bool IsIntegral(double v) { return std::floor(v) == v && std::abs(v) < 1e9; }

}  // namespace

CameraIntrinsics ReadVispCameraXml(const std::string& path, const std::string& camera_name) {
  const std::string text = ReadInputFile(path, InputKind::kCameraFile);
  const std::unique_ptr<XmlNode> root = XmlReader(text, path).ParseDocument();
  if (root->name != "root") {
    throw IoError(path, "", "root element is <" + root->name +
                                ">, expected <root> (vpXmlParserCamera format)");
  }
  const XmlNode* camera = nullptr;
  std::vector<std::string> names;
  for (const auto& c : root->children) {
    if (c->name != "camera") continue;
    const XmlNode* n = c->Child("name");
    const std::string name = n ? n->Text() : "";
    names.push_back(name);
    if (camera == nullptr && (camera_name.empty() || name == camera_name)) camera = c.get();
  }
  if (camera == nullptr) {
    if (names.empty()) throw IoError(path, "", "no <camera> element");
    std::string list;
    for (const auto& n : names) list += (list.empty() ? "'" : ", '") + n + "'";
    throw IoError(path, "", "no camera named '" + camera_name + "' (found " + list + ")");
  }
  CameraIntrinsics c;
  const double w = XmlNumber(*camera, "image_width", path, "<camera>", false);
  const double h = XmlNumber(*camera, "image_height", path, "<camera>", false);
  if (!IsIntegral(w) || !IsIntegral(h) || w < 0 || h < 0) {
    throw IoError(path, "", "image_width/image_height must be non-negative integers");
  }
  c.width_px = static_cast<int>(w);
  c.height_px = static_cast<int>(h);

  const XmlNode* with = nullptr;
  const XmlNode* without = nullptr;
  std::vector<std::string> types;
  for (const auto& m : camera->children) {
    if (m->name != "model") continue;
    const XmlNode* t = m->Child("type");
    const std::string type = t ? t->Text() : "";
    types.push_back(type);
    if (type == "perspectiveProjWithDistortion" && !with) with = m.get();
    if (type == "perspectiveProjWithoutDistortion" && !without) without = m.get();
  }
  const XmlNode* model = with ? with : without;
  if (!model) {
    std::string list;
    for (const auto& t : types) list += (list.empty() ? "'" : ", '") + t + "'";
    throw IoError(path, "",
                  types.empty() ? "camera has no <model>"
                                : "no supported projection model (found " + list +
                                      "; supported: perspectiveProjWithDistortion, "
                                      "perspectiveProjWithoutDistortion)");
  }
  c.fx_px = XmlNumber(*model, "px", path, "<model>", true);
  c.fy_px = XmlNumber(*model, "py", path, "<model>", true);
  c.cx_px = XmlNumber(*model, "u0", path, "<model>", true);
  c.cy_px = XmlNumber(*model, "v0", path, "<model>", true);
  if (model == with) c.distortion[0] = XmlNumber(*model, "kud", path, "<model>", true);
  if (c.distortion[0] == 0.0) c.distortion[0] = 0.0;  // "-0" in ViSP files
  CheckIntrinsics(c, path);
  return c;
}

std::string FormatVispCameraXml(const CameraIntrinsics& c, const std::string& camera_name) {
  const auto& d = c.distortion;
  if (d[1] != 0.0 || d[2] != 0.0 || d[3] != 0.0 || d[4] != 0.0) {
    std::ostringstream os;
    os << "camera.xml can only hold k1 (ViSP kud), but this camera also has k2=" << d[1]
       << " p1=" << d[2] << " p2=" << d[3] << " k3=" << d[4]
       << "; write the OpenCV YAML (intrinsics.yaml) instead";
    throw IoError("camera.xml", "", os.str());
  }
  std::ostringstream os;
  os << "<?xml version=\"1.0\"?>\n"
        "<root>\n"
        "  <!--This file stores intrinsic camera parameters used\n"
        "   in the vpCameraParameters Class of ViSP available\n"
        "   at https://visp.inria.fr/download/ .\n"
        "   It can be read with the parse method of\n"
        "   the vpXmlParserCamera class.-->\n"
        "  <camera>\n"
        "    <!--Name of the camera-->\n"
        "    <name>" << XmlEscape(camera_name) << "</name>\n"
        "    <!--Size of the image on which camera calibration was performed-->\n"
        "    <image_width>" << c.width_px << "</image_width>\n"
        "    <image_height>" << c.height_px << "</image_height>\n"
        "    <!--Intrinsic camera parameters computed for each projection model-->\n"
        "    <model>\n"
        "      <!--Projection model type-->\n";
  const bool distorted = d[0] != 0.0;
  os << "      <type>" << (distorted ? "perspectiveProjWithDistortion" : "perspectiveProjWithoutDistortion")
     << "</type>\n"
        "      <!--Pixel ratio-->\n"
        "      <px>" << FormatDouble(c.fx_px) << "</px>\n"
        "      <py>" << FormatDouble(c.fy_px) << "</py>\n"
        "      <!--Principal point-->\n"
        "      <u0>" << FormatDouble(c.cx_px) << "</u0>\n"
        "      <v0>" << FormatDouble(c.cy_px) << "</v0>\n";
  if (distorted) {
    os << "      <!--Undistorted to distorted distortion parameter-->\n"
          "      <kud>" << FormatDouble(d[0]) << "</kud>\n"
          "      <!--Distorted to undistorted distortion parameter-->\n"
          "      <kdu>" << FormatDouble(FitKdu(c)) << "</kdu>\n";
  }
  os << "    </model>\n"
        "  </camera>\n"
        "</root>\n";
  return os.str();
}

void WriteVispCameraXml(const std::string& path, const CameraIntrinsics& camera,
                        const std::string& camera_name) {
  std::string content;
  try {
    content = FormatVispCameraXml(camera, camera_name);
  } catch (const IoError& e) {
    throw IoError(path, "", e.reason());
  }
  WriteFileAtomic(path, content);
}

namespace {

// The numbers of an OpenCV matrix node: a `!!opencv-matrix` map (rows, cols, dt, data) or a plain
// list. Read with yaml-cpp, not cv::FileStorage: OpenCV 4.6's YAML reader never returns on some
// malformed input (`%YAML:1.0\n r: 3\n.5\n-`, found by tests/fuzz), allocates the rows x cols a
// file claims before reading the data, and throws std::length_error on other input.
std::vector<double> OpenCvMatrix(const YAML::Node& n, const std::string& path, const std::string& what,
                                 int* rows, int* cols) {
  const std::string name = "'" + what + "'";
  if (n.IsSequence()) {
    *rows = static_cast<int>(n.size());
    *cols = 1;
    return internal::FiniteNumbers(n, n.size(), path, "", name);
  }
  if (!n.IsMap()) throw IoError(path, "", name + " must be an OpenCV matrix (rows, cols, data) or a list");
  int size[2] = {0, 0};
  const char* keys[2] = {"rows", "cols"};
  for (int i = 0; i < 2; ++i) {
    const double v = internal::FiniteNumber(n[keys[i]], path, "", name + " '" + keys[i] + "'");
    if (v != std::floor(v) || v < 1 || v > 16) {
      throw IoError(path, "", name + " '" + keys[i] + "' must be an integer from 1 to 16");
    }
    size[i] = static_cast<int>(v);
  }
  const YAML::Node dt = n["dt"];
  if (dt && (!dt.IsScalar() || (dt.Scalar() != "d" && dt.Scalar() != "f"))) {
    throw IoError(path, "", name + " 'dt' must be d or f (floating point)");
  }
  *rows = size[0];
  *cols = size[1];
  return internal::FiniteNumbers(n["data"], static_cast<std::size_t>(size[0] * size[1]), path, "",
                                 name + " 'data'");
}

// Levenshtein distance, to tell a misspelt key from another tool's key.
std::size_t EditDistance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = up;
    }
  }
  return row[b.size()];
}

int OpenCvInteger(const YAML::Node& n, const std::string& path, const std::string& what) {
  const double v = internal::FiniteNumber(n, path, "", "'" + what + "'");
  if (v != std::floor(v) || std::abs(v) > 1e9) throw IoError(path, "", "'" + what + "' must be an integer");
  return static_cast<int>(v);
}

}  // namespace

CameraIntrinsics ReadOpenCvCameraYaml(const std::string& path) {
  std::string text = ReadInputFile(path, InputKind::kCameraFile);
  // OpenCV writes "%YAML:1.0", which is not a YAML directive; it becomes a comment (same line count).
  if (text.rfind("%YAML", 0) == 0) text[0] = '#';
  const YAML::Node root = internal::ParseYamlText(text, path);
  if (!root.IsMap()) throw IoError(path, "", "expected an OpenCV FileStorage map with 'camera_matrix'");
  // Other keys (calibration_time, board_width, ...) are OpenCV's and ignored, but a misspelt
  // camera_matrix or distortion_coefficients would silently mean "no distortion": refused.
  for (const auto& kv : root) {
    if (!kv.first.IsScalar()) throw IoError(path, "", "a top-level key is a list or map, expected a plain name");
    const std::string key = kv.first.Scalar();
    for (const char* known : {"camera_matrix", "distortion_coefficients"}) {
      if (key != known && EditDistance(key, known) <= 3) {
        throw IoError(path, "", "unknown key '" + key + "' (did you mean '" + known + "'?)");
      }
    }
  }
  // ROS camera_info files name the model; the fisheye ("equidistant") one has 4 coefficients that
  // are not OpenCV's k1 k2 p1 p2.
  if (const YAML::Node model = root["distortion_model"]) {
    const std::string m = model.IsScalar() ? model.Scalar() : "";
    if (m != "plumb_bob" && m != "rational_polynomial") {
      throw IoError(path, "", "'distortion_model' '" + m +
                                  "' is not supported (supported: plumb_bob, rational_polynomial)");
    }
  }
  CameraIntrinsics c;
  const YAML::Node k_node = root["camera_matrix"];
  if (!k_node) throw IoError(path, "", "no 'camera_matrix'");
  int rows = 0, cols = 0;
  const std::vector<double> k = OpenCvMatrix(k_node, path, "camera_matrix", &rows, &cols);
  if (!((rows == 3 && cols == 3) || (k_node.IsSequence() && rows == 9))) {
    throw IoError(path, "", "'camera_matrix' must be 3x3, found " + std::to_string(rows) + "x" +
                                std::to_string(cols));
  }
  if (k[1] != 0.0 || k[3] != 0.0 || k[6] != 0.0 || k[7] != 0.0 || k[8] != 1.0) {
    throw IoError(path, "", "'camera_matrix' must be [fx 0 cx; 0 fy cy; 0 0 1] (no skew)");
  }
  c.fx_px = k[0];
  c.fy_px = k[4];
  c.cx_px = k[2];
  c.cy_px = k[5];
  if (const YAML::Node d_node = root["distortion_coefficients"]) {
    const std::vector<double> d = OpenCvMatrix(d_node, path, "distortion_coefficients", &rows, &cols);
    const int n = static_cast<int>(d.size());
    if (n != 4 && n != 5 && n != 8 && n != 12 && n != 14) {
      throw IoError(path, "", "'distortion_coefficients' must have 4, 5, 8, 12 or 14 entries, found " +
                                  std::to_string(n));
    }
    for (int i = 0; i < n; ++i) {
      if (i < 5) {
        c.distortion[static_cast<std::size_t>(i)] = d[static_cast<std::size_t>(i)];
      } else if (d[static_cast<std::size_t>(i)] != 0.0) {
        throw IoError(path, "", "'distortion_coefficients' entry " + std::to_string(i + 1) +
                                    " is non-zero: only k1, k2, p1, p2, k3 are supported");
      }
    }
  }
  if (root["image_width"]) c.width_px = OpenCvInteger(root["image_width"], path, "image_width");
  if (root["image_height"]) c.height_px = OpenCvInteger(root["image_height"], path, "image_height");
  CheckIntrinsics(c, path);
  return c;
}

std::string FormatOpenCvCameraYaml(const CameraIntrinsics& c) {
  cv::FileStorage fs(".yaml", cv::FileStorage::WRITE | cv::FileStorage::MEMORY |
                                  cv::FileStorage::FORMAT_YAML);
  fs << "image_width" << c.width_px;
  fs << "image_height" << c.height_px;
  cv::Mat k = (cv::Mat_<double>(3, 3) << c.fx_px, 0, c.cx_px, 0, c.fy_px, c.cy_px, 0, 0, 1);
  cv::Mat d(5, 1, CV_64F);
  for (int i = 0; i < 5; ++i) d.at<double>(i) = c.distortion[static_cast<std::size_t>(i)];
  fs << "camera_matrix" << k;
  fs << "distortion_coefficients" << d;
  return fs.releaseAndGetString();
}

void WriteOpenCvCameraYaml(const std::string& path, const CameraIntrinsics& camera) {
  WriteFileAtomic(path, FormatOpenCvCameraYaml(camera));
}

CameraIntrinsics ReadCameraFile(const std::string& path) {
  auto ends_with = [&](const char* ext) {
    const std::string e(ext);
    return path.size() >= e.size() && path.compare(path.size() - e.size(), e.size(), e) == 0;
  };
  if (ends_with(".xml")) return ReadVispCameraXml(path);
  if (ends_with(".yaml") || ends_with(".yml")) return ReadOpenCvCameraYaml(path);
  throw IoError(path, "", "unknown camera file type (expected .xml for ViSP or .yaml/.yml for OpenCV)");
}

}  // namespace handeye::io
