#include "dr_strategy/core/yaml_util.hpp"
#include "dr_strategy/core/yaml_checks.hpp"
#include "dr_strategy/core/yaml_path.hpp"

#include <cmath>

#include <sstream>

namespace drs::core {

namespace {
std::string valueText(const YAML::Node& n) {
  if (!n.IsDefined() || n.IsNull()) return "null";
  YAML::Emitter e;
  e << YAML::Flow << n;
  std::string s = e.c_str();
  if (s.size() > 60) s = s.substr(0, 57) + "...";
  return "'" + s + "'";
}

template <typename T>
const char* typeName();
template <> const char* typeName<int>() { return "an integer"; }
template <> const char* typeName<double>() { return "a number"; }
template <> const char* typeName<bool>() { return "true or false"; }
template <> const char* typeName<std::string>() { return "a string"; }

template <typename T>
T scalarAs(const YamlField& f) {
  const YAML::Node& n = f.node();
  if (!n.IsScalar()) f.fail(std::string("expected ") + typeName<T>());
  try {
    return n.as<T>();
  } catch (const YAML::Exception&) {
    f.fail(std::string("expected ") + typeName<T>());
  }
}

template <typename T>
std::vector<T> vectorAs(const YamlField& f) {
  if (!f.isSequence()) f.fail(std::string("expected a list of ") + typeName<T>() + "s");
  std::vector<T> out;
  out.reserve(f.size());
  for (size_t i = 0; i < f.size(); ++i) out.push_back(scalarAs<T>(f[i]));
  return out;
}
}  // namespace

YamlField YamlField::loadFile(const std::string& path) {
  try {
    return YamlField(YAML::LoadFile(path), path, "");
  } catch (const YAML::BadFile&) {
    throw ConfigError(path, "cannot open file");
  } catch (const YAML::ParserException& e) {
    throw ConfigError(path, std::string("not valid YAML: ") + e.what());
  }
}

YamlField YamlField::parse(const std::string& text, const std::string& name) {
  try {
    return YamlField(YAML::Load(text), name, "");
  } catch (const YAML::ParserException& e) {
    throw ConfigError(name, std::string("not valid YAML: ") + e.what());
  }
}

YamlField::YamlField(YAML::Node node, std::string file, std::string path)
    : node_(std::move(node)), file_(std::move(file)), path_(std::move(path)) {}

bool YamlField::has(const std::string& key) const {
  return node_.IsMap() && node_[key].IsDefined();
}

YamlField YamlField::operator[](const std::string& key) const {
  std::string p = path_.empty() ? key : path_ + "." + key;
  if (!node_.IsMap()) fail("expected a map with field '" + key + "'");
  YAML::Node child = node_[key];
  if (!child.IsDefined()) throw ConfigError(file_ + ": " + p, "missing field");
  return YamlField(child, file_, p);
}

YamlField YamlField::operator[](size_t i) const {
  if (!node_.IsSequence()) fail("expected a list");
  if (i >= node_.size())
    fail("index " + std::to_string(i) + " out of range (size " + std::to_string(node_.size()) + ")");
  return YamlField(node_[i], file_, path_ + "[" + std::to_string(i) + "]");
}

size_t YamlField::size() const {
  if (!node_.IsSequence()) fail("expected a list");
  return node_.size();
}

std::vector<std::string> YamlField::keys() const {
  if (!node_.IsMap()) fail("expected a map");
  std::vector<std::string> out;
  for (const auto& kv : node_) out.push_back(kv.first.as<std::string>());
  return out;
}

void YamlField::onlyKeys(const std::set<std::string>& allowed) const {
  for (const auto& k : keys())
    if (!allowed.count(k)) {
      std::string list;
      for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
      (*this)[k].fail("unknown field '" + k + "' (known: " + list + ")");
    }
}

void YamlField::fail(const std::string& msg) const {
  throw ConfigError(where(), msg + ", got " + valueText(node_));
}

std::string YamlField::where() const { return path_.empty() ? file_ : file_ + ": " + path_; }

template <> int YamlField::as<int>() const { return scalarAs<int>(*this); }
template <> double YamlField::as<double>() const { return scalarAs<double>(*this); }
template <> bool YamlField::as<bool>() const { return scalarAs<bool>(*this); }
template <> std::string YamlField::as<std::string>() const { return scalarAs<std::string>(*this); }
template <> std::vector<int> YamlField::as<std::vector<int>>() const { return vectorAs<int>(*this); }
template <> std::vector<double> YamlField::as<std::vector<double>>() const {
  return vectorAs<double>(*this);
}
template <> std::vector<std::string> YamlField::as<std::vector<std::string>>() const {
  return vectorAs<std::string>(*this);
}

int positiveInt(const YamlField& f) {
  const int v = f.as<int>();
  if (v <= 0) f.fail("expected a positive integer");
  return v;
}

double positiveNumber(const YamlField& f) {
  const double v = f.as<double>();
  if (!(v > 0) || !std::isfinite(v)) f.fail("expected a positive number");
  return v;
}

std::vector<std::string> splitDotted(const std::string& dotted) {
  std::vector<std::string> keys;
  std::stringstream ss(dotted);
  for (std::string k; std::getline(ss, k, '.');) keys.push_back(k);
  return keys;
}

std::string joinDotted(const std::vector<std::string>& keys) {
  std::string s;
  for (const auto& k : keys) s += (s.empty() ? "" : ".") + k;
  return s;
}

YAML::Node findPath(const YAML::Node& node, const std::vector<std::string>& keys) {
  YAML::Node n = node;
  for (const auto& k : keys) {
    const YAML::Node& at = n;  // const: looking does not insert
    if (!at.IsMap() || !at[k].IsDefined()) return YAML::Node(YAML::NodeType::Undefined);
    n.reset(at[k]);
  }
  return n;
}

}  // namespace drs::core
