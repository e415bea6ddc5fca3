// Starting vipro as a whole process for the benchmarks that time one (bench_whole_run.cpp,
// bench_swarm.cpp): VIPRO_BENCH_BINARY names another build of vipro to time in the same run, for a
// before/after pair measured in one session.
#pragma once
#include <spawn.h>
#include <sys/resource.h>
#include <sys/wait.h>

#include <cstdlib>
#include <string>
#include <vector>

extern char** environ;

namespace vipro::bench {

// vipro (or VIPRO_BENCH_BINARY) with these arguments, waited for; adds the process's CPU seconds
// (user + system, from wait4) to cpu_s: on a machine shared with other work the wall time
// measures the others too, the CPU time does not. True when it exited 0.
inline bool run_vipro(std::vector<std::string> args, double& cpu_s) {
  const char* other = std::getenv("VIPRO_BENCH_BINARY");
  args.insert(args.begin(), other ? other : VIPRO_BINARY);
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  if (posix_spawn(&pid, argv[0], nullptr, nullptr, argv.data(), environ) != 0) return false;
  int status = 0;
  rusage used{};
  wait4(pid, &status, 0, &used);
  cpu_s += static_cast<double>(used.ru_utime.tv_sec + used.ru_stime.tv_sec) +
           1e-6 * static_cast<double>(used.ru_utime.tv_usec + used.ru_stime.tv_usec);
  return WIFEXITED(status) && WEXITSTATUS(status) == 0;
}

}  // namespace vipro::bench
