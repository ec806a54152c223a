#include "drogue/camera/calibration_io.h"

#include <cmath>
#include <cctype>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

#include <opencv2/core/persistence.hpp>

#include "drogue/util/error.h"
#include "drogue/util/file.h"
#include "drogue/util/parse_number.h"

namespace drogue {
namespace {

// The matrix under `key`, which must be rows x cols (a distortion vector may be stored as a
// row or as a column).
cv::Mat ReadMatrix(const cv::FileStorage& fs, const std::string& path, const std::string& key,
                   int rows, int cols) {
  cv::Mat m = ReadStorageMatrix(fs, path, key);
  if (rows == 1 && m.cols == 1) m = m.t();
  CheckInput(m.rows == rows && m.cols == cols,
             path + ": key " + key + " must be " + std::to_string(rows) + "x" +
                 std::to_string(cols) + ", found " + std::to_string(m.rows) + "x" +
                 std::to_string(m.cols));
  return m;
}

// Refuses the YAML layouts on which OpenCV 4.6's parser never returns: when the top-level
// collection ends before the end of the file it skips three characters (a `---` or `...`
// assumed) and then spins on any `-` that does not begin `---` (an indented top-level list
// followed by a line "x  - 2", or "...", then "- x"). drogue's files are one document whose
// top level is a map at column 0, which ends only at the end of the file; so the first line
// that is not blank, a comment, a %directive or a lone `---` must begin with a key at column
// 0, and no line may begin with `...` (this also keeps every key lookup, which asserts that
// the top level is a map, from throwing cv::Exception). FileStorage reads a file that begins with { as JSON
// and one that begins with <?xml as XML (after a UTF-8 byte order mark): those are left to
// their parsers.
void CheckYamlLayout(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::string head(8, '\0');
  in.read(head.data(), static_cast<std::streamsize>(head.size()));
  head.resize(static_cast<std::size_t>(in.gcount()));
  if (head.rfind("\xEF\xBB\xBF", 0) == 0) head.erase(0, 3);
  if (head.rfind("{", 0) == 0 || head.rfind("<?xml", 0) == 0) return;
  in.clear();
  in.seekg(0);
  bool marker_seen = false, map_seen = false;
  int line_number = 0;
  for (std::string line; std::getline(in, line);) {
    if (++line_number == 1 && line.rfind("\xEF\xBB\xBF", 0) == 0) line.erase(0, 3);
    const std::string where = path + ": line " + std::to_string(line_number);
    CheckInput(line.rfind("...", 0) != 0, where + ": a document end (...) is not supported");
    const std::size_t first = line.find_first_not_of(" \t\r");
    if (map_seen || first == std::string::npos || line[first] == '#' || line[0] == '%') continue;
    const std::size_t after_marker = line.find_first_not_of(" \t\r", 3);
    if (!marker_seen && line.rfind("---", 0) == 0 &&
        (after_marker == std::string::npos || line[after_marker] == '#')) {
      marker_seen = true;
      continue;
    }
    CheckInput(std::isalnum(static_cast<unsigned char>(line[0])) || line[0] == '_',
               where + ": the file must be a map of keys (key: value) starting at column 1");
    map_seen = true;
  }
}

// Refuses the integer literals OpenCV's FileStorage would misread (see OpenFileStorage):
// every token outside quotes and comments that starts with a digit (after a sign) and has
// no '.' and no exponent must be a decimal int without a leading zero. The message names the
// line and, on a YAML `key: value` line, the key.
void CheckStorageIntegers(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  int line_number = 0;
  for (std::string line; std::getline(in, line);) {
    ++line_number;
    std::string text;
    char quote = 0;
    for (const char c : line) {
      if (quote) {
        if (c == quote) quote = 0;
        continue;
      }
      if (c == '"' || c == '\'') {
        quote = c;
        text += ' ';
      } else if (c == '#') {
        break;
      } else {
        text += std::strchr(",[]{}:<>/=", c) ? ' ' : c;
      }
    }
    const std::size_t key_begin = line.find_first_not_of(" \t");
    const std::size_t colon = line.find(':');
    const std::string key =
        key_begin < colon && colon != std::string::npos &&
                line.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_",
                                       key_begin) == colon
            ? line.substr(key_begin, colon - key_begin)
            : "";
    std::istringstream tokens(text);
    for (std::string token; tokens >> token;) {
      const std::size_t digits = token.find_first_not_of("+-");
      if (digits != 1 && digits != 0) continue;
      if (!std::isdigit(static_cast<unsigned char>(token[digits]))) continue;
      const bool hex = token.compare(digits, 2, "0x") == 0 || token.compare(digits, 2, "0X") == 0;
      if (!hex && token.find_first_of(".eE") != std::string::npos) continue;
      const std::string where =
          path + ": line " + std::to_string(line_number) + (key.empty() ? "" : ": key " + key);
      CheckInput(!hex && (token.size() == digits + 1 || token[digits] != '0'),
                 where + ": '" + token + "' is not a decimal integer");
      ParseInt(token, std::numeric_limits<int>::min(), std::numeric_limits<int>::max(), where);
    }
  }
}

int ReadInt(const cv::FileStorage& fs, const std::string& path, const std::string& key) {
  const cv::FileNode node = fs[key];
  CheckInput(!node.empty(), path + ": missing key " + key);
  CheckInput(node.isInt(), path + ": key " + key + " must be an integer");
  return static_cast<int>(node);
}

}  // namespace

cv::Mat ReadStorageMatrix(const cv::FileStorage& fs, const std::string& path,
                          const std::string& key) {
  const cv::FileNode node = fs[key];
  CheckInput(!node.empty(), path + ": missing key " + key);
  // FileStorage allocates rows x cols before it reads the data, so a header claiming a huge
  // matrix would exhaust the memory: the header must agree with the number of values.
  const std::string not_a_matrix = path + ": key " + key + " is not a matrix";
  CheckInput(node.isMap(), not_a_matrix);
  const cv::FileNode rows = node["rows"], cols = node["cols"], data = node["data"];
  CheckInput(rows.isInt() && cols.isInt() && data.isSeq() && static_cast<int>(rows) > 0 &&
                 static_cast<int>(cols) > 0 &&
                 static_cast<long long>(static_cast<int>(rows)) * static_cast<int>(cols) ==
                     static_cast<long long>(data.size()),
             not_a_matrix + " (rows x cols must be the number of values in data)");
  cv::Mat m;
  try {
    node >> m;
  } catch (const cv::Exception&) {
    throw InputError(not_a_matrix);
  }
  CheckInput(!m.empty() && m.channels() == 1, not_a_matrix);
  m.convertTo(m, CV_64F);
  for (int i = 0; i < static_cast<int>(m.total()); ++i) {
    CheckInput(std::isfinite(m.at<double>(i)), path + ": key " + key + " has a non-finite value");
  }
  return m;
}

cv::FileStorage OpenFileStorage(const std::string& path, const std::string& kind) {
  // Checked first: OpenCV would log its own line about a missing file, and block on a FIFO.
  CheckRegularFile(path, kind + " file");
  CheckYamlLayout(path);
  CheckStorageIntegers(path);
  cv::FileStorage fs;
  try {
    fs.open(path, cv::FileStorage::READ);
  } catch (const cv::Exception& e) {
    // OpenCV's parse errors carry "FILE(LINE): problem" in e.func (and the parser's
    // function name in e.err).
    throw InputError(path + ": not a readable OpenCV YAML/XML " + kind + " file" +
                     (e.code == cv::Error::StsParseError ? " (" + e.func + ")" : ""));
  } catch (const std::exception&) {
    // The parser lets std::length_error out on some malformed keys (an empty one).
    throw InputError(path + ": not a readable OpenCV YAML/XML " + kind + " file");
  }
  CheckInput(fs.isOpened(), path + ": cannot open " + kind + " file");
  return fs;
}

StereoRig ReadStereoRig(const std::string& path) {
  const cv::FileStorage fs = OpenFileStorage(path, "calibration");
  StereoRig rig;
  rig.image_size.width = ReadInt(fs, path, "image_width");
  rig.image_size.height = ReadInt(fs, path, "image_height");
  rig.K1 = cv::Matx33d(ReadMatrix(fs, path, "K1", 3, 3));
  rig.D1 = cv::Vec<double, 5>(ReadMatrix(fs, path, "D1", 1, 5));
  rig.K2 = cv::Matx33d(ReadMatrix(fs, path, "K2", 3, 3));
  rig.D2 = cv::Vec<double, 5>(ReadMatrix(fs, path, "D2", 1, 5));
  rig.R = cv::Matx33d(ReadMatrix(fs, path, "R", 3, 3));
  rig.T_mm = cv::Vec3d(ReadMatrix(fs, path, "T", 3, 1));
  try {
    rig.Check();
  } catch (const InputError& e) {
    throw InputError(path + ": " + e.what());
  }
  return rig;
}

void WriteStereoRig(const StereoRig& rig, const std::string& path) {
  cv::FileStorage fs;
  try {
    fs.open(path, cv::FileStorage::WRITE);
  } catch (const cv::Exception&) {
    throw InputError(path + ": cannot write calibration file");
  }
  CheckInput(fs.isOpened(), path + ": cannot write calibration file");
  fs << "image_width" << rig.image_size.width;
  fs << "image_height" << rig.image_size.height;
  fs << "K1" << cv::Mat(rig.K1) << "D1" << cv::Mat(rig.D1).t();
  fs << "K2" << cv::Mat(rig.K2) << "D2" << cv::Mat(rig.D2).t();
  fs << "R" << cv::Mat(rig.R) << "T" << cv::Mat(rig.T_mm);
}

void CheckImageSize(const StereoRig& rig, cv::Size image_size, const std::string& what) {
  CheckInput(image_size == rig.image_size,
             what + ": image is " + std::to_string(image_size.width) + "x" +
                 std::to_string(image_size.height) + " but the calibration is for " +
                 std::to_string(rig.image_size.width) + "x" +
                 std::to_string(rig.image_size.height));
}

}  // namespace drogue
