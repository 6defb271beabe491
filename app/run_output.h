// The output folder of a run: run.json, probes.csv, log.txt and snapshots/ with particles.xdmf.
// The files are flushed as they are written (probes.csv at least once a second, and whenever
// run.json is written), so a run that stops leaves readable output.
#pragma once

#include <nlohmann/json.hpp>

#include <chrono>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace hyflume::app {

/// A run that cannot write its output (a full disk, a folder taken away). It stops the run with
/// exit code 4; the files written until then stay as they were (run.json is replaced atomically,
/// so it keeps its last complete state).
class OutputError : public std::runtime_error
{
public:
  using std::runtime_error::runtime_error;
};

/// Calls write(), which writes `file` (a snapshot, an index): any failure it throws becomes an
/// OutputError that names the file.
template <class Write>
void write_output(const std::string &file, Write &&write)
{
  try
    {
      write();
    }
  catch (const OutputError &)
    {
      throw;
    }
  catch (const std::exception &e)
    {
      throw OutputError("cannot write " + file + ": " + e.what());
    }
}

class RunOutput
{
public:
  /// Creates the folder (refuses a path that exists as a file).
  explicit RunOutput(const std::string &directory);

  const std::string &directory() const { return dir_; }

  /// Appends a line to log.txt and echoes it to standard output (unless set_echo(false)).
  void log(const std::string &line, bool echo = true);
  /// false: never echo (the MPI ranks other than 0 of an FNPT run).
  void set_echo(bool echo) { echo_ = echo; }
  /// true: the folder is a scratch copy (the MPI ranks other than 0): a write that fails there is
  /// ignored, since rank 0 writes the run's output.
  void set_scratch(bool scratch) { scratch_ = scratch; }

  /// Starts probes.csv with the header "t,<names...>".
  void open_probes(const std::vector<std::string> &names);
  /// Continues the probes.csv of a run resumed at time t: keeps its rows up to t (those of the
  /// stopped run after its checkpoint go) and appends from there. Throws InputError if the file is
  /// missing or its header is not "t,<names...>".
  void continue_probes(const std::vector<std::string> &names, double t);
  /// Throws InputError unless `directory`/probes.csv exists with the header "t,<names...>" (what
  /// continue_probes needs; checked before a resumed run writes anything).
  static void check_probes_resumable(const std::string &directory, const std::vector<std::string> &names);
  /// The same for any CSV file of a run (`what` names its columns in the message).
  static void check_csv_resumable(const std::string &file, const std::string &header, const char *what);
  /// Of a CSV file whose first column is t (probes.csv, the FNPT steps.csv): keeps the header and
  /// the rows up to t, drops the later ones (a resumed run's files continue from its checkpoint).
  static void keep_rows_until(const std::string &path, double t);
  /// Writes the rows so far to the file (before a checkpoint). Throws OutputError if it cannot.
  void flush_probes();
  /// Appends a row; flushed by the next row written a second or more after the last flush, by
  /// flush_probes(), and by write_run_json().
  void write_probes(double t, const std::vector<double> &values);

  /// Writes run.json atomically (temporary file + rename); throws OutputError, with the old
  /// run.json left in place, if it cannot.
  void write_run_json(const nlohmann::json &j);

private:
  std::string dir_;
  std::ofstream log_, probes_;
  std::vector<char> row_; // one row of probes.csv, formatted
  std::chrono::steady_clock::time_point probes_flushed_{};
  bool echo_ = true, scratch_ = false;
};

/// Folder name for a run that names none: runs/<name>-<YYYYmmdd-HHMMSS>.
std::string default_run_directory(const std::string &case_name);

std::string program_version();

class CaseFile;
/// The opening of run.json, the same for every solver: program, version, case file and name,
/// description, solver, status "running", every resolved parameter.
nlohmann::json run_record(const CaseFile &cf);

} // namespace hyflume::app
