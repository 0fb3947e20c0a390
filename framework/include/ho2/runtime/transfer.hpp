#pragma once
// Sequential transfer (HO2 paper, appendix B.3): a new run starts from parameters of an earlier
// run, e.g. options pre-trained on other tasks under a fresh high-level controller.
//
// [transfer] from = RUN_OR_CHECKPOINT names the source (a run folder: its newest
// checkpoint); `reuse` names the policy parts whose parameters are taken and
// `fine_tune = false` freezes them (Parameter::trainable = false: the framework's
// Adam and gradient clipping leave them alone, so any optimizer built on them never
// changes them). Parameters are matched by name and shape; a parameter of a reused
// part that the source lacks, or has with another shape, is a TransferError naming
// it. Options are shared across tasks, so they transfer whatever the two runs' task
// sets; per-task controller and termination heads transfer only between equal task
// counts.
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "ho2/ad/serialization.hpp"
#include "ho2/errors.hpp"
#include "ho2/settings.hpp"

namespace ho2 {

class ParameterSet;

// A transfer that cannot be made: no checkpoint at `from`, an unreadable one, or a
// parameter that is missing or shaped differently (the message names it).
class TransferError : public Error {
 public:
  using Error::Error;
};

// Whether the policy parameter `name` belongs to `part`:
//   options       "options.*" and the options' torso "torso.*" (the first torso the
//                 network builds; without information asymmetry the controller and
//                 the terminations read it too)
//   controller    "controller.*"
//   terminations  "termination.*"
// The controller's and terminations' own torsos under information asymmetry
// ("torso1", "torso2") belong to no part: they always start fresh.
bool parameter_in_part(std::string_view name, std::string_view part);

struct TransferResult {
  std::filesystem::path checkpoint;  // the source file
  std::vector<std::string> taken;    // parameter names copied, in the target's order
  bool frozen = false;
  // The source policy's observation statistics (CheckpointState::policy_observation_moments):
  // empty when it was trained without runner.normalize_observations.
  std::string policy_observation_moments;
};

// Copies every parameter of `target` that belongs to one of `reuse` from `source`
// (name and shape must match: TransferError otherwise) and, unless `fine_tune`,
// marks them not trainable. `from` names the source in messages.
TransferResult transfer_parameters(ParameterSet& target, const std::vector<NamedTensor<float>>& source,
                                   const std::vector<std::string>& reuse, bool fine_tune, const std::string& from);

// Applies a [transfer] section to a fresh policy: reads the online policy of the
// newest checkpoint at `from` and transfers it. Empty `from`: nothing (result has no
// checkpoint). With `resuming`, values come from the run's own checkpoint, so only
// the trainable flags are set (a frozen run stays frozen across resumes).
TransferResult apply_transfer(const Settings& transfer, ParameterSet& policy, bool resuming = false);

}  // namespace ho2
