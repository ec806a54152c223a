#include "drogue/camera/plain_yaml.h"

#include <unistd.h>

#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "drogue/util/error.h"

namespace drogue {
namespace {

std::string WriteTemp(const std::string& text) {
  const std::string path = (std::filesystem::temp_directory_path() /
                            ("drogue_plain_yaml_test_" + std::to_string(getpid()) + ".yaml"))
                               .string();
  std::ofstream(path) << text;
  return path;
}

std::string ErrorOf(const std::string& text) {
  const std::string path = WriteTemp(text);
  try {
    ReadPlainYaml(path);
  } catch (const InputError& e) {
    std::filesystem::remove(path);
    return e.what();
  }
  std::filesystem::remove(path);
  return "";
}

TEST(PlainYaml, ReadsNestedMappingsFlowAndBlockSequencesCommentsAndQuotes) {
  const std::string path = WriteTemp(
      "%YAML 1.1\n---\n"
      "# a comment\n"
      "name: narrow_stereo/left  # trailing comment\n"
      "quoted: 'a # b: c'\n"
      "matrix:\n"
      "  rows: 2\n"
      "  data: [ 1.,  -2.5e-3 ,\n"
      "          +3, 0. ]\n"
      "cam1:\n"
      "  T:\n"
      "  - [1, 2]\n"
      "  - [3, [4, 5]]\n"
      "  topic: /cam1/image_raw\n");
  const YamlNode root = ReadPlainYaml(path);
  std::filesystem::remove(path);
  EXPECT_EQ(YamlString(YamlField(root, "name", path), path), "narrow_stereo/left");
  EXPECT_EQ(YamlString(YamlField(root, "quoted", path), path), "a # b: c");
  const YamlNode& matrix = YamlField(root, "matrix", path);
  EXPECT_EQ(YamlInt(YamlField(matrix, "rows", path), path, 0, 10), 2);
  EXPECT_EQ(YamlNumbers(YamlField(matrix, "data", path), path, 4),
            (std::vector<double>{1, -2.5e-3, 3, 0}));
  const YamlNode& cam1 = YamlField(root, "cam1", path);
  const YamlNode& T = YamlField(cam1, "T", path);
  ASSERT_EQ(T.items.size(), 2u);
  EXPECT_EQ(YamlNumbers(T.items[0], path, 2), (std::vector<double>{1, 2}));
  EXPECT_EQ(YamlNumbers(T.items[1].items[1], path, 2), (std::vector<double>{4, 5}));
  EXPECT_EQ(T.items[1].items[1].name, "cam1.T[1][1]");
  EXPECT_EQ(YamlString(YamlField(cam1, "topic", path), path), "/cam1/image_raw");
}

TEST(PlainYaml, AccessorsNameTheFileAndTheKeyPath) {
  const std::string path = WriteTemp("cam0:\n  intrinsics: [1, 2x, 3]\n  model: pinhole\n");
  const YamlNode root = ReadPlainYaml(path);
  std::filesystem::remove(path);
  const YamlNode& cam0 = YamlField(root, "cam0", path);
  try {
    YamlNumbers(YamlField(cam0, "intrinsics", path), path, 3);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(path + ": key cam0.intrinsics[1]"), std::string::npos)
        << e.what();
  }
  try {
    YamlNumbers(YamlField(cam0, "intrinsics", path), path, 4);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("cam0.intrinsics must be a sequence of 4 numbers, found 3"),
              std::string::npos)
        << e.what();
  }
  try {
    YamlField(cam0, "resolution", path);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), path + ": missing key cam0.resolution");
  }
  EXPECT_THROW(YamlNumber(YamlField(cam0, "model", path), path), InputError);
}

TEST(PlainYaml, RefusesWhatIsOutsideTheSubsetNamingTheLine) {
  EXPECT_NE(ErrorOf("a: 1\na: 2\n").find("line 2: key a given twice"), std::string::npos);
  EXPECT_NE(ErrorOf("a:\n\tb: 1\n").find("line 2: a tab"), std::string::npos);
  EXPECT_NE(ErrorOf("a: [1, 2\nb: 3\n").find("never closed"), std::string::npos);
  EXPECT_NE(ErrorOf("a: 'open\n").find("line 1: a quote is never closed"), std::string::npos);
  EXPECT_NE(ErrorOf("a:\n").find("line 1: key a has no value"), std::string::npos);
  EXPECT_NE(ErrorOf("a: 1\n   b: 2\n").find("line 2: unexpected indentation"), std::string::npos);
  EXPECT_NE(ErrorOf("a: &x 1\n").find("unsupported"), std::string::npos);
  EXPECT_NE(ErrorOf("a: {b: 1}\n").find("unsupported"), std::string::npos);
  EXPECT_NE(ErrorOf("a:\n- b: 1\n").find("a mapping inside a sequence"), std::string::npos);
  EXPECT_NE(ErrorOf("just text\n").find("line 1: expected 'key: value'"), std::string::npos);
  EXPECT_NE(ErrorOf("a: [1,, 2]\n").find("key a[1]: an empty value"), std::string::npos);
  EXPECT_NE(ErrorOf("a: [1] 2\n").find("unexpected text after the value"), std::string::npos);
}

}  // namespace
}  // namespace drogue
