// Helpers shared by the translation units that declare and read case-file parameters.
// Includes deal.II: only case_file.cc and the *_case.cc readers include this header.
#pragma once

#include "app/case_file.h"
#include "app/csv_table.h"
#include "fnpt/config.h"
#include "waves/wavemaker.h"

#include <deal.II/base/function_parser.h>
#include <deal.II/base/parameter_handler.h>

#include <functional>
#include <map>
#include <string>
#include <vector>

#include <any>
#include <sstream>
#include <string>
#include <vector>

namespace hyflume::app::internal {

/// Declares an entry whose documentation starts with its unit in brackets, "[m] ...", which
/// `hyflume check` prints in its own column. Use "-" for dimensionless entries.
void declare(dealii::ParameterHandler &prm, const std::string &name, const std::string &default_value,
             const dealii::Patterns::PatternBase &pattern, const std::string &unit,
             const std::string &documentation);

/// "case file 'F': entry 'Section/entry' <what>; allowed: <allowed>".
[[noreturn]] void refuse(const std::string &file, const std::string &entry, const std::string &what,
                         const std::string &allowed);

/// The same for a value that several entries set together (a tank motion's amplitude and
/// frequency): "case file 'F': entries 'A' and 'B' <what>; allowed: <allowed>".
[[noreturn]] void refuse(const std::string &file, const std::vector<std::string> &entries, const std::string &what,
                         const std::string &allowed);

/// The string with leading and trailing blanks removed.
std::string trim(const std::string &s);
/// The non-blank items of a `sep`-separated list, each trimmed.
std::vector<std::string> split(const std::string &s, char sep);
/// A deal.II FunctionParser of the components of `text` (separated by ';') in `variables`:
/// refused, naming the entry and giving muparser's reason (which deal.II would print to the
/// terminal), if it does not parse or a component cannot be evaluated at the origin (an
/// undefined name). `components` names them in the messages ({"u", "w"}).
template <int dim>
std::shared_ptr<dealii::FunctionParser<dim>> parse_formulas(const std::string &file, const std::string &entry,
                                                           const std::string &variables, const std::string &text,
                                                           const std::vector<std::string> &components,
                                                           const std::map<std::string, double> &constants,
                                                           const std::string &allowed);
/// A muparser formula of one variable (deal.II FunctionParser), refused with the entry's name if it
/// does not parse or is not finite at `probe_value`.
std::function<double(double)> formula(const std::string &file, const std::string &entry, const std::string &text,
                                      const std::string &variable, const std::map<std::string, double> &constants,
                                      double probe_value);
/// Refuses a solitary wave (Wavemaker/Wave height) outside 0 < H <= 0.6 d, the range of the
/// Goring paddle's theories (waves::max_solitary_height_over_depth); both solvers call it.
void check_solitary_height(const std::string &file, double height, double depth);
/// The time series (t, value, ...) that a case-file entry names, a CSV file taken relative to the
/// case file's folder: refused, naming the entry, when it is not a readable file of finite
/// numbers; a series that does not cover the run (0 to End time) is noted in settings.notes, with
/// what the motion does outside it (holds its first or last row).
CsvTable time_series_table(const std::string &file, const std::string &entry, const std::string &name,
                           RunSettings &settings);
/// A formula of time t (constants pi, g) that drives a motion: refused as `formula` does, and also
/// where it is not finite at any of 1000 instants over (0, end_time].
std::function<double(double)> time_formula(const std::string &file, const std::string &entry, const std::string &text,
                                           double gravity, double end_time);

/// The entries of the Wavemaker section that both solvers share and that choose the wave theory:
/// Order, Second-order theory, Solitary theory (declared and read in case_file.cc).
void declare_wave_theory_entries(dealii::ParameterHandler &prm);
struct WaveTheoryEntries
{
  int order = 1;
  waves::SecondOrderTheory second_order = waves::SecondOrderTheory::full;
  waves::SolitaryTheory solitary = waves::SolitaryTheory::third_order;
};
WaveTheoryEntries read_wave_theory_entries(dealii::ParameterHandler &prm);

/// Declarations and reader of the SPH solver's sections (sph_case.cc).
void declare_sph_parameters(dealii::ParameterHandler &prm);
sph::SphConfig read_sph_config(dealii::ParameterHandler &prm, const std::string &file,
                               RunSettings &settings);

/// Declarations and reader of the FNPT solver's sections (fnpt_case.cc).
void declare_fnpt_parameters(dealii::ParameterHandler &prm);
fnpt::FnptConfig read_fnpt_config(dealii::ParameterHandler &prm, const std::string &file,
                                  RunSettings &settings);

/// What the program knows about one solver: how to declare and read its case-file sections
/// (the reader does every physical consistency check and refuses bad input with InputError),
/// the derived quantities `hyflume check` prints, and how to run it. The table is in solvers.cc.
struct SolverHooks
{
  const char *name;
  const char *description;
  void (*declare)(dealii::ParameterHandler &prm);
  std::any (*read)(dealii::ParameterHandler &prm, const std::string &file, RunSettings &settings);
  std::string (*derived)(const std::any &config);
};
const std::vector<SolverHooks> &solver_hooks();
const SolverHooks *find_solver(const std::string &name);

template <class T>
std::string str(const T &v)
{
  std::ostringstream os;
  os.precision(10);
  os << v;
  return os.str();
}

} // namespace hyflume::app::internal
