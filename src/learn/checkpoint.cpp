#include "dr_strategy/learn/checkpoint.hpp"

#include <ATen/CPUGeneratorImpl.h>

#include <filesystem>
#include <sstream>

#include "dr_strategy/core/atomic_file.hpp"
#include "dr_strategy/core/error.hpp"

namespace drs::learn {

namespace {
torch::Tensor stringTensor(const std::string& s) {
  auto t = torch::empty({static_cast<int64_t>(s.size())}, torch::kUInt8);
  std::memcpy(t.data_ptr(), s.data(), s.size());
  return t;
}
std::string tensorString(const torch::Tensor& t) {
  auto c = t.contiguous();
  return std::string(static_cast<const char*>(c.data_ptr()), static_cast<std::size_t>(c.numel()));
}
}  // namespace

void CheckpointWriter::module(const std::string& name, const torch::nn::Module& m) {
  torch::serialize::OutputArchive sub;
  m.save(sub);
  ar_.write("module." + name, sub);
}

void CheckpointWriter::optimizer(const std::string& name, const ModelOptimizer& o) {
  torch::serialize::OutputArchive sub;
  o.save(sub);
  ar_.write("optim." + name, sub);
}

void CheckpointWriter::integer(const std::string& name, std::int64_t v) {
  ar_.write("int." + name, torch::tensor(v));
}

void CheckpointWriter::text(const std::string& name, const std::string& v) {
  ar_.write("text." + name, stringTensor(v));
}

void CheckpointWriter::tensor(const std::string& name, const torch::Tensor& v) {
  ar_.write("tensor." + name, v.detach().cpu());
}

void CheckpointWriter::rng(const std::string& name, const std::mt19937_64& r) {
  std::ostringstream ss;
  ss << r;
  text(name + ".mt19937_64", ss.str());
  auto gen = at::detail::getDefaultCPUGenerator();
  std::lock_guard<std::mutex> lock(gen.mutex());
  tensor(name + ".torch_cpu", gen.get_state());
}

void CheckpointWriter::write(const std::string& path) {
  std::ostringstream out;
  ar_.save_to(out);
  const std::string bytes = out.str();
  auto dir = std::filesystem::path(path).parent_path();
  if (!dir.empty()) std::filesystem::create_directories(dir);
  core::atomicWriteFile(path, bytes.data(), bytes.size());
}

CheckpointReader::CheckpointReader(const std::string& path) : path_(path) {
  if (!std::filesystem::is_regular_file(path)) throw core::DataError(path + ": no such checkpoint file");
  try {
    ar_.load_from(path);
  } catch (const c10::Error& e) {
    throw core::DataError(path + ": not a readable checkpoint (" + std::string(e.what_without_backtrace()) + ")");
  }
}

void CheckpointReader::module(const std::string& name, torch::nn::Module& m) {
  torch::serialize::InputArchive sub;
  try {
    ar_.read("module." + name, sub);
    m.load(sub);
  } catch (const c10::Error& e) {
    throw core::DataError(path_ + ": module '" + name + "' cannot be loaded: " + e.what_without_backtrace());
  }
}

void CheckpointReader::optimizer(const std::string& name, ModelOptimizer& o) {
  torch::serialize::InputArchive sub;
  try {
    ar_.read("optim." + name, sub);
    o.load(sub);
  } catch (const c10::Error& e) {
    throw core::DataError(path_ + ": optimizer '" + name + "' cannot be loaded: " + e.what_without_backtrace());
  }
}

torch::Tensor CheckpointReader::tensor(const std::string& name) {
  torch::Tensor t;
  if (!ar_.try_read("tensor." + name, t)) throw core::DataError(path_ + ": has no tensor '" + name + "'");
  return t;
}

std::int64_t CheckpointReader::integer(const std::string& name) {
  torch::Tensor t;
  if (!ar_.try_read("int." + name, t)) throw core::DataError(path_ + ": has no counter '" + name + "'");
  return t.item<std::int64_t>();
}

std::string CheckpointReader::text(const std::string& name) {
  torch::Tensor t;
  if (!ar_.try_read("text." + name, t)) throw core::DataError(path_ + ": has no text '" + name + "'");
  return tensorString(t);
}

void CheckpointReader::rng(const std::string& name, std::mt19937_64& r) {
  std::istringstream ss(text(name + ".mt19937_64"));
  ss >> r;
  if (!ss) throw core::DataError(path_ + ": bad random state '" + name + "'");
  auto state = tensor(name + ".torch_cpu");
  auto gen = at::detail::getDefaultCPUGenerator();
  std::lock_guard<std::mutex> lock(gen.mutex());
  gen.set_state(state);
}

}  // namespace drs::learn
