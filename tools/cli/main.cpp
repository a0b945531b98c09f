// pushgn: command-line entry point dispatching to subcommands.
#include <cstdio>
#include <exception>
#include <string>
#include <vector>

#include "args.hpp"
#include "commands.hpp"
#include "mpi_world.hpp"
#include "pushgn/model.hpp"
#include "pushgn/types.hpp"
#include "pushgn/version.hpp"

namespace {

void print_help() {
  std::printf("pushgn %s: predict and plan pushes of boxes with a learned graph network\n\n", pushgn::kVersion);
  std::printf("usage: pushgn <command> [options]   (pushgn <command> --help for details)\n\ncommands:\n");
  for (const auto& c : pushgn::cli::commands()) std::printf("  %-16s %s\n", c.name, c.summary);
}

}  // namespace

namespace {

// Runs a command; under MPI only the commands that split their work over ranks may run.
int dispatch(const std::vector<std::string>& all) {
  if (all.empty() || all[0] == "--help" || all[0] == "-h" || all[0] == "help") {
    print_help();
    return all.empty() ? 2 : 0;
  }
  if (all[0] == "--version") {
    std::printf("pushgn %s\nkernels: %s (CPU features: %s)\n", pushgn::kVersion, pushgn::isa_name(pushgn::best_isa()),
                pushgn::cpu_feature_names().c_str());
    return 0;
  }
  for (const auto& c : pushgn::cli::commands()) {
    if (all[0] != c.name) continue;
    if (pushgn::cli::mpi_world().active() && !c.mpi) {
      std::fprintf(stderr, "pushgn %s: does not split its work over MPI ranks; run it as one process\n", c.name);
      return 2;
    }
    try {
      return c.run(std::vector<std::string>(all.begin() + 1, all.end()));
    } catch (const pushgn::cli::HelpRequested&) {
      if (pushgn::cli::mpi_world().rank == 0) std::fputs(c.usage, stdout);
      return 0;
    } catch (const pushgn::cli::UsageError& e) {
      // Every rank parses the same arguments: one message, and every rank returns alike.
      if (pushgn::cli::mpi_world().rank == 0)
        std::fprintf(stderr, "pushgn %s: %s (see pushgn %s --help)\n", c.name, e.message.c_str(), c.name);
      return 2;
    } catch (const std::exception& e) {
      const pushgn::cli::MpiWorld world = pushgn::cli::mpi_world();
      if (!world.active()) {
        std::fprintf(stderr, "pushgn %s: %s\n", c.name, e.what());
        return 1;
      }
      // Another rank may be waiting for this one: stop the job rather than leave it hanging.
      std::fprintf(stderr, "pushgn %s (rank %d of %d): %s\n", c.name, world.rank, world.size, e.what());
      std::fflush(stderr);
      pushgn::cli::mpi_abort(1);
    }
  }
  std::fprintf(stderr, "pushgn: unknown command '%s' (see pushgn --help)\n", all[0].c_str());
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  pushgn::cli::mpi_start(argc, argv);
  const int code = dispatch(std::vector<std::string>(argv + 1, argv + argc));
  pushgn::cli::mpi_finish();
  return code;
}
