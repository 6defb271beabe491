// A case file: a deal.II ParameterHandler .prm file, read and checked before any computation.
//
// This header is free of deal.II so that the rest of the program compiles fast; the two
// translation units that touch ParameterHandler and FunctionParser are case_file.cc and
// sph_case.cc.
#pragma once

#include "sph/config.h"

#include <nlohmann/json.hpp>

#include <any>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace hyflume::app {

/// Bad input: the run is refused (exit code 2). The message names the file, the entry and what
/// is allowed.
class InputError : public std::runtime_error
{
public:
  using std::runtime_error::runtime_error;
};

/// One `--set "Section/Subsection/entry=value"` override.
struct Override
{
  std::string path;  // Section/Subsection/entry
  std::string value;
};
Override parse_override(const std::string &text);

/// Where the value a refusal is about came from, for the message: for an entry that a `--set`
/// gave, "(the value comes from --set '...')"; else the file and line that set it in the case file
/// or the files it includes ("case file 'F', line N: ..."). Messages that give a line already, or
/// name no entry, are returned as they are. `sets`: the --set texts.
std::string locate_refusal(const std::string &message, const std::string &case_path,
                           const std::vector<std::string> &sets);

/// "; did you mean 'X'?" for the name in `declared` nearest to `name` (ignoring case), or empty
/// if none is near: for messages about a misspelt entry, section or case name.
std::string did_you_mean(const std::string &name, const std::vector<std::string> &declared);

/// Settings common to every solver.
struct RunSettings
{
  std::string name, description, source, solver;
  double end_time = 1.0;
  double probe_interval = 1e-3;
  double snapshot_interval = 0.0;
  double checkpoint_interval = 0.0; // 0: no checkpoints
  std::string output_directory; // empty: runs/<name>-<timestamp>
  /// What the reader found worth saying about a valid case (a time series that ends before the
  /// run does): `check` prints each, a run logs them and keeps them in run.json ("notes").
  std::vector<std::string> notes;
};

class CaseFile
{
public:
  /// Reads and validates the file, applies the overrides. Throws InputError.
  static CaseFile load(const std::string &path, const std::vector<Override> &overrides = {});
  CaseFile(CaseFile &&) noexcept;
  CaseFile &operator=(CaseFile &&) noexcept;
  ~CaseFile();

  const std::string &path() const;
  const RunSettings &settings() const;

  /// The solver's configuration as read and checked by its reader (see app/solvers.cc):
  /// sph::SphConfig for solver sph.
  const std::any &solver_config() const;
  /// The SPH configuration (solver = sph), with every physical consistency check done.
  const sph::SphConfig &sph() const;

  /// Every resolved parameter as a JSON tree (section -> entry -> value).
  nlohmann::json parameters_json() const;
  /// Human-readable table: every resolved entry with its value, default, unit and description.
  std::string describe() const;

  /// Markdown reference of every entry a solver's case files can set: section, entry, default,
  /// allowed values, unit and description (for `hyflume doc` and docs/case-file-reference.md).
  static std::string reference_markdown(const std::string &solver);

  /// Name and description of a case file, without full validation (for `hyflume list`).
  static std::pair<std::string, std::string> summary(const std::string &path);

private:
  CaseFile();
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

} // namespace hyflume::app
