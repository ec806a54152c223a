// A strict reader for the subset of plain YAML that calibration tools write (ROS
// camera_calibration's camera_info files, Kalibr's camchain.yaml, EuRoC's sensor.yaml).
// OpenCV's FileStorage cannot read them: it needs a %YAML:1.0 header and refuses a block
// sequence indented like its key (Kalibr's T_cn_cnm1).
//
// The subset: block mappings `key: value` nested by indentation (spaces only); values that
// are a plain or quoted scalar (no escapes), a flow sequence `[a, b, [c, d]]` (which may span
// lines) or, under `key:`, a block sequence of such values (`- [a, b]`); `#` comments;
// `%` directive and `---` lines are skipped. Anything else (anchors, multi-line scalars,
// mappings inside sequences, a key given twice, a tab in the indentation) is refused.
#pragma once

#include <string>
#include <utility>
#include <vector>

namespace drogue {

struct YamlNode {
  enum class Kind { kScalar, kSequence, kMapping };
  Kind kind = Kind::kMapping;
  std::string name;    // dotted key path from the root for messages, e.g. "cam1.T_cn_cnm1[2]"
  std::string scalar;  // kScalar: the text, quotes removed
  std::vector<YamlNode> items;                           // kSequence
  std::vector<std::pair<std::string, YamlNode>> fields;  // kMapping, in file order

  // The field `key` of a mapping, or null.
  const YamlNode* Find(const std::string& key) const;
};

// Parses the file into its root mapping. Throws InputError naming the file and line.
YamlNode ReadPlainYaml(const std::string& path);

// Accessors that throw InputError "PATH: key NAME ..." naming the file and the key.
const YamlNode& YamlField(const YamlNode& mapping, const std::string& key,
                          const std::string& path);
std::string YamlString(const YamlNode& node, const std::string& path);
// A strictly decimal number (util/parse_number.h).
double YamlNumber(const YamlNode& node, const std::string& path);
// A decimal integer in [min, max].
long long YamlInt(const YamlNode& node, const std::string& path, long long min, long long max);
// A flow or block sequence of exactly `count` numbers.
std::vector<double> YamlNumbers(const YamlNode& node, const std::string& path,
                                std::size_t count);

}  // namespace drogue
