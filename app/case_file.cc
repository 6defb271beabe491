#include "app/case_file.h"

#include "app/parameters_internal.h"

#include <deal.II/base/exceptions.h>
#include <deal.II/base/function_parser.h>
#include <deal.II/base/point.h>
#include <deal.II/base/parameter_handler.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstdio>
#include <limits>
#include <regex>
#include <cmath>
#include <filesystem>
#include <map>
#include <memory>
#include <fstream>
#include <iostream>
#include <set>
#include <sstream>

namespace hyflume::app {

using dealii::ParameterHandler;
namespace Patterns = dealii::Patterns;

namespace internal {

void declare(ParameterHandler &prm, const std::string &name, const std::string &default_value,
             const Patterns::PatternBase &pattern, const std::string &unit,
             const std::string &documentation)
{
  prm.declare_entry(name, default_value, pattern, "[" + unit + "] " + documentation);
}

void refuse(const std::string &file, const std::string &entry, const std::string &what,
            const std::string &allowed)
{
  std::string msg = "case file '" + file + "': entry '" + entry + "' " + what;
  if (!allowed.empty()) msg += "; allowed: " + allowed;
  throw InputError(msg);
}

void refuse(const std::string &file, const std::vector<std::string> &entries, const std::string &what,
            const std::string &allowed)
{
  if (entries.size() == 1) refuse(file, entries[0], what, allowed);
  std::string names;
  for (std::size_t k = 0; k < entries.size(); ++k)
    names += (k == 0 ? "'" : k + 1 == entries.size() ? " and '" : ", '") + entries[k] + "'";
  std::string msg = "case file '" + file + "': entries " + names + " " + what;
  if (!allowed.empty()) msg += "; allowed: " + allowed;
  throw InputError(msg);
}

std::string trim(const std::string &s)
{
  // Any whitespace, as deal.II's Utilities::trim (a CRLF file's '\r' too).
  const char *space = " \t\r\n\v\f";
  const auto a = s.find_first_not_of(space), b = s.find_last_not_of(space);
  return a == std::string::npos ? std::string() : s.substr(a, b - a + 1);
}

std::vector<std::string> split(const std::string &s, char sep)
{
  std::vector<std::string> out;
  std::stringstream ss(s);
  for (std::string item; std::getline(ss, item, sep);)
    if (!trim(item).empty()) out.push_back(trim(item));
  return out;
}

namespace {
/// While it lives, std::cerr writes into a string: deal.II's FunctionParser prints muparser's
/// diagnosis there ("Message: <Missing parenthesis>", "Position: <9>", ...) before it throws.
class CapturedStderr
{
public:
  CapturedStderr() : previous_(std::cerr.rdbuf(text_.rdbuf())) {}
  ~CapturedStderr() { std::cerr.rdbuf(previous_); }
  CapturedStderr(const CapturedStderr &) = delete;
  CapturedStderr &operator=(const CapturedStderr &) = delete;
  /// muparser's message and position, "missing parenthesis at position 9"; empty if none.
  std::string reason() const
  {
    auto field = [&](const std::string &name) {
      const std::string all = text_.str();
      const auto at = all.find(name + ":");
      if (at == std::string::npos) return std::string();
      const auto open = all.find('<', at), close = all.find('>', open);
      return open == std::string::npos || close == std::string::npos ? std::string() : all.substr(open + 1, close - open - 1);
    };
    std::string message = field("Message");
    if (message.empty()) return message;
    message[0] = static_cast<char>(std::tolower(static_cast<unsigned char>(message[0])));
    while (!message.empty() && (message.back() == '.' || message.back() == ' ')) message.pop_back();
    const std::string position = field("Position");
    return position.empty() || message.find("position") != std::string::npos ? message
                                                                             : message + " at position " + position;
  }

private:
  std::ostringstream text_;
  std::streambuf *previous_;
};
} // namespace

template <int dim>
std::shared_ptr<dealii::FunctionParser<dim>> parse_formulas(const std::string &file, const std::string &entry,
                                                           const std::string &variables, const std::string &text,
                                                           const std::vector<std::string> &components,
                                                           const std::map<std::string, double> &constants,
                                                           const std::string &allowed)
{
  auto f = std::make_shared<dealii::FunctionParser<dim>>(static_cast<unsigned>(components.size()));
  const std::string what = components.size() == 1 ? "'" + text + "' is not a valid formula"
                                                  : "'" + text + "' is not a valid list of " +
                                                      std::to_string(components.size()) + " formulas";
  const CapturedStderr diagnosis;
  try
    {
      f->initialize(variables, text, constants);
    }
  catch (const std::exception &)
    {
      const std::string why = diagnosis.reason();
      refuse(file, entry, what + (why.empty() ? "" : " (" + why + ")"), allowed);
    }
  // muparser compiles lazily and finds an undefined name only when it evaluates: each component
  // once, at the origin.
  for (std::size_t k = 0; k < components.size(); ++k)
    try
      {
        (void)f->value(dealii::Point<dim>(), static_cast<unsigned>(k));
      }
    catch (const std::exception &)
      {
        const std::string why = diagnosis.reason();
        refuse(file, entry,
               (components.size() == 1 ? what : "'" + text + "': its " + components[k] + " formula is not valid") +
                 (why.empty() ? "" : " (" + why + ")"),
               allowed);
      }
  return f;
}
template std::shared_ptr<dealii::FunctionParser<1>> parse_formulas<1>(
  const std::string &, const std::string &, const std::string &, const std::string &, const std::vector<std::string> &,
  const std::map<std::string, double> &, const std::string &);
template std::shared_ptr<dealii::FunctionParser<2>> parse_formulas<2>(
  const std::string &, const std::string &, const std::string &, const std::string &, const std::vector<std::string> &,
  const std::map<std::string, double> &, const std::string &);

std::function<double(double)> formula(const std::string &file, const std::string &entry, const std::string &text,
                                      const std::string &variable, const std::map<std::string, double> &constants,
                                      double probe_value)
{
  std::string names;
  for (const auto &[k, v] : constants) names += (names.empty() ? "" : ", ") + k;
  const std::string allowed = "a muparser expression in " + variable + " (constants " + names + ")";
  const auto f = parse_formulas<1>(file, entry, variable, text, {variable}, constants, allowed);
  const double v = f->value(dealii::Point<1>(probe_value));
  if (!std::isfinite(v))
    refuse(file, entry, "'" + text + "' is not finite at " + variable + " = " + str(probe_value), allowed);
  return [f](double a) { return f->value(dealii::Point<1>(a)); };
}

void check_solitary_height(const std::string &file, double height, double depth)
{
  if (!(height > 0) || height > waves::max_solitary_height_over_depth * depth)
    refuse(file, "Wavemaker/Wave height", "is " + str(height) + " m for a solitary wave in " + str(depth) + " m",
           "0 < H <= 0.6 d (the first- and third-order solitary waves of the Goring paddle are weakly nonlinear "
           "theories)");
}

CsvTable time_series_table(const std::string &file, const std::string &entry, const std::string &name,
                           RunSettings &settings)
{
  if (name.empty()) refuse(file, entry, "is empty", "the path of a CSV file");
  const std::string case_dir = std::filesystem::path(file).parent_path().string();
  const bool absolute = std::filesystem::path(name).is_absolute();
  const std::string path = absolute || case_dir.empty() ? name : case_dir + "/" + name;
  // Where a relative path was looked for (a --set value too is relative to the case file).
  const std::string looked_for = absolute ? "" : " (taken relative to the case file's folder: " + path + ")";
  const std::string allowed = "a CSV file of numbers, a time t [s] and a value in each row";
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) refuse(file, entry, "is '" + name + "', which does not exist" + looked_for, allowed);
  // Not a FIFO or a device, which would block the reading.
  if (!std::filesystem::is_regular_file(path, ec))
    refuse(file, entry, "is '" + name + "', which is not a file" + looked_for, allowed);
  try
    {
      CsvTable t = read_csv_table(path);
      // What every interpolated series needs (waves::TabulatedSignal): a time and a value in
      // each row, two rows or more, the times increasing.
      if (t.columns.size() < 2)
        refuse(file, entry, "is '" + name + "', which has " + std::to_string(t.columns.size()) + " column(s)", allowed);
      const std::vector<double> &times = t.columns[0];
      if (times.size() < 2)
        refuse(file, entry, "is '" + name + "', which has " + std::to_string(times.size()) + " row(s) of numbers",
               "at least two rows (t, value)");
      for (std::size_t k = 1; k < times.size(); ++k)
        if (!(times[k] > times[k - 1]))
          refuse(file, entry, "is '" + name + "', whose row " + std::to_string(k + 1) + " of numbers (t = " + str(times[k]) +
                                " s) does not come after the one before it (t = " + str(times[k - 1]) + " s)",
                 "rows in increasing time");
      // The motion holds its first row before the series starts and its last after it ends.
      const double t0 = t.columns[0].front(), t1 = t.columns[0].back();
      if (t0 > 0 || t1 < settings.end_time)
        settings.notes.push_back(entry + " '" + name + "' covers t = " + str(t0) + " to " + str(t1) +
                                 " s of the run's 0 to " + str(settings.end_time) +
                                 " s; outside that the motion holds its first or last row");
      return t;
    }
  catch (const InputError &)
    {
      throw;
    }
  catch (const std::exception &e)
    {
      refuse(file, entry, "is '" + name + "', which cannot be used" + looked_for + ": " + e.what(), allowed);
    }
}

std::function<double(double)> time_formula(const std::string &file, const std::string &entry, const std::string &text,
                                           double gravity, double end_time)
{
  auto f = formula(file, entry, text, "t", {{"pi", M_PI}, {"g", gravity}}, 0.0);
  // A motion must stay finite over the whole run ('sqrt(0.5 - t)' is not past t = 0.5 s): found
  // here, it names the entry; found by the run, it would be a NaN in the state.
  for (int k = 1; k <= 1000; ++k)
    {
      const double t = end_time * k / 1000;
      if (!std::isfinite(f(t)))
        refuse(file, entry, "'" + text + "' is not finite at t = " + str(t) + " s, within the run",
               "a formula in t that is finite from 0 to Time/End time");
    }
  return f;
}


void declare_wave_theory_entries(dealii::ParameterHandler &prm)
{
  using dealii::Patterns::Integer;
  using dealii::Patterns::Selection;
  declare(prm, "Order", "1", Integer(1, 2), "-",
          "regular: 1 linear generation; 2 with the second-order correction that cancels the free second "
          "harmonic (Second-order theory). Give order 2 a Ramp time: its cos(2 omega t) part would "
          "otherwise start with a jump.");
  declare(prm, "Solitary theory", "third-order", Selection("first-order|third-order"), "-",
          "solitary: surface profile the Goring paddle follows: first-order: Boussinesq/KdV sech^2 with c = "
          "sqrt(g (d + H)) (Goring 1978, seed eqs. 4.5-4.6); third-order: Grimshaw (1971) / Fenton (1972) profile "
          "and celerity, a closer solitary wave of the Euler equations (less tail, steadier crest).");
  declare(prm, "Second-order theory", "full", Selection("full|long-wave"), "-",
          "order 2: full: Schaffer (1996) second-order theory with the evanescent modes of both orders; "
          "long-wave: Madsen (1971) depth-integrated correction, exact only as kh -> 0 (at kh = 0.68 it leaves "
          "a free second harmonic of 12 % of the bound one, docs/validation/fnpt_second_order).");
}

WaveTheoryEntries read_wave_theory_entries(dealii::ParameterHandler &prm)
{
  WaveTheoryEntries e;
  e.order = static_cast<int>(prm.get_integer("Order"));
  e.second_order = prm.get("Second-order theory") == "long-wave" ? waves::SecondOrderTheory::long_wave
                                                                 : waves::SecondOrderTheory::full;
  e.solitary = prm.get("Solitary theory") == "first-order" ? waves::SolitaryTheory::first_order
                                                           : waves::SolitaryTheory::third_order;
  return e;
}

} // namespace internal

/// Edit distance of two names, ignoring case (for "did you mean").
static std::size_t name_distance(const std::string &a, const std::string &b)
{
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i)
    {
      std::size_t diagonal = row[0];
      row[0] = i;
      for (std::size_t j = 1; j <= b.size(); ++j)
        {
          const std::size_t up = row[j];
          const bool same = std::tolower(static_cast<unsigned char>(a[i - 1])) ==
                            std::tolower(static_cast<unsigned char>(b[j - 1]));
          row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (same ? 0 : 1)});
          diagonal = up;
        }
    }
  return row[b.size()];
}

/// "; did you mean 'X'?" for the declared name nearest to `name`, if it is near enough.
std::string did_you_mean(const std::string &name, const std::vector<std::string> &declared)
{
  std::string best;
  std::size_t best_distance = std::max<std::size_t>(2, name.size() / 3) + 1;
  for (const auto &d : declared)
    if (const std::size_t k = name_distance(name, d); k < best_distance)
      {
        best = d;
        best_distance = k;
      }
  return best.empty() || best == name ? std::string() : "; did you mean '" + best + "'?";
}


namespace {

void declare_common(ParameterHandler &prm)
{
  using internal::declare;
  prm.enter_subsection("Case");
  declare(prm, "Name", "case", Patterns::Anything(), "-", "Short name of the case, used in output folder names.");
  declare(prm, "Description", "", Patterns::Anything(), "-", "One line saying what the case is.");
  declare(prm, "Source", "", Patterns::Anything(), "-", "Where the set-up and its reference data come from.");
  std::string names, doc = "Which solver runs the case:";
  for (const auto &s : internal::solver_hooks())
    {
      doc += std::string(names.empty() ? " " : "; ") + s.name + " (" + s.description + ")";
      names += (names.empty() ? "" : "|") + std::string(s.name);
    }
  doc += ".";
  declare(prm, "Solver", "sph", Patterns::Selection(names), "-", doc);
  prm.leave_subsection();

  prm.enter_subsection("Time");
  declare(prm, "End time", "1", Patterns::Double(0), "s", "Simulated duration, from t = 0 (positive).");
  declare(prm, "Probe interval", "0.001", Patterns::Double(0), "s",
          "Interval between rows of probes.csv (a row is written at the first step past each multiple).");
  declare(prm, "Snapshot interval", "0.05", Patterns::Double(0), "s",
          "Interval between snapshots (HDF5 + XDMF; SPH: the particles, FNPT: the fields on the mesh); 0 writes none.");
  declare(prm, "Checkpoint interval", "0", Patterns::Double(0), "s",
          "Interval of simulated time between checkpoints (checkpoint.h5 in the output folder, "
          "overwritten each time; also written when the run ends or is interrupted), from which "
          "`hyflume run ... --resume` continues; 0 writes none. A run resumed from a checkpoint at a "
          "multiple of the interval continues bit for bit as the run without the stop would have "
          "(SPH and FNPT alike).");
  prm.leave_subsection();

  prm.enter_subsection("Output");
  declare(prm, "Directory", "", Patterns::Anything(), "-",
          "Output folder; empty: runs/<Name>-<date>-<time> under the working directory. "
          "The command-line option --out overrides it.");
  prm.leave_subsection();
}

/// The message of a deal.II exception without the source-location banner.
std::string dealii_message(const dealii::ExceptionBase &e)
{
  std::ostringstream os;
  e.print_info(os);
  std::string s = os.str();
  while (!s.empty() && (s.back() == '\n' || s.back() == ' ')) s.pop_back();
  const auto first = s.find_first_not_of(" \n");
  return first == std::string::npos ? s : s.substr(first);
}

std::string read_solver(const std::string &path)
{
  ParameterHandler prm;
  prm.enter_subsection("Case");
  prm.declare_entry("Solver", "sph", Patterns::Anything());
  prm.declare_entry("Name", "case", Patterns::Anything());
  prm.declare_entry("Description", "", Patterns::Anything());
  prm.leave_subsection();
  prm.parse_input(path, "", true);
  prm.enter_subsection("Case");
  const std::string s = prm.get("Solver");
  prm.leave_subsection();
  return s;
}

/// Walks a ParameterHandler JSON tree and collects entry paths ("A/B/entry").
void collect_entries(const nlohmann::ordered_json &node, const std::string &prefix,
                     std::vector<std::pair<std::string, nlohmann::ordered_json>> &out)
{
  for (auto it = node.begin(); it != node.end(); ++it)
    {
      if (!it->is_object()) continue;
      const std::string path = prefix.empty() ? it.key() : prefix + "/" + it.key();
      if (it->contains("value") && (*it)["value"].is_string())
        out.emplace_back(path, *it);
      else
        collect_entries(*it, path, out);
    }
}

/// What the handler declares, by section path ("" the top, "SPH/Time stepping"): its
/// subsections and its entries with their pattern descriptions.
struct DeclaredSection
{
  std::vector<std::string> sections, entries;
  std::map<std::string, std::string> pattern;
};

/// The declarations of a handler's JSON tree, by section (from collect_entries' paths).
std::map<std::string, DeclaredSection> declared_sections(const nlohmann::ordered_json &tree)
{
  std::vector<std::pair<std::string, nlohmann::ordered_json>> entries;
  collect_entries(tree, "", entries);
  std::map<std::string, DeclaredSection> out;
  auto split = [](const std::string &path) {
    const auto cut = path.rfind('/');
    return cut == std::string::npos ? std::pair<std::string, std::string>{"", path}
                                    : std::pair<std::string, std::string>{path.substr(0, cut), path.substr(cut + 1)};
  };
  for (const auto &[path, e] : entries)
    {
      const auto [section, name] = split(path);
      DeclaredSection &d = out[section];
      d.entries.push_back(name);
      if (e.contains("pattern_description") && e["pattern_description"].is_string())
        d.pattern[name] = e["pattern_description"].get<std::string>();
      // The section and its parents in their parents' lists, in the order they are declared.
      for (std::string s = section; !s.empty();)
        {
          const auto [parent, child] = split(s);
          auto &list = out[parent].sections;
          if (std::find(list.begin(), list.end(), child) != list.end()) break;
          list.push_back(child);
          s = parent;
        }
    }
  return out;
}

/// The handler's declarations and values as deal.II's JSON tree (entries by section, each with
/// "value", "default_value", "documentation" and "pattern_description").
nlohmann::ordered_json parameter_tree(const ParameterHandler &prm)
{
  std::ostringstream js;
  prm.print_parameters(js, ParameterHandler::OutputStyle(ParameterHandler::JSON | ParameterHandler::KeepDeclarationOrder));
  return nlohmann::ordered_json::parse(js.str());
}

/// Whether a logical prm line starts with a keyword, which deal.II takes in lower or upper case.
bool starts_with_keyword(const std::string &line, const char *lower, const char *upper)
{
  return line.rfind(lower, 0) == 0 || line.rfind(upper, 0) == 0;
}

/// Whether deal.II reads the file as prm text (it reads .json and .xml files as such).
bool read_as_prm(const std::string &path)
{
  std::string extension = std::filesystem::path(path).extension().string();
  std::transform(extension.begin(), extension.end(), extension.begin(), [](unsigned char c) { return std::tolower(c); });
  return extension != ".json" && extension != ".xml";
}

/// Calls scan(line, number) for each logical line of a .prm file as deal.II's ParameterHandler
/// reads it: each physical line trimmed (a CRLF file's CR too), one ending in a backslash joined
/// with the next with nothing in between, numbered by its first physical line (but one continued
/// to the end of the file by the last). Comments are left in. Stops at the first scan that
/// returns a non-empty message, and returns it ("" if none does).
template <class Scan>
std::string for_each_prm_line(const std::string &path, Scan &&scan)
{
  std::ifstream in(path, std::ios::binary);
  std::string physical, joined;
  bool continued = false;
  int number = 0, first = 0;
  while (std::getline(in, physical))
    {
      ++number;
      if (!continued) first = number;
      std::string line = internal::trim(physical);
      if (!line.empty() && line.back() == '\\')
        {
          line.pop_back();
          joined += line;
          continued = true;
          continue;
        }
      joined += line;
      continued = false;
      if (std::string m = scan(joined, first); !m.empty()) return m;
      joined.clear();
    }
  if (continued) return scan(joined, number);
  return {};
}

/// The message for a case file that deal.II's ParameterHandler refused (`raw`: deal.II's own
/// text). The file is read again line by line, the way ParameterHandler::parse_input and
/// scan_line of deal.II 9.4 read it (each line trimmed; a trailing backslash joins the next line
/// to it with nothing between, before comments are cut; then '#' comments cut, tabs made spaces;
/// the keywords subsection/SUBSECTION, set/SET, end/END, include/INCLUDE), and the first line at
/// fault is described with the file, the line, the entry's whole path, its pattern, and for a
/// misspelt name the nearest declared one and the names allowed there. `prm` (null: the solver
/// is not known yet, the structure alone is checked) holds the declarations; values are tried on
/// it, which does not matter since the file is refused. Returns `raw` if no line is found at fault.
std::string case_file_error(const std::string &path, ParameterHandler *prm, const std::string &solver,
                            const std::string &raw)
{
  std::map<std::string, DeclaredSection> declared;
  if (prm)
    {
      declared = declared_sections(parameter_tree(*prm));
    }
  auto join = [](const std::vector<std::string> &v, const std::string &sep) {
    std::string out;
    for (const auto &x : v) out += (out.empty() ? "" : sep) + x;
    return out;
  };
  using internal::trim;
  std::vector<std::string> stack;
  std::vector<int> opened_at;
  const std::string in_solver = prm ? " for solver " + solver : std::string();
  // One logical line, as scan_line sees it; returns the message for a line at fault, or "".
  auto scan = [&](std::string line, int number) -> std::string {
    if (const auto hash = line.find('#'); hash != std::string::npos) line.erase(hash);
    std::replace(line.begin(), line.end(), '\t', ' ');
    line = trim(line);
    if (line.empty()) return {};
    const std::string where = "case file '" + path + "', line " + std::to_string(number) + ": ";
    const std::string section = join(stack, "/");
    const DeclaredSection &here = declared[section];
    const std::string scope = section.empty() ? "at the top" : "in " + section;
    if (starts_with_keyword(line, "subsection ", "SUBSECTION "))
      {
        const std::string name = trim(line.substr(11));
        // deal.II enters any declared node of that name, an entry's too.
        if (prm && std::find(here.sections.begin(), here.sections.end(), name) == here.sections.end() &&
            std::find(here.entries.begin(), here.entries.end(), name) == here.entries.end())
          return where + "section '" + (section.empty() ? name : section + "/" + name) + "' is not declared" + in_solver +
                 did_you_mean(name, here.sections) + " (sections " + scope + ": " +
                 (here.sections.empty() ? std::string("none") : join(here.sections, ", ")) + ")";
        stack.push_back(name);
        opened_at.push_back(number);
      }
    else if (starts_with_keyword(line, "end", "END"))
      {
        if (!trim(line.substr(3)).empty()) return where + "'" + line + "': nothing may follow 'end' on its line";
        if (stack.empty()) return where + "'end' closes no subsection";
        stack.pop_back();
        opened_at.pop_back();
      }
    else if (starts_with_keyword(line, "set ", "SET "))
      {
        const std::string rest = line.substr(4);
        const auto eq = rest.find('=');
        if (eq == std::string::npos) return where + "'" + line + "' is not of the form 'set NAME = VALUE'";
        if (!prm) return {};
        const std::string name = trim(rest.substr(0, eq)), value = trim(rest.substr(eq + 1));
        const std::string entry = section.empty() ? name : section + "/" + name;
        if (std::find(here.entries.begin(), here.entries.end(), name) == here.entries.end())
          return where + "entry '" + entry + "' is not declared" + in_solver + did_you_mean(name, here.entries) +
                 " (`hyflume doc --solver " + solver + "` lists every entry; " + scope + ": " +
                 (here.entries.empty() ? std::string("none") : join(here.entries, ", ")) + ")";
        if (value.find('{') != std::string::npos) return {}; // deal.II checks no pattern then
        bool matches = true;
        for (const auto &sub : stack) prm->enter_subsection(sub);
        try
          {
            prm->set(name, value);
          }
        catch (const dealii::ExceptionBase &)
          {
            matches = false;
          }
        for (std::size_t k = 0; k < stack.size(); ++k) prm->leave_subsection();
        if (!matches)
          {
            const auto p = here.pattern.find(name);
            return where + "entry '" + entry + "' is '" + value + "'; allowed: " +
                   (p == here.pattern.end() ? "see `hyflume doc --solver " + solver + "`" : p->second);
          }
      }
    else if (starts_with_keyword(line, "include ", "INCLUDE "))
      return raw; // an included file: deal.II's own message, which names it
    else
      return where + "'" + line + "' is neither 'subsection NAME', 'set NAME = VALUE' nor 'end'";
    return {};
  };
  // deal.II reads .json and .xml files as such: its message stands.
  if (!read_as_prm(path)) return raw;
  if (const std::string m = for_each_prm_line(path, scan); !m.empty()) return m;
  if (!stack.empty())
    return "case file '" + path + "': subsection '" + join(stack, "/") + "' opened on line " +
           std::to_string(opened_at.back()) + " has no 'end'";
  return raw;
}

/// Where s stops being UTF-8 text (RFC 3629: no overlong forms, surrogates or code points above
/// U+10FFFF), or npos if all of it is. deal.II reads bytes; the JSON of run.json needs UTF-8.
std::size_t first_non_utf8(const std::string &s)
{
  const auto *u = reinterpret_cast<const unsigned char *>(s.data());
  for (std::size_t i = 0, n = s.size(); i < n;)
    {
      const unsigned c = u[i];
      std::size_t len = c < 0x80 ? 1 : (c >> 5) == 0x6 ? 2 : (c >> 4) == 0xE ? 3 : (c >> 3) == 0x1E ? 4 : 0;
      if (len == 0 || i + len > n) return i;
      unsigned cp = len == 1 ? c : c & (0xFF >> (len + 1));
      for (std::size_t k = 1; k < len; ++k)
        {
          if ((u[i + k] & 0xC0) != 0x80) return i;
          cp = (cp << 6) | (u[i + k] & 0x3F);
        }
      const unsigned smallest[5] = {0, 0, 0x80, 0x800, 0x10000};
      if (cp < smallest[len] || cp > 0x10FFFF || (cp >= 0xD800 && cp <= 0xDFFF)) return i;
      i += len;
    }
  return std::string::npos;
}

/// The state of check_case_text across a file and the files it includes.
struct CaseTextScan
{
  std::vector<std::string> sections;
  std::map<std::string, std::pair<std::string, int>> set_where; // entry -> file, line
  int depth = 0;                                 // of includes
};

/// Reads a case file's text as deal.II's ParameterHandler does (for_each_prm_line, '#' starts a
/// comment, keywords in lower or upper case, 'include FILE' read in place, FILE as given) and
/// refuses, naming the file and line:
///  - text outside comments that is not UTF-8 (a Latin-1 'ä' in a description), or a byte-order
///    mark: deal.II would take the bytes as they are, and the run could not write its run.json;
///  - an entry set twice (in the file or in the files it includes): deal.II keeps the last value
///    silently, so a case edited by appending would run with a value its reader may not see.
/// Other faults of the syntax are left to deal.II's parser, and its messages (case_file_error).
void check_case_text(const std::string &path, CaseTextScan &state)
{
  if (!read_as_prm(path) || state.depth > 20) return;
  {
    std::ifstream in(path, std::ios::binary);
    std::string first;
    if (std::getline(in, first) && first.rfind("\xEF\xBB\xBF", 0) == 0)
      throw InputError("case file '" + path + "', line 1: starts with a UTF-8 byte-order mark; allowed: "
                       "plain UTF-8 text without it (save the file without a BOM)");
  }
  for_each_prm_line(path, [&](std::string line, int number) -> std::string {
    if (const auto hash = line.find('#'); hash != std::string::npos) line.erase(hash);
    const std::string where = "case file '" + path + "', line " + std::to_string(number);
    if (const auto bad = first_non_utf8(line); bad != std::string::npos)
      {
        char byte[8];
        std::snprintf(byte, sizeof byte, "0x%02X", static_cast<unsigned char>(line[bad]));
        throw InputError(where + ": byte " + byte + " (after '" + internal::trim(line.substr(0, bad)) +
                         "') is not UTF-8 text; allowed: UTF-8 (save the file as UTF-8, e.g. iconv -f latin1 -t utf-8)");
      }
    std::replace(line.begin(), line.end(), '\t', ' ');
    line = internal::trim(line);
    if (starts_with_keyword(line, "subsection ", "SUBSECTION "))
      state.sections.push_back(internal::trim(line.substr(11)));
    else if (starts_with_keyword(line, "end", "END") && !state.sections.empty())
      state.sections.pop_back();
    else if (starts_with_keyword(line, "include ", "INCLUDE "))
      {
        ++state.depth;
        check_case_text(internal::trim(line.substr(8)), state);
        --state.depth;
      }
    else if (starts_with_keyword(line, "set ", "SET "))
      {
        std::string entry;
        for (const auto &sec : state.sections) entry += sec + "/";
        const std::string rest = line.substr(4);
        entry += internal::trim(rest.substr(0, rest.find('=')));
        const auto [it, first] = state.set_where.emplace(entry, std::make_pair(path, number));
        if (!first)
          {
            const auto &[file, line_first] = it->second;
            throw InputError(where + ": entry '" + entry + "' is set again (first " +
                             (file == path ? "on line " : "in '" + file + "', line ") + std::to_string(line_first) +
                             "); allowed: one 'set' per entry (deal.II would keep the last one silently)");
          }
      }
    return {};
  });
}

/// check_case_text of a case file; returns where each entry is set (entry -> file, line).
std::map<std::string, std::pair<std::string, int>> check_case_text(const std::string &path)
{
  CaseTextScan state;
  check_case_text(path, state);
  return state.set_where;
}



/// Refuses a number in a Double entry (or in a list of them) that strtod cannot hold: deal.II's
/// pattern accepts 1e-320, but reading it fails (a subnormal), and the failure would name no entry.
void check_number_range(const std::string &path, const nlohmann::ordered_json &tree)
{
  std::vector<std::pair<std::string, nlohmann::ordered_json>> entries;
  collect_entries(tree, "", entries);
  // Numbers only: not the digits of a name such as a probe 'g1e999' in a map's keys.
  static const std::regex number(R"((^|[^A-Za-z0-9_.])([-+]?(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?))");
  for (const auto &[entry, e] : entries)
    {
      if (e.value("pattern_description", "").find("[Double") == std::string::npos) continue;
      const std::string value = e.value("value", "");
      for (std::sregex_iterator it(value.begin(), value.end(), number), end; it != end; ++it)
        {
          const std::string tok = (*it)[2].str();
          errno = 0;
          const double v = std::strtod(tok.c_str(), nullptr);
          if (errno == ERANGE || (v != 0 && std::fabs(v) < std::numeric_limits<double>::min()))
            internal::refuse(path, entry, "is '" + value + "': " + tok + " is beyond the range of a double",
                             "0, or magnitudes from 2.3e-308 to 1.7e308");
        }
    }
}

} // namespace

std::string locate_refusal(const std::string &message, const std::string &case_path,
                           const std::vector<std::string> &sets)
{
  std::map<std::string, std::pair<std::string, int>> set_where;
  try
    {
      set_where = check_case_text(case_path);
    }
  catch (const std::exception &)
    {
      // a file whose text is refused: its message gives the line already
    }
  // "case file 'F', line N: ..." is located already, F the case file or a file it includes (not
  // a line of a CSV file the message quotes; a quote in F's name does not mislead this).
  const std::string lead = "case file '";
  auto located_in = [&](const std::string &file) { return message.rfind(lead + file + "', line ", 0) == 0; };
  if (located_in(case_path)) return message;
  for (const auto &[entry, at] : set_where)
    if (located_in(at.first)) return message;
  // The entries the message is about: "entry 'E'" anywhere, and the list of "entries 'A' and 'B'".
  std::vector<std::string> named;
  auto add = [&](const std::string &entry) {
    if (std::find(named.begin(), named.end(), entry) == named.end()) named.push_back(entry);
  };
  for (std::size_t at = message.find("entry '"); at != std::string::npos; at = message.find("entry '", at + 1))
    {
      const auto close = message.find('\'', at + 7);
      if (close != std::string::npos) add(message.substr(at + 7, close - at - 7));
    }
  if (const auto at = message.find("entries '"); at != std::string::npos)
    for (std::size_t open = at + 8; open < message.size() && message[open] == '\'';)
      {
        const auto close = message.find('\'', open + 1);
        if (close == std::string::npos) break;
        add(message.substr(open + 1, close - open - 1));
        // the next name follows ", '" or " and '"
        if (message.compare(close + 1, 3, ", '") == 0) open = close + 3;
        else if (message.compare(close + 1, 6, " and '") == 0) open = close + 6;
        else break;
      }
  // Where each came from: the last --set of it (the one that counts), else the line that set it.
  struct Source
  {
    std::string entry, set_text, file;
    int line = 0;
  };
  std::vector<Source> sources;
  for (const std::string &entry : named)
    {
      Source src{entry, "", "", 0};
      for (auto it = sets.rbegin(); it != sets.rend() && src.set_text.empty(); ++it)
        try
          {
            if (parse_override(*it).path == entry) src.set_text = *it;
          }
        catch (const InputError &)
          {
          }
      if (src.set_text.empty())
        {
          const auto it = set_where.find(entry);
          if (it == set_where.end()) continue; // a default value
          src.file = it->second.first;
          src.line = it->second.second;
        }
      if (!src.set_text.empty() && message.find("--set '" + entry) != std::string::npos) continue; // said already
      sources.push_back(src);
    }
  if (sources.empty()) return message;
  const std::string prefix = lead + case_path + "': ";
  if (named.size() == 1)
    {
      const Source &src = sources[0];
      if (!src.set_text.empty()) return message + " (the value comes from --set '" + src.set_text + "')";
      if (message.rfind(prefix, 0) == 0)
        return lead + src.file + "', line " + std::to_string(src.line) + ": " + message.substr(prefix.size());
    }
  std::string where;
  for (const Source &src : sources)
    where += (where.empty() ? "'" : ", '") + src.entry + "' " +
             (!src.set_text.empty() ? "from --set '" + src.set_text + "'"
              : src.file == case_path ? "on line " + std::to_string(src.line)
                                      : "in '" + src.file + "', line " + std::to_string(src.line));
  return message + " (set: " + where + ")";
}

Override parse_override(const std::string &text)
{
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0)
    throw InputError("--set '" + text + "': expected \"Section/entry=value\"");
  return {internal::trim(text.substr(0, eq)), internal::trim(text.substr(eq + 1))};
}

struct CaseFile::Impl
{
  std::string path;
  ParameterHandler prm;
  RunSettings settings;
  std::any config;     // the solver's configuration
  std::string derived; // what `check` prints about it
  nlohmann::ordered_json tree; // full JSON of the handler (values, defaults, documentation)
};

CaseFile::CaseFile() : impl_(std::make_unique<Impl>()) {}
CaseFile::CaseFile(CaseFile &&) noexcept = default;
CaseFile &CaseFile::operator=(CaseFile &&) noexcept = default;
CaseFile::~CaseFile() = default;

const std::string &CaseFile::path() const { return impl_->path; }
const RunSettings &CaseFile::settings() const { return impl_->settings; }
const std::any &CaseFile::solver_config() const { return impl_->config; }
const sph::SphConfig &CaseFile::sph() const { return std::any_cast<const sph::SphConfig &>(impl_->config); }

CaseFile CaseFile::load(const std::string &path, const std::vector<Override> &overrides)
{
  if (!std::filesystem::is_regular_file(path))
    throw InputError("case file '" + path + "' does not exist or is not a file");
  {
    std::ifstream probe(path);
    if (!probe) throw InputError("case file '" + path + "' cannot be read");
  }
  check_case_text(path);
  CaseFile cf;
  Impl &d = *cf.impl_;
  d.path = path;
  ParameterHandler &prm = d.prm;
  std::string solver;
  const internal::SolverHooks *hooks = nullptr;
  try
    {
      try
        {
          solver = read_solver(path);
        }
      catch (const dealii::ExceptionBase &e)
        {
          throw InputError(case_file_error(path, nullptr, "", "case file '" + path + "': " + dealii_message(e)));
        }
      hooks = internal::find_solver(solver);
      if (!hooks)
        {
          std::string names;
          for (const auto &s : internal::solver_hooks()) names += (names.empty() ? "" : ", ") + std::string(s.name);
          internal::refuse(path, "Case/Solver", "is '" + solver + "'", names);
        }
      declare_common(prm);
      hooks->declare(prm);
      try
        {
          prm.parse_input(path, "", false);
        }
      catch (const dealii::ExceptionBase &e)
        {
          throw InputError(case_file_error(path, &prm, solver, "case file '" + path + "': " + dealii_message(e)));
        }
    }
  catch (const InputError &)
    {
      throw;
    }
  catch (const dealii::ExceptionBase &e)
    {
      throw InputError("case file '" + path + "': " + dealii_message(e));
    }
  catch (const std::exception &e)
    {
      throw InputError("case file '" + path + "': " + e.what());
    }

  // Overrides from the command line: check the entry exists before setting it (entering an
  // undeclared subsection would silently create it).
  {
    const auto tree = parameter_tree(prm);
    std::vector<std::pair<std::string, nlohmann::ordered_json>> entries;
    collect_entries(tree, "", entries);
    for (const Override &o : overrides)
      {
        bool known = false;
        std::vector<std::string> paths;
        for (const auto &e : entries)
          {
            known = known || e.first == o.path;
            paths.push_back(e.first);
          }
        if (!known)
          throw InputError("--set '" + o.path + "=" + o.value + "': no entry '" + o.path +
                           "' is declared for solver " + solver + did_you_mean(o.path, paths) +
                           " (`hyflume doc --solver " + solver + "` lists every entry)");
        if (first_non_utf8(o.value) != std::string::npos)
          throw InputError("--set '" + o.path + "=...': the value is not UTF-8 text; allowed: UTF-8");
        if (o.path == "Case/Solver" && o.value != solver)
          throw InputError("--set '" + o.path + "=" + o.value + "': the solver is read from the case file '" + path +
                           "' (" + solver + " there), before the entries it declares; write a case file for the " +
                           o.value + " solver instead");
        std::vector<std::string> parts;
        std::stringstream ss(o.path);
        for (std::string s; std::getline(ss, s, '/');) parts.push_back(s);
        for (std::size_t k = 0; k + 1 < parts.size(); ++k) prm.enter_subsection(parts[k]);
        try
          {
            prm.set(parts.back(), o.value);
          }
        catch (const dealii::ExceptionBase &e)
          {
            for (std::size_t k = 0; k + 1 < parts.size(); ++k) prm.leave_subsection();
            throw InputError("--set '" + o.path + "=" + o.value + "': " + dealii_message(e));
          }
        for (std::size_t k = 0; k + 1 < parts.size(); ++k) prm.leave_subsection();
      }
  }

  // The resolved values (the readers below only read them): checked here, recorded for run.json.
  d.tree = parameter_tree(prm);
  check_number_range(path, d.tree);

  RunSettings &s = d.settings;
  s.solver = solver;
  prm.enter_subsection("Case");
  s.name = prm.get("Name");
  s.description = prm.get("Description");
  s.source = prm.get("Source");
  prm.leave_subsection();
  prm.enter_subsection("Time");
  s.end_time = prm.get_double("End time");
  s.probe_interval = prm.get_double("Probe interval");
  s.snapshot_interval = prm.get_double("Snapshot interval");
  s.checkpoint_interval = prm.get_double("Checkpoint interval");
  prm.leave_subsection();
  prm.enter_subsection("Output");
  s.output_directory = prm.get("Directory");
  prm.leave_subsection();

  using internal::refuse;
  using internal::str;
  // The runs compare times to 1e-12 s, and step their output times by summing the intervals: a
  // shorter run, or an interval too small to move the sum, would never end.
  if (!(s.end_time >= 1e-9))
    refuse(path, "Time/End time", "is " + str(s.end_time) + " s", "a positive duration of at least 1e-9 s");
  if (!(s.probe_interval > 0))
    refuse(path, "Time/Probe interval", "is " + str(s.probe_interval) + " s", "a positive interval");
  const std::pair<const char *, double> intervals[3] = {{"Time/Probe interval", s.probe_interval},
                                                        {"Time/Snapshot interval", s.snapshot_interval},
                                                        {"Time/Checkpoint interval", s.checkpoint_interval}};
  for (const auto &[entry, interval] : intervals)
    if (interval > 0 && interval < 1e-9 * s.end_time)
      refuse(path, entry, "is " + str(interval) + " s, more than 1e9 outputs over the " + str(s.end_time) + " s run",
             "0 (none; not for the probes) or at least End time x 1e-9 = " + str(1e-9 * s.end_time) + " s");
  if (s.name.empty() || s.name.find_first_of("/\\ \t") != std::string::npos)
    refuse(path, "Case/Name", "is '" + s.name + "'", "a non-empty name without spaces or slashes");

  d.config = hooks->read(prm, path, s);
  d.derived = hooks->derived(d.config);
  return cf;
}

nlohmann::json CaseFile::parameters_json() const
{
  std::vector<std::pair<std::string, nlohmann::ordered_json>> entries;
  collect_entries(impl_->tree, "", entries);
  nlohmann::json out = nlohmann::json::object();
  for (const auto &[p, e] : entries)
    {
      nlohmann::json *node = &out;
      std::stringstream ss(p);
      std::vector<std::string> parts;
      for (std::string s; std::getline(ss, s, '/');) parts.push_back(s);
      for (std::size_t k = 0; k + 1 < parts.size(); ++k) node = &(*node)[parts[k]];
      (*node)[parts.back()] = e["value"];
    }
  return out;
}

std::string CaseFile::describe() const
{
  std::vector<std::pair<std::string, nlohmann::ordered_json>> entries;
  collect_entries(impl_->tree, "", entries);
  std::ostringstream os;
  os << "case file " << impl_->path << " (solver " << impl_->settings.solver << "): "
     << entries.size() << " parameters\n";
  for (const auto &[p, e] : entries)
    {
      std::string doc = e.value("documentation", "");
      std::string unit = "-";
      if (!doc.empty() && doc[0] == '[')
        {
          const auto close = doc.find(']');
          unit = doc.substr(1, close - 1);
          doc = doc.substr(close + 1);
          if (!doc.empty() && doc[0] == ' ') doc.erase(0, 1);
        }
      const std::string value = e.value("value", ""), def = e.value("default_value", "");
      os << p << " = " << (value.empty() ? "\"\"" : value);
      if (value != def) os << "   (default: " << (def.empty() ? "\"\"" : def) << ")";
      else os << "   (default)";
      os << "   unit: " << unit << "\n      " << doc << "\n";
    }
  if (!impl_->derived.empty()) os << "derived: " << impl_->derived << "\n";
  return os.str();
}

std::string CaseFile::reference_markdown(const std::string &solver)
{
  const internal::SolverHooks *hooks = internal::find_solver(solver);
  if (!hooks)
    {
      std::string names;
      for (const auto &h : internal::solver_hooks()) names += (names.empty() ? "" : ", ") + std::string(h.name);
      throw InputError("no solver named '" + solver + "'; allowed: " + names);
    }
  ParameterHandler prm;
  declare_common(prm);
  hooks->declare(prm);
  const auto tree = parameter_tree(prm);
  std::vector<std::pair<std::string, nlohmann::ordered_json>> entries;
  collect_entries(tree, "", entries);
  std::ostringstream os;
  os << "| entry | default | allowed | unit | meaning |\n|---|---|---|---|---|\n";
  auto cell = [](std::string s) {
    for (std::size_t k = 0; (k = s.find('|', k)) != std::string::npos; k += 2) s.replace(k, 1, "\\|");
    return s;
  };
  for (const auto &[p, e] : entries)
    {
      std::string doc = e.value("documentation", ""), unit = "-";
      if (!doc.empty() && doc[0] == '[')
        {
          const auto close = doc.find(']');
          unit = doc.substr(1, close - 1);
          doc = doc.substr(close + 1);
          if (!doc.empty() && doc[0] == ' ') doc.erase(0, 1);
        }
      std::string pattern = e.value("pattern_description", "");
      os << "| `" << p << "` | `" << cell(e.value("default_value", "")) << "` | " << cell(pattern) << " | "
         << unit << " | " << cell(doc) << " |\n";
    }
  return os.str();
}

std::pair<std::string, std::string> CaseFile::summary(const std::string &path)
{
  ParameterHandler prm;
  prm.enter_subsection("Case");
  prm.declare_entry("Name", "", Patterns::Anything());
  prm.declare_entry("Description", "", Patterns::Anything());
  prm.leave_subsection();
  try
    {
      prm.parse_input(path, "", true);
    }
  catch (const dealii::ExceptionBase &e)
    {
      return {std::filesystem::path(path).stem().string(), "(unreadable: " + dealii_message(e) + ")"};
    }
  prm.enter_subsection("Case");
  auto r = std::make_pair(prm.get("Name"), prm.get("Description"));
  prm.leave_subsection();
  return r;
}

} // namespace hyflume::app
