#include "drogue/camera/plain_yaml.h"

#include <fstream>

#include "drogue/util/error.h"
#include "drogue/util/file.h"
#include "drogue/util/parse_number.h"

namespace drogue {
namespace {

struct Line {
  int number = 0;  // 1-based, of the line the text starts on
  int indent = 0;
  std::string text;  // without indentation, comment and trailing blanks
};

std::string Trim(const std::string& s) {
  const auto begin = s.find_first_not_of(' ');
  if (begin == std::string::npos) return "";
  return s.substr(begin, s.find_last_not_of(' ') - begin + 1);
}

bool IsItem(const Line& line) { return line.text == "-" || line.text.rfind("- ", 0) == 0; }

// Splits a file into lines of content; a flow sequence left open continues on the next lines.
class Parser {
 public:
  explicit Parser(const std::string& path) : path_(path) {
    CheckRegularFile(path, "calibration file");
    std::ifstream in(path, std::ios::binary);
    CheckInput(in.good(), path + ": cannot open calibration file");
    int number = 0;
    int open_brackets = 0;
    for (std::string raw; std::getline(in, raw);) {
      ++number;
      if (!raw.empty() && raw.back() == '\r') raw.pop_back();
      const std::string text = Uncommented(raw, number);
      const std::size_t indent = text.find_first_not_of(' ');
      if (indent == std::string::npos) continue;
      if (open_brackets > 0) {
        lines_.back().text += " " + Trim(text);
      } else {
        Check(text[indent] != '\t', number, "a tab in the indentation");
        if (text[indent] == '%' || (indent == 0 && text.rfind("---", 0) == 0)) continue;
        lines_.push_back({number, static_cast<int>(indent), Trim(text)});
      }
      char quote = 0;
      for (const char c : text) {
        if (quote) {
          if (c == quote) quote = 0;
        } else if (c == '"' || c == '\'') {
          quote = c;
        } else {
          open_brackets += c == '[' ? 1 : c == ']' ? -1 : 0;
        }
      }
    }
    CheckInput(!in.bad(), path + ": read error");
    if (open_brackets > 0) Fail(lines_.back().number, "a '[' is never closed");
  }

  YamlNode Parse() {
    if (lines_.empty()) return {};
    YamlNode root = ParseMapping(lines_.front().indent, "");
    if (pos_ < lines_.size()) Fail(lines_[pos_].number, "unexpected indentation");
    return root;
  }

 private:
  [[noreturn]] void Fail(int line, const std::string& problem) const {
    throw InputError(path_ + ": line " + std::to_string(line) + ": " + problem);
  }
  void Check(bool condition, int line, const std::string& problem) const {
    if (!condition) Fail(line, problem);
  }

  // The line without its comment (a '#' at the start or after a blank, outside quotes) and
  // trailing blanks.
  std::string Uncommented(const std::string& raw, int number) const {
    char quote = 0;
    std::size_t end = raw.size();
    for (std::size_t i = 0; i < raw.size(); ++i) {
      const char c = raw[i];
      if (quote) {
        if (c == quote) quote = 0;
      } else if (c == '"' || c == '\'') {
        quote = c;
      } else if (c == '#' && (i == 0 || raw[i - 1] == ' ' || raw[i - 1] == '\t')) {
        end = i;
        break;
      }
    }
    Check(quote == 0, number, "a quote is never closed");
    const std::string text = raw.substr(0, end);
    return text.substr(0, text.find_last_not_of(" \t") + 1);
  }

  YamlNode ParseMapping(int indent, const std::string& name) {
    YamlNode mapping;
    mapping.name = name;
    while (pos_ < lines_.size() && lines_[pos_].indent >= indent) {
      const Line& line = lines_[pos_];
      Check(line.indent == indent, line.number, "unexpected indentation");
      Check(!IsItem(line), line.number, "a sequence item where a key was expected");
      std::size_t colon = line.text.find(':');
      while (colon != std::string::npos && colon + 1 < line.text.size() &&
             line.text[colon + 1] != ' ') {
        colon = line.text.find(':', colon + 1);
      }
      const std::string key = Trim(line.text.substr(0, colon));
      Check(colon != std::string::npos && !key.empty() &&
                key.find_first_of("[]{}\"'&*!|>") == std::string::npos,
            line.number, "expected 'key: value'");
      const std::string field_name = name.empty() ? key : name + "." + key;
      Check(mapping.Find(key) == nullptr, line.number, "key " + field_name + " given twice");
      const std::string rest = Trim(line.text.substr(colon + 1));
      ++pos_;
      YamlNode value;
      if (!rest.empty()) {
        value = ParseFlow(rest, field_name, line.number);
      } else if (pos_ < lines_.size() && IsItem(lines_[pos_]) && lines_[pos_].indent >= indent) {
        value = ParseSequence(lines_[pos_].indent, field_name);
      } else if (pos_ < lines_.size() && lines_[pos_].indent > indent) {
        value = ParseMapping(lines_[pos_].indent, field_name);
      } else {
        Fail(line.number, "key " + field_name + " has no value");
      }
      mapping.fields.emplace_back(key, std::move(value));
    }
    return mapping;
  }

  YamlNode ParseSequence(int indent, const std::string& name) {
    YamlNode sequence;
    sequence.kind = YamlNode::Kind::kSequence;
    sequence.name = name;
    while (pos_ < lines_.size() && lines_[pos_].indent == indent && IsItem(lines_[pos_])) {
      const Line& line = lines_[pos_++];
      const std::string item = Trim(line.text.substr(1));
      const std::string item_name = name + "[" + std::to_string(sequence.items.size()) + "]";
      Check(!item.empty(), line.number, item_name + ": an empty or nested sequence item");
      sequence.items.push_back(ParseFlow(item, item_name, line.number));
      Check(sequence.items.back().kind != YamlNode::Kind::kScalar ||
                item.find(": ") == std::string::npos,
            line.number, item_name + ": a mapping inside a sequence is not supported");
    }
    return sequence;
  }

  // A scalar or a flow sequence filling all of `text`.
  YamlNode ParseFlow(const std::string& text, const std::string& name, int line) {
    std::size_t i = 0;
    YamlNode node = ParseFlowValue(text, i, name, line, "");
    Check(Trim(text.substr(i)).empty(), line, "key " + name + ": unexpected text after the value");
    return node;
  }

  // The value starting at text[i] and ending before one of `ends` (or the end); i moves past.
  YamlNode ParseFlowValue(const std::string& text, std::size_t& i, const std::string& name,
                          int line, const char* ends) {
    while (i < text.size() && text[i] == ' ') ++i;
    YamlNode node;
    node.name = name;
    Check(i < text.size() && std::string("{&*!|>").find(text[i]) == std::string::npos, line,
          "key " + name + ": an empty value or an unsupported YAML construct");
    if (text[i] == '[') {
      node.kind = YamlNode::Kind::kSequence;
      ++i;
      for (;;) {
        while (i < text.size() && text[i] == ' ') ++i;
        if (i < text.size() && text[i] == ']') break;
        node.items.push_back(ParseFlowValue(
            text, i, name + "[" + std::to_string(node.items.size()) + "]", line, ",]"));
        while (i < text.size() && text[i] == ' ') ++i;
        Check(i < text.size(), line, "key " + name + ": a '[' is never closed");
        if (text[i] == ']') break;
        ++i;  // ','
      }
      ++i;
      return node;
    }
    node.kind = YamlNode::Kind::kScalar;
    if (text[i] == '"' || text[i] == '\'') {
      const std::size_t close = text.find(text[i], i + 1);
      node.scalar = text.substr(i + 1, close - i - 1);
      i = close + 1;
      return node;
    }
    const std::size_t end = text.find_first_of(ends, i);
    node.scalar = Trim(text.substr(i, end == std::string::npos ? std::string::npos : end - i));
    Check(!node.scalar.empty(), line, "key " + name + ": an empty value");
    Check(node.scalar.find_first_of("[]\"'") == std::string::npos, line,
          "key " + name + ": ill-formed value '" + node.scalar + "'");
    i = end == std::string::npos ? text.size() : end;
    return node;
  }

  std::string path_;
  std::vector<Line> lines_;
  std::size_t pos_ = 0;
};

std::string Where(const YamlNode& node, const std::string& path) {
  return path + ": key " + node.name;
}

}  // namespace

const YamlNode* YamlNode::Find(const std::string& key) const {
  for (const auto& [field_key, value] : fields) {
    if (field_key == key) return &value;
  }
  return nullptr;
}

YamlNode ReadPlainYaml(const std::string& path) { return Parser(path).Parse(); }

const YamlNode& YamlField(const YamlNode& mapping, const std::string& key,
                          const std::string& path) {
  CheckInput(mapping.kind == YamlNode::Kind::kMapping, Where(mapping, path) + " must be a mapping");
  const YamlNode* field = mapping.Find(key);
  CheckInput(field != nullptr,
             path + ": missing key " + (mapping.name.empty() ? key : mapping.name + "." + key));
  return *field;
}

std::string YamlString(const YamlNode& node, const std::string& path) {
  CheckInput(node.kind == YamlNode::Kind::kScalar, Where(node, path) + " must be a text");
  return node.scalar;
}

double YamlNumber(const YamlNode& node, const std::string& path) {
  CheckInput(node.kind == YamlNode::Kind::kScalar, Where(node, path) + " must be a number");
  return ParseDouble(node.scalar, Where(node, path));
}

long long YamlInt(const YamlNode& node, const std::string& path, long long min, long long max) {
  CheckInput(node.kind == YamlNode::Kind::kScalar, Where(node, path) + " must be an integer");
  return ParseInt(node.scalar, min, max, Where(node, path));
}

std::vector<double> YamlNumbers(const YamlNode& node, const std::string& path,
                                std::size_t count) {
  CheckInput(node.kind == YamlNode::Kind::kSequence && node.items.size() == count,
             Where(node, path) + " must be a sequence of " + std::to_string(count) +
                 " numbers" +
                 (node.kind == YamlNode::Kind::kSequence
                      ? ", found " + std::to_string(node.items.size())
                      : ""));
  std::vector<double> numbers;
  for (const YamlNode& item : node.items) numbers.push_back(YamlNumber(item, path));
  return numbers;
}

}  // namespace drogue
