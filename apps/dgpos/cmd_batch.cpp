// dgpos batch LIST --out DIR: independent missions in parallel with GNU parallel (one
// `dgpos run` per line of LIST, results in DIR/<folder of each mission file>/), or print the
// Slurm job-array script that does the same on a cluster (docs/pipeline.md "Batch").
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>

#include "command.hpp"
#include "dgpos/io/text.hpp"

namespace {
struct Opts {
  std::string list, out;
  int jobs = 0;
  bool slurm = false;
};
std::string Quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}
std::string SelfPath() {
  char buf[4096];
  const ssize_t n = readlink("/proc/self/exe", buf, sizeof buf - 1);
  return n > 0 ? std::string(buf, static_cast<size_t>(n)) : std::string("dgpos");
}
}  // namespace

DGPOS_COMMAND("batch", "Run a list of missions in parallel (GNU parallel) or as a Slurm job array", [](CLI::App& sub) {
  auto o = std::make_shared<Opts>();
  sub.add_option("list", o->list, "Text file: one mission.yaml path per line ('#' comments)")->required();
  sub.add_option("--out", o->out, "Output root: one folder per mission (named after the mission's folder)")->required();
  sub.add_option("-j,--jobs", o->jobs, "Parallel jobs (default: number of cores)");
  sub.add_flag("--slurm", o->slurm, "Print a Slurm job-array script instead of running");
  return dgpos::cli::Runner([o]() {
    auto text = dgpos::io::ReadWholeFile(o->list);
    if (!text) throw dgpos::DataError(text.error());
    dgpos::io::LineCursor cur(text.value());
    std::string_view line;
    std::string jobs;  // two tab-separated columns for GNU parallel: mission file, output folder
    int n = 0;
    while (cur.Next(&line)) {
      const auto t = dgpos::io::Trim(line);
      if (t.empty() || t.front() == '#') continue;
      const std::string m(t);
      if (!std::ifstream(m)) throw dgpos::DataError(o->list, cur.line_number(), "", "mission file not found: " + m);
      const std::string name = std::filesystem::absolute(m).parent_path().filename().string();
      jobs += m + "\t" + o->out + "/" + name + "\n";
      ++n;
    }
    if (n == 0) throw dgpos::DataError(o->list, 0, "", "no missions listed");
    const std::string self = SelfPath();
    if (o->slurm) {
      std::printf(
          "#!/bin/bash\n#SBATCH --job-name=dgpos-batch\n#SBATCH --array=1-%d\n#SBATCH --cpus-per-task=1\n#SBATCH --mem=8G\n"
          "m=$(grep -v '^#' %s | sed '/^[[:space:]]*$/d' | sed -n \"${SLURM_ARRAY_TASK_ID}p\")\n"
          "%s run -q \"$m\" --out %s/\"$(basename \"$(dirname \"$(readlink -f \"$m\")\")\")\"\n",
          n, Quote(o->list).c_str(), Quote(self).c_str(), Quote(o->out).c_str());
      return 0;
    }
    std::error_code ec;
    std::filesystem::create_directories(o->out, ec);
    if (ec) return dgpos::cli::UsageError("batch", "cannot create " + o->out + ": " + ec.message());
    const std::string jobfile = o->out + "/batch.jobs";
    {
      std::ofstream jf(jobfile);
      jf << jobs;
      if (!jf) return dgpos::cli::UsageError("batch", "cannot write " + jobfile);
    }
    const std::string cmd = "parallel --will-cite --colsep '\\t' --halt soon,fail=1 " +
                            (o->jobs > 0 ? "-j " + std::to_string(o->jobs) + " " : std::string()) + "--joblog " +
                            Quote(o->out + "/batch.joblog") + " " + Quote(self) + " run -q {1} --out {2} :::: " +
                            Quote(jobfile);
    const int rc = std::system(cmd.c_str());
    if (rc != 0) {
      std::fprintf(stderr, "dgpos batch: at least one mission failed (see %s/batch.joblog)\n", o->out.c_str());
      return 1;
    }
    std::printf("%d missions done; job log %s/batch.joblog\n", n, o->out.c_str());
    return 0;
  });
});
