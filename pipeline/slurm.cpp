#include "pipeline/slurm.hpp"

#include <fmt/format.h>

#include "pipeline/shell.hpp"

namespace diefill::pipeline {

std::string slurm_script(const SweepPlan& s, const SlurmSweep& o) {
  const bool dem_only = s.mode == SweepMode::dem;
  std::string args = shell_word(s.study_file.string());
  for (const std::string& a : o.assignments) args += " --set " + shell_word(a);
  args += " --out " + shell_word(s.layout.root().string());
  if (dem_only) args += " --dem-only --threads " + std::to_string(o.threads);
  std::string collect_args = args;
  if (!o.metric.empty()) collect_args += " --metric " + shell_word(o.metric);
  const std::string out = s.layout.root().string();
  return fmt::format(
      "#!/bin/bash\n"
      "# The sweep of study {name} ({n} points) as a Slurm job array: one point per task.\n"
      "# Written by diefill sweep --emit-slurm. Submit with:  sbatch {script_raw}\n"
      "# Each task runs its point as `diefill sweep ... --point INDEX`, which runs\n"
      "# `diefill {mode}` on the study with that point's overrides (row INDEX, from 0 below the header, of\n"
      "# {out_raw}/points.csv) and writes the point's done marker. Task 0 also submits the\n"
      "# collect step, `diefill sweep ... --collect-only`, to run once every task has\n"
      "# ended (it is `bash {script_raw} collect` by hand). A finished point is not run\n"
      "# again: resubmitting the script reruns only the points that failed.\n"
      "#SBATCH --job-name=diefill-sweep-{name}\n"
      "#SBATCH --array=0-{last}\n"
      "#SBATCH --ntasks=1\n"
      "#SBATCH --cpus-per-task={cpus}\n"
      "#SBATCH --output={out_raw}/slurm-%A_%a.log\n"
      "set -euo pipefail\n"
      "diefill={exe}\n"
      "cd {cwd}\n"
      "if [ \"${{1:-}}\" = collect ]; then\n"
      "  exec \"$diefill\" sweep {collect_args} --collect-only\n"
      "fi\n"
      "task=${{SLURM_ARRAY_TASK_ID:?run this script with sbatch, or as: bash {script} collect}}\n"
      "if [ \"$task\" = 0 ]; then\n"
      "  sbatch --dependency=afterany:\"$SLURM_ARRAY_JOB_ID\" --job-name=diefill-sweep-{name}-collect \\\n"
      "    --output={out}/slurm-collect-%j.log --wrap \"bash {script} collect\" ||\n"
      "    echo \"could not submit the collect step; when every task has ended, run: bash {script_raw} collect\" >&2\n"
      "fi\n"
      "echo \"point $task: $(sed -n \"$((task + 2))p\" {out}/points.csv) (columns: $(head -n 1 {out}/points.csv))\"\n"
      "exec \"$diefill\" sweep {args} --point \"$task\"\n",
      fmt::arg("name", s.name), fmt::arg("n", s.points.size()), fmt::arg("script", shell_word(o.script.string())),
      fmt::arg("out_raw", out), fmt::arg("script_raw", o.script.string()), fmt::arg("mode", keyword(s.mode)),
      fmt::arg("out", shell_word(out)), fmt::arg("last", s.points.size() - 1), fmt::arg("cpus", dem_only ? o.threads : 1),
      fmt::arg("exe", shell_word(o.diefill.string())), fmt::arg("cwd", shell_word(o.cwd.string())),
      fmt::arg("collect_args", collect_args), fmt::arg("args", args));
}

}  // namespace diefill::pipeline
