#pragma once
// Typed errors of the framework. Everything a user can get wrong (a file, a plugin,
// a config) ends in one of these, with a message that names the culprit; the `ho2`
// program maps them to exit codes (2 for usage and config errors, 1 otherwise).
#include <stdexcept>
#include <string>
#include <vector>

namespace ho2 {

class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// ---- plugins ----
class PluginError : public Error {
 public:
  PluginError(const std::string& file, const std::string& message) : Error(message), file_(file) {}
  const std::string& file() const { return file_; }

 private:
  std::string file_;
};
// The path does not exist.
class PluginFileMissing : public PluginError {
 public:
  using PluginError::PluginError;
};
// The file is not a loadable shared library (not ELF, wrong architecture, missing
// dependencies).
class NotASharedLibrary : public PluginError {
 public:
  using PluginError::PluginError;
};
// A shared library without a valid ho2 manifest.
class NotAnHo2Plugin : public PluginError {
 public:
  using PluginError::PluginError;
};
// Built against another framework ABI.
class AbiMismatch : public PluginError {
 public:
  using PluginError::PluginError;
};
// Two files register the same kind and name.
class DuplicatePlugin : public PluginError {
 public:
  using PluginError::PluginError;
};
// The plugin's factory threw; the message carries the original what().
class FactoryError : public PluginError {
 public:
  using PluginError::PluginError;
};
// No plugin of that kind has the name (message suggests the nearest names).
class UnknownPlugin : public Error {
 public:
  using Error::Error;
};

// ---- experiment files ----
// One problem at one place of a config file.
struct ConfigDiagnostic {
  std::string file;
  int line = 0;    // 1-based; 0 when the problem has no place (a missing key)
  int column = 0;  // 1-based
  std::string key;  // dotted key path, e.g. "policy.torso"
  std::string message;

  // "file:line:column: key: message"
  std::string format() const;
};

// Every problem found in an experiment file, reported together.
class ConfigError : public Error {
 public:
  explicit ConfigError(std::vector<ConfigDiagnostic> diagnostics);
  const std::vector<ConfigDiagnostic>& diagnostics() const { return diagnostics_; }

 private:
  std::vector<ConfigDiagnostic> diagnostics_;
};

// ---- runs ----
// A checkpoint that is truncated, corrupt, of another format version, or does not
// fit the experiment it is loaded into. Nothing of it is used.
class CheckpointError : public Error {
 public:
  using Error::Error;
};

// A plugin misbehaved during a run: it threw, its values turned non-finite (an
// optimizer's metrics or the policy it updates), or one call outlived
// `runner.step_timeout_s`. The message names the plugin, where it ran (actor i, the
// learner, the evaluator) and the step. The run ends without a further checkpoint,
// so the newest one on disk is the last written before the fault. Exit code 1.
class PluginFault : public Error {
 public:
  using Error::Error;
};

// A file could not be written (a full disk, a file-size limit, no permission). The
// file it was to replace is left as it was. Exit code 1.
class WriteError : public Error {
 public:
  using Error::Error;
};

// A message between the ranks of a distributed run (docs/distributed.md) that is not
// one: a foreign or wrong-version header, a length other than its header says, a
// failed checksum, or contents that do not fit the experiment. Nothing of it is used.
class MessageError : public Error {
 public:
  using Error::Error;
};

// A feature whose machinery is not part of this build (the message says what it
// requires). Exit code 1.
class Unavailable : public Error {
 public:
  using Error::Error;
};

}  // namespace ho2
