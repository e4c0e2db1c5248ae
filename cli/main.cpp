// `hfx`: dispatch to a subcommand, --help, --version. Every failure becomes one
// `hfx: error: ...` line and a non-zero exit; nothing escapes as a crash.
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <string>
#include <vector>

#include "common.h"
#include "vdb_commands.h"
#include "hfx/version.h"

using namespace hfx::cli;

static const Command* const kCommands[] = {&kCheckCommand, &kInfoCommand, &kEvalCommand, &kSliceCommand,
                                           &kVdbCommand,   &kVdbMergeCommand, &kFarmCommand, &kMeshCommand, &kPaintCommand,
                                           &kPovCommand};

static const Command* find_command(const std::string& name) {
  for (const Command* c : kCommands)
    if (name == c->name) return c;
  return nullptr;
}

static void print_usage(std::ostream& out) {
  out << "usage: hfx COMMAND [OPTIONS] MODEL...\n\n"
         "HyperFun models (.hf) from the command line.\n\ncommands:\n";
  for (const Command* c : kCommands) {
    std::string name = c->name;
    out << "  " << name << std::string(name.size() < 8 ? 8 - name.size() : 1, ' ') << c->summary << "\n";
  }
  out << "  help    show the help of a command: hfx help COMMAND\n\n"
         "options:\n  --help     this text\n  --version  the version of hfx\n\n"
         "exit status: 0 success, 1 a model or input file has errors, 2 bad command-line usage\n";
}

static int run(int argc, char** argv) {
  if (argc < 2) {
    print_usage(std::cerr);
    return kExitUsage;
  }
  std::string first = argv[1];
  if (first == "--help" || first == "-h") {
    print_usage(std::cout);
    return kExitOk;
  }
  if (first == "--version" || first == "-V" || first == "version") {
    std::cout << "hfx " << HFX_VERSION_STRING << "\n";
    return kExitOk;
  }
  if (first == "help") {
    if (argc == 2) {
      print_usage(std::cout);
      return kExitOk;
    }
    const Command* c = find_command(argv[2]);
    if (!c) throw usage_error(std::string("unknown command '") + argv[2] + "'; run 'hfx --help' for the list");
    std::cout << (c->usage ? c->usage : module_usage(c->name));
    return kExitOk;
  }
  const Command* c = find_command(first);
  if (!c) {
    if (!first.empty() && first[0] == '-')
      throw usage_error("unknown option '" + first + "'; run 'hfx --help'");
    throw usage_error("unknown command '" + first + "'; run 'hfx --help' for the list");
  }
  std::vector<std::string> words(argv + 2, argv + argc);
  for (const std::string& w : words)
    if (w == "--help" || w == "-h") {
      std::cout << (c->usage ? c->usage : module_usage(c->name));
      return kExitOk;
    }
  return c->run(words);
}

int main(int argc, char** argv) {
  return run_reporting_errors([&]() -> int {
    int code = run(argc, argv);
    // A failed write to stdout (full disk, closed pipe) must not look like success.
    if (std::fflush(stdout) != 0 || !std::cout.good()) {
      std::cerr << "hfx: error: cannot write the output: " << std::strerror(errno) << "\n";
      return kExitModel;
    }
    return code;
  });
}
