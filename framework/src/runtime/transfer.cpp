#include "ho2/runtime/transfer.hpp"

#include <algorithm>
#include <sstream>

#include "ho2/ad/parameter_set.hpp"
#include "ho2/runtime/checkpoint.hpp"

namespace ho2 {
namespace {

bool starts_with(std::string_view s, std::string_view prefix) { return s.substr(0, prefix.size()) == prefix; }

std::string shape(Eigen::Index rows, Eigen::Index cols) { return std::to_string(rows) + "x" + std::to_string(cols); }

}  // namespace

bool parameter_in_part(std::string_view name, std::string_view part) {
  if (part == "options") return starts_with(name, "options.") || starts_with(name, "torso.");
  if (part == "controller") return starts_with(name, "controller.");
  if (part == "terminations") return starts_with(name, "termination.");
  return false;
}

TransferResult transfer_parameters(ParameterSet& target, const std::vector<NamedTensor<float>>& source,
                                   const std::vector<std::string>& reuse, bool fine_tune, const std::string& from) {
  TransferResult result;
  result.frozen = !fine_tune;
  for (const std::string& part : reuse) {
    if (part != "options" && part != "controller" && part != "terminations")
      throw TransferError("transfer: unknown part '" + part + "' (parts: options, controller, terminations)");
    const bool any = std::any_of(target.begin(), target.end(),
                                 [&](const Parameter& p) { return parameter_in_part(p.name, part); });
    if (!any) throw TransferError("transfer: this experiment's policy has no " + part + " to take from " + from);
  }
  auto reused = [&](const std::string& name) {
    return std::any_of(reuse.begin(), reuse.end(), [&](const std::string& part) { return parameter_in_part(name, part); });
  };
  // Check everything before changing anything: a failed transfer leaves the policy as it was.
  std::vector<std::pair<Parameter*, const Matrix*>> copies;
  for (Parameter& p : target) {
    if (!reused(p.name)) continue;
    const auto it = std::find_if(source.begin(), source.end(), [&](const NamedTensor<float>& t) { return t.name == p.name; });
    if (it == source.end())
      throw TransferError("transfer: parameter '" + p.name + "' (" + shape(p.value.rows(), p.value.cols()) +
                          ") is not in " + from + " (the two policies are built differently)");
    if (it->value.rows() != p.value.rows() || it->value.cols() != p.value.cols())
      throw TransferError("transfer: parameter '" + p.name + "' is " + shape(p.value.rows(), p.value.cols()) +
                          " in this experiment but " + shape(it->value.rows(), it->value.cols()) + " in " + from);
    copies.emplace_back(&p, &it->value);
  }
  for (auto& [p, value] : copies) {
    p->value = *value;
    p->trainable = fine_tune;
    result.taken.push_back(p->name);
  }
  return result;
}

TransferResult apply_transfer(const Settings& transfer, ParameterSet& policy, bool resuming) {
  const std::string from = transfer.get_string("from");
  if (from.empty()) return {};
  const std::vector<std::string>& reuse = transfer.get_string_list("reuse");
  const bool fine_tune = transfer.get_bool("fine_tune");
  if (resuming) {
    TransferResult result;
    result.frozen = !fine_tune;
    for (Parameter& p : policy)
      if (std::any_of(reuse.begin(), reuse.end(), [&](const std::string& part) { return parameter_in_part(p.name, part); })) {
        p.trainable = fine_tune;
        result.taken.push_back(p.name);
      }
    return result;
  }
  const auto file = latest_checkpoint(from);
  if (!file) throw TransferError("transfer.from: '" + from + "' is neither a checkpoint nor a run folder with one");
  CheckpointState source;
  try {
    source = read_checkpoint(*file);
  } catch (const std::exception& e) {
    throw TransferError("transfer.from: " + file->string() + ": " + e.what());
  }
  std::istringstream in(source.policy);
  std::vector<NamedTensor<float>> tensors;
  try {
    tensors = read_tensor_archive<float>(in, "parameters").tensors;
  } catch (const SerializationError& e) {
    throw TransferError("transfer.from: the policy in " + file->string() + " is unreadable: " + e.what());
  }
  TransferResult result = transfer_parameters(policy, tensors, reuse, fine_tune, file->string());
  result.checkpoint = *file;
  result.policy_observation_moments = source.policy_observation_moments;
  return result;
}

}  // namespace ho2
