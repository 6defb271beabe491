// Dispatch of a run to the solver its case file names.
#include "app/fnpt_runner.h"
#include "app/sph_runner.h"

namespace hyflume::app {

int run_case(const CaseFile &cf, const RunOptions &options)
{
  const std::string &solver = cf.settings().solver;
  if (solver == "sph") return run_sph_case(cf, options);
  if (solver == "fnpt") return run_fnpt_case(cf, options);
  throw InputError("case file '" + cf.path() + "': solver '" + solver + "' cannot run in this build");
}

std::string check_case_setup(const CaseFile &cf)
{
  const std::string &solver = cf.settings().solver;
  if (solver == "sph") return check_sph_setup(cf);
  if (solver == "fnpt") return check_fnpt_setup(cf);
  throw InputError("case file '" + cf.path() + "': solver '" + solver + "' cannot run in this build");
}

} // namespace hyflume::app
